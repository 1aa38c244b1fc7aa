// libFuzzer target: the table reader must either parse a rectangular table of
// finite numbers or throw InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "io/table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        auto t = gran::io::parse_table(text, "fuzz");
        if (!t.columns.empty() && t.values.size() % t.columns.size() != 0) std::abort();
        for (double v : t.values)
            if (!std::isfinite(v)) std::abort();
        for (const auto& m : t.meta) (void)t.find_meta(m.first);
    } catch (const gran::InputError&) {
    }
    return 0;
}
