#include "io/numbers.hpp"

#include <cmath>

namespace gran::io {

bool parse_double(std::string_view text, double& out)
{
    const char* b = text.data();
    const char* e = b + text.size();
    if (b != e && *b == '+') ++b;
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e && b != e && std::isfinite(out);
}

bool parse_int(std::string_view text, std::int64_t& out)
{
    const char* b = text.data();
    const char* e = b + text.size();
    if (b != e && *b == '+') ++b;
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e && b != e;
}

} // namespace gran::io
