// Reading whole inputs: a named file or standard input ("-"), with errors that
// name the file.
#pragma once
#include <string>

namespace gran::io {

/// The whole content of path ("-" = standard input). Throws InputError(path, 0, ...)
/// when it cannot be opened or read.
std::string read_all(const std::string& path);

} // namespace gran::io
