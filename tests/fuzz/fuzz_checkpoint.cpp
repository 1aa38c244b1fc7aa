// libFuzzer target: the checkpoint reader must either restore a state or throw
// InputError; it must never crash or allocate without bound on a corrupt header.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "dem/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        gran::dem::System s;
        gran::dem::BiaxialState b;
        gran::dem::decode_checkpoint(bytes, "fuzz", s, b);
    } catch (const gran::InputError&) {
    }
    return 0;
}
