// Up-front checks of output paths, so that a run with a bad output name stops before
// any work instead of after it.
#pragma once
#include <string>
#include <vector>

namespace gran {

/// Check, before any work, that path can be written: "" and "-" (standard output) always
/// can; otherwise its folder must exist and be writable and path must not be a folder.
/// Throws Failure naming the path.
void check_writable(const std::string& path);

/// Check, before any work, that folder dir exists and is writable, or can be created
/// (its nearest existing ancestor is a writable folder). Throws Failure naming dir.
void check_folder_creatable(const std::string& dir);

/// True when a and b name one file: the same inode when both exist, else the same
/// absolute path once symbolic links are resolved. "" and "-" name no file.
bool same_file(const std::string& a, const std::string& b);

/// A path a tool reads or writes, with what names it in messages ("--curve").
struct NamedPath {
    std::string what, path;
    /// An input that this output may replace (a checkpoint resumed and rolled on: its
    /// "what" here, say "--checkpoint"); empty for none.
    std::string rewritable_by = "";
};

/// Before any work: no output may name an input (it would be replaced before or while
/// it is read) or another output (one would overwrite the other), also through a
/// symbolic or hard link. Standard input and output ("" and "-"), devices and pipes are
/// left out. Throws UsageError naming both.
void check_distinct_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

} // namespace gran
