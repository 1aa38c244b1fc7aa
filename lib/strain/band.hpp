// Shear-band width from a per-cell map of one coarse-graining level: the band's
// direction in the periodic cell, a permutation test for its existence, and the
// full width at half maximum of the profile across it.
#pragma once
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "io/table.hpp"

namespace gran::strain {

/// The cells of one level of a gran-cg map: grid indices (i along x, j along y,
/// 0 .. 2^level − 1 from the lower corner) and one field's values.
struct GridMap {
    Box box;
    int level = 0;
    std::string field;
    std::vector<int> i, j;
    std::vector<double> value;
    int side() const { return 1 << level; }
    std::size_t size() const { return value.size(); }
};

/// Read a map table (gran-cg --map: '# cell', '# origin', '# level', columns cx cy and
/// field). Throws InputError for a missing column or metadata, a level outside 2 .. 11,
/// or a cell centre farther than 1e-3 of a cell from the level's grid (naming the row's line).
GridMap grid_map_from_table(const io::Table& t, const std::string& field);

struct BandOptions {
    int max_index = 3;          ///< directions (p, q) with |p|, |q| <= max_index
    int permutations = 999;     ///< shuffled maps of the existence test
    double alpha = 0.01;        ///< a band needs p_value <= alpha
    double min_coverage = 0.5;  ///< and this fraction of its peak line's cells above half maximum
    std::uint64_t seed = 1;     ///< of the shuffles
};

/// The band, or the best candidate when there is none. Lengths in the map's units.
struct Band {
    bool found = false;
    int p = 1, q = 0;          ///< the band follows the lines s = frac(p x/Lx + q y/Ly) = const
    double angle = 0;          ///< of the band from the x axis, degrees in [0, 180)
    double spacing = 0;        ///< distance between successive lines s = const: 1/|grad s|
    double bin = 0;            ///< the profile's sampling step across the band (spacing / 2^level)
    double resolution = 0;     ///< a map cell's extent across the band, Wx |n_x| + Wy |n_y|
    double position = 0;       ///< s of the profile's maximum
    double width = 0;          ///< full width at half maximum above the median (found only)
    double contrast = 0;       ///< (maximum − median) / median of the profile (0 if the median is 0)
    double coverage = 0;       ///< fraction of the peak line's cells above half maximum
    double p_value = 1;        ///< of the largest profile variance among shuffled maps
    bool below_resolution() const { return found && width < resolution; }
};

/// The band of a map. For each primitive direction (p, q) the cells are grouped by
/// their line k = (p i + q j) mod 2^level (each line holds 2^level cells of a full
/// map, whatever the direction, so the profiles are equally noisy); the direction
/// whose line-mean profile has the largest variance is the candidate. It is a band
/// when that variance is exceeded by at most a fraction alpha of the maps with the
/// values shuffled among the cells (the same maximum over directions, so the choice
/// of direction is part of the test), and when at least min_coverage of the cells on
/// its peak line are above half maximum (a single hot spot is not a band). The width
/// is the profile's full width at half maximum above its median, interpolated
/// linearly between lines, periodic. Throws Failure for fewer than 4 cells per side
/// or fewer than half the cells present.
Band measure_band(const GridMap& map, const BandOptions& options);

/// 'param value' lines: found (1/0), width (or 'none'), resolution, below_resolution,
/// p, q, angle, spacing, bin, position, contrast, coverage, p_value; lengths divided
/// by length_unit, recorded as '# length_unit'.
void write_band(std::ostream& out, const Band& band, const GridMap& map, double length_unit);

} // namespace gran::strain
