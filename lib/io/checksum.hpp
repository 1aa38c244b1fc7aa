// The checksum of the binary formats (configurations and checkpoints).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace gran::io {

/// FNV-1a over the bytes taken as little-endian 64-bit words (the tail, if any,
/// zero-padded): one multiply per 8 bytes, so a 45 000-grain file costs well under a millisecond.
inline std::uint64_t checksum64(const char* data, std::size_t size)
{
    std::uint64_t h = 0xcbf29ce484222325ull;
    const std::size_t words = size / 8;
    for (std::size_t k = 0; k < words; ++k) {
        std::uint64_t w;
        std::memcpy(&w, data + 8 * k, 8);
        h = (h ^ w) * 0x100000001b3ull;
    }
    if (size % 8) {
        std::uint64_t w = 0;
        std::memcpy(&w, data + 8 * words, size % 8);
        h = (h ^ w) * 0x100000001b3ull;
    }
    return h;
}

} // namespace gran::io
