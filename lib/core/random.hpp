// Seeded random numbers that reproduce on every platform: std::mt19937_64
// plus our own transforms (the standard distributions differ between libraries).
#pragma once
#include <cstdint>
#include <random>

namespace gran {

class Random {
public:
    explicit Random(std::uint64_t seed) : m_engine(seed) {}

    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
    /// Uniform in [a, b).
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    /// Uniform integer in [0, n), n > 0, without modulo bias.
    std::uint64_t below(std::uint64_t n)
    {
        const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
        std::uint64_t r;
        do { r = m_engine(); } while (r >= limit);
        return r % n;
    }
    /// Fisher–Yates shuffle of any random-access container.
    template <class Container> void shuffle(Container& c)
    {
        for (std::size_t i = c.size(); i > 1; --i) {
            std::size_t j = below(i);
            using std::swap;
            swap(c[i - 1], c[j]);
        }
    }
    std::mt19937_64& engine() { return m_engine; }

private:
    std::mt19937_64 m_engine;
};

} // namespace gran
