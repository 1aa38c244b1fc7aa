// libFuzzer target: the configuration readers (text dump and binary) must either
// return a configuration that passes validation or throw InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        auto c = gran::io::parse_configuration(bytes, "fuzz");
        gran::io::validate(c, "fuzz");
    } catch (const gran::InputError&) {
    }
    return 0;
}
