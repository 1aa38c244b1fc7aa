// The periodic rectangular box: lower corner and edge lengths, wrapping and
// minimum-image conventions shared by every tool.
#pragma once
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "core/vec2.hpp"

namespace gran {

/// Periodic rectangle [xlo, xhi) × [ylo, yhi). The origin need not be 0. The
/// bounds (not the lengths) are stored, so they round-trip exactly through files.
struct Box {
    double xlo = 0, xhi = 1, ylo = 0, yhi = 1;

    double lx() const { return xhi - xlo; }
    double ly() const { return yhi - ylo; }
    double area() const { return lx() * ly(); }

    /// Minimum-image form of a separation vector.
    Vec2 minimum_image(Vec2 d) const
    {
        const double Lx = lx(), Ly = ly();
        d.x -= Lx * std::nearbyint(d.x / Lx);
        d.y -= Ly * std::nearbyint(d.y / Ly);
        return d;
    }
};

/// Wrap one coordinate into [lo, lo+l), updating its image counter so that
/// x + image*l is unchanged (up to rounding of the subtraction).
/// Throws Failure when the new counter would leave the 32-bit range (a coordinate
/// billions of cells away, or a box so thin that x/l overflows): the readers refuse
/// such input first, so this only guards the arithmetic.
inline void wrap_coordinate(double& x, std::int32_t& image, double lo, double l)
{
    const double shift = std::floor((x - lo) / l);
    if (!(std::abs(shift) < 4294967296.0))
        throw Failure("a coordinate is too far outside the box for a 32-bit image counter");
    std::int64_t moved = image;
    if (shift != 0) {
        x -= shift * l;
        moved += static_cast<std::int64_t>(shift);
    }
    // Rounding can leave x == lo + l exactly; fold it onto the lower edge.
    if (x >= lo + l) { x -= l; moved += 1; }
    if (x < lo) { x += l; moved -= 1; }
    if (moved < INT32_MIN || moved > INT32_MAX)
        throw Failure("a coordinate is too far outside the box for a 32-bit image counter");
    image = static_cast<std::int32_t>(moved);
}

} // namespace gran
