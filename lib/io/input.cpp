#include "io/input.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace gran::io {

std::string read_all(const std::string& path)
{
    const bool is_stdin = path == "-";
    std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::string data;
    char buf[1 << 16];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, got);
    bool failed = std::ferror(f);
    int err = errno;
    if (!is_stdin) std::fclose(f);
    if (failed) throw InputError(path, 0, std::string("read error: ") + std::strerror(err));
    return data;
}

} // namespace gran::io
