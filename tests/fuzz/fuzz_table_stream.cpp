// libFuzzer target (issue 29): the streamed, threaded table reader must give exactly the
// serial reader's table or the same error (file, line, message), whatever the bytes:
// NUL bytes, long lines, comment blocks, joined tables with other metadata. The input
// is repeated to pass the size at which the streamed reader starts to cut chunks.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "io/table.hpp"
#include "io/table_parallel.hpp"

namespace {

std::string outcome(const std::function<gran::io::Table()>& read)
{
    try {
        const auto t = read();
        std::string s;
        for (const auto& c : t.columns) s += c + " ";
        s += std::to_string(t.header_line) + " " + std::to_string(t.values.size()) + " " + std::to_string(t.meta.size());
        for (double v : t.values) s += " " + std::to_string(v);
        for (auto l : t.row_line) s += " " + std::to_string(l);
        return s;
    } catch (const gran::InputError& e) {
        return "error " + e.located();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string text(reinterpret_cast<const char*>(data), size);
    // A header and enough rows that the streamed reader cuts several chunks.
    std::string whole = "# a b\n";
    while (whole.size() < (1u << 19)) whole += "1 2\n3 4\n";
    whole += text;
    while (whole.size() < (3u << 19)) whole += "5 6\n";
    char path[] = "/tmp/fuzz-table-stream-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) return 0;
    if (::write(fd, whole.data(), whole.size()) != static_cast<ssize_t>(whole.size())) {
        ::close(fd);
        ::unlink(path);
        return 0;
    }
    ::close(fd);
    const std::string serial = outcome([&] { return gran::io::read_table(path); });
    const std::string streamed = outcome([&] { return gran::io::read_table_parallel(path, 3); });
    ::unlink(path);
    if (serial != streamed) std::abort();
    return 0;
}
