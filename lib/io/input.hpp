// Reading whole inputs: a named file or standard input ("-"), with errors that
// name the file.
#pragma once
#include <string>

namespace gran::io {

/// The whole content of path ("-" = standard input). Throws InputError(path, 0, ...)
/// when it cannot be opened or read, or holds more than 1 GiB. Binary data without the
/// GRANCONF or GRANCKPT magic is read only up to its first MiB: every parser refuses it
/// from its first bytes, and an endless source (/dev/zero) must not fill the memory.
std::string read_all(const std::string& path);

} // namespace gran::io
