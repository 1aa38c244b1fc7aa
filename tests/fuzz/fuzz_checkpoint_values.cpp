// libFuzzer target, structure-aware: hostile but well-formed checkpoints. The custom
// mutator edits values inside a checkpoint (whole doubles set to inf, NaN, 0, negative,
// huge or tiny; integers to their extremes; or libFuzzer's own byte mutations), then
// patches the size field and re-seals the FNV-1a checksum, so every input gets past the
// format checks and exercises the value validation and, when it passes, a few steps of
// the engine. Either the state runs or an InputError/Failure is thrown; never a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include "core/error.hpp"
#include "dem/checkpoint.hpp"
#include "io/checksum.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

/// Make data a sealed checkpoint again: size field and checksum.
void seal(std::uint8_t* data, std::size_t size)
{
    if (size < 32) return;
    const std::uint64_t total = size;
    std::memcpy(data + 16, &total, 8);
    const std::uint64_t h = gran::io::checksum64(reinterpret_cast<const char*>(data), size - 8);
    std::memcpy(data + size - 8, &h, 8);
}

std::uint64_t next(std::uint64_t& s)
{
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
}

} // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed)
{
    std::uint64_t r = seed | 1;
    if (size < 40 || next(r) % 8 == 0) {
        // Sometimes libFuzzer's own mutations (structure changes), resealed.
        size = LLVMFuzzerMutate(data, size, max_size);
        seal(data, size);
        return size;
    }
    const int edits = 1 + static_cast<int>(next(r) % 3);
    for (int e = 0; e < edits; ++e) {
        // A field boundary is unknown here, so any offset past the header: aligned or not,
        // an 8-byte double, a 4-byte integer or a byte.
        const std::size_t body = size - 8 - 24;
        const std::size_t at = 24 + next(r) % body;
        const unsigned kind = static_cast<unsigned>(next(r) % 12);
        const double doubles[] = {INFINITY, -INFINITY, NAN, 0.0, -1.0, 1e-300, 1e300, -0.0,
                                  std::numeric_limits<double>::denorm_min(), 1e-15, 0.5, 2.0};
        if (kind < 8 && at + 8 <= size - 8) {
            double v = doubles[next(r) % 12];
            if (kind >= 6) { // scale the current value instead
                double cur;
                std::memcpy(&cur, data + at, 8);
                v = cur * doubles[next(r) % 12];
            }
            std::memcpy(data + at, &v, 8);
        } else if (kind < 11 && at + 4 <= size - 8) {
            const std::int32_t ints[] = {0, -1, 1, 2, 3, 4, std::numeric_limits<std::int32_t>::max(),
                                         std::numeric_limits<std::int32_t>::min()};
            std::int32_t v = ints[next(r) % 8];
            std::memcpy(data + at, &v, 4);
        } else if (at + 8 <= size - 8) {
            const std::int64_t v = next(r) % 2 ? std::numeric_limits<std::int64_t>::max()
                                               : std::numeric_limits<std::int64_t>::min();
            std::memcpy(data + at, &v, 8);
        }
    }
    seal(data, size);
    return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        gran::dem::System s;
        gran::dem::BiaxialState b;
        gran::dem::decode_checkpoint(bytes, "fuzz", s, b);
        // A state the reader accepts must also be safe to run.
        for (int k = 0; k < 3; ++k) s.advance();
    } catch (const gran::InputError&) {
    } catch (const gran::Failure&) {
    }
    return 0;
}
