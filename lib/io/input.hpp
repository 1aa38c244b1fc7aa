// Reading whole inputs: a named file or standard input ("-"), with errors that
// name the file.
#pragma once
#include <cstddef>
#include <string>

namespace gran::io {

/// The largest input any tool reads (no input of these tools is that large).
inline constexpr std::size_t max_input_bytes = std::size_t{1} << 30;
/// The longest line a text input may hold (a table row is a few hundred bytes).
inline constexpr std::size_t max_line_bytes = std::size_t{1} << 20;
/// The messages of the two limits and of a NUL byte, shared by every reader.
inline constexpr const char* input_too_large_message = "input is larger than 1 GiB (no input of these tools is that large)";
inline constexpr const char* line_too_long_message = "line longer than 1 MiB (not a text table)";
inline constexpr const char* nul_byte_message = "NUL byte (binary data, not a text table)";

/// The whole content of path ("-" = standard input). Throws InputError(path, 0, ...)
/// when it cannot be opened or read, or holds more than 1 GiB. Binary data without the
/// GRANCONF or GRANCKPT magic is read only up to its first MiB: every parser refuses it
/// from its first bytes, and an endless source (/dev/zero) must not fill the memory.
std::string read_all(const std::string& path);

} // namespace gran::io
