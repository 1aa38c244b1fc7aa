// Up-front checks of output paths, so that a run with a bad output name stops before
// any work instead of after it.
#pragma once
#include <string>

namespace gran {

/// Check, before any work, that path can be written: "" and "-" (standard output) always
/// can; otherwise its folder must exist and be writable and path must not be a folder.
/// Throws Failure naming the path.
void check_writable(const std::string& path);

/// Check, before any work, that folder dir exists and is writable, or can be created
/// (its nearest existing ancestor is a writable folder). Throws Failure naming dir.
void check_folder_creatable(const std::string& dir);

} // namespace gran
