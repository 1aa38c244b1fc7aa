#include "io/input.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace gran::io {

namespace {
constexpr std::size_t binary_sniff_bytes = 1 << 20;
} // namespace

std::string read_all(const std::string& path)
{
    const bool is_stdin = path == "-";
    std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::string data;
    char buf[1 << 16];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
        data.append(buf, got);
        // Binary data without one of the project's magics is refused by every parser
        // from its first bytes: read no more of it (an endless /dev/zero would otherwise
        // fill the memory).
        if (data.size() >= binary_sniff_bytes && data.size() - got < binary_sniff_bytes &&
            data.compare(0, 8, "GRANCONF") != 0 && data.compare(0, 8, "GRANCKPT") != 0 &&
            data.find('\0') != std::string::npos)
            break;
        if (data.size() > max_input_bytes) {
            if (!is_stdin) std::fclose(f);
            throw InputError(path, 0, input_too_large_message);
        }
    }
    bool failed = std::ferror(f);
    int err = errno;
    if (!is_stdin) std::fclose(f);
    if (failed) throw InputError(path, 0, std::string("read error: ") + std::strerror(err));
    return data;
}

} // namespace gran::io
