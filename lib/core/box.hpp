// The periodic rectangular box: lower corner and edge lengths, wrapping and
// minimum-image conventions shared by every tool.
#pragma once
#include <cmath>
#include <cstdint>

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
inline void wrap_coordinate(double& x, std::int32_t& image, double lo, double l)
{
    double shift = std::floor((x - lo) / l);
    if (shift != 0) {
        x -= shift * l;
        image += static_cast<std::int32_t>(shift);
    }
    // Rounding can leave x == lo + l exactly; fold it onto the lower edge.
    if (x >= lo + l) { x -= l; image += 1; }
    if (x < lo) { x += l; image -= 1; }
}

} // namespace gran
