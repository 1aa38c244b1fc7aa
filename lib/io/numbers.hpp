// Locale-independent number parsing and shortest round-trip printing.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace gran::io {

/// Parse the whole of text as a finite double; false on anything else (incl. nan, inf).
bool parse_double(std::string_view text, double& out);
/// Parse the whole of text as a signed 64-bit integer.
bool parse_int(std::string_view text, std::int64_t& out);

/// Append the shortest text that reads back to exactly v.
inline void append_number(std::string& s, double v)
{
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
}
inline void append_number(std::string& s, std::int64_t v)
{
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
}
/// Append one "NAME VALUE ERR" row of a '# param value err' table.
inline void append_param_row(std::string& s, const char* name, double v, double e)
{
    s += name;
    s += ' ';
    append_number(s, v);
    s += ' ';
    append_number(s, e);
    s += '\n';
}
inline std::string to_text(double v)
{
    std::string s;
    append_number(s, v);
    return s;
}

} // namespace gran::io
