// Tests of lib/strain/band: synthetic maps with bands of known width and direction,
// maps without a band (noise, a constant, a hot spot), and the map reader.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/table.hpp"
#include "strain/band.hpp"

using namespace gran;
using namespace gran::strain;

namespace {

/// A level-`level` map of box whose cell values are the means of f over each cell
/// (8 x 8 sample points), as gran-cg's area-weighted cells would be.
template <class F>
GridMap cell_mean_map(const Box& box, int level, F f)
{
    GridMap m;
    m.box = box;
    m.level = level;
    m.field = "shear";
    const int n = 1 << level;
    const double wx = box.lx() / n, wy = box.ly() / n;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double s = 0;
            for (int b = 0; b < 8; ++b)
                for (int a = 0; a < 8; ++a) s += f(box.xlo + (i + (a + 0.5) / 8) * wx, box.ylo + (j + (b + 0.5) / 8) * wy);
            m.i.push_back(i);
            m.j.push_back(j);
            m.value.push_back(s / 64);
        }
    return m;
}

/// Signed distance (across the band) from the line s = s0 of direction (p, q), periodic:
/// the distance in s, wrapped to [-1/2, 1/2), times the spacing 1/|grad s|.
double across(const Box& box, int p, int q, double s0, double x, double y)
{
    double s = p * (x - box.xlo) / box.lx() + q * (y - box.ylo) / box.ly() - s0;
    s -= std::floor(s + 0.5);
    return s / std::hypot(p / box.lx(), q / box.ly());
}

} // namespace

TEST_CASE("a Gaussian band: its direction and its full width at half maximum", "[strain][band]")
{
    const Box box{-7, 33, 2, 32};  // 40 x 30, origin away from 0
    const double sigma = 1.5;
    Random rng(3);
    GridMap m = cell_mean_map(box, 6, [&](double x, double y) {
        const double d = across(box, 1, -1, 0.6, x, y);
        return 0.1 + std::exp(-d * d / (2 * sigma * sigma));
    });
    for (double& v : m.value) v += rng.uniform(-0.02, 0.02);
    const Band b = measure_band(m, BandOptions{});
    REQUIRE(b.found);
    CHECK(b.p == 1);
    CHECK(b.q == -1);
    // Lines y = 0.75 x + c: 36.87 degrees from the x axis.
    CHECK(b.angle == Approx(std::atan(0.75) * 180 / M_PI).margin(1e-9));
    CHECK(b.spacing == Approx(24.0));  // 1/sqrt(1/40^2 + 1/30^2)
    // FWHM = 2 sqrt(2 ln 2) sigma = 3.532; the profile is sampled every 0.375 and the
    // cells (0.625 x 0.47) widen it slightly: within 5 %.
    CHECK(b.width == Approx(2 * std::sqrt(2 * std::log(2.0)) * sigma).epsilon(0.05));
    CHECK(b.position == Approx(0.6).margin(b.bin / b.spacing));
    CHECK(!b.below_resolution());
    CHECK(b.p_value == Approx(0.001));  // none of 999 shuffles comes close
    CHECK(b.coverage == 1.0);
}

TEST_CASE("a top-hat band along a steeper lattice direction keeps its width", "[strain][band]")
{
    const Box box{0, 50, 0, 50};
    for (double w : {2.0, 5.0, 9.0}) {
        GridMap m = cell_mean_map(box, 5, [&](double x, double y) {
            return std::abs(across(box, 2, 1, 0.3, x, y)) < w / 2 ? 3.0 : 1.0;
        });
        const Band b = measure_band(m, BandOptions{});
        REQUIRE(b.found);
        CHECK(b.p == 2);
        CHECK(b.q == 1);
        // The half maximum of a sharp edge smeared by the cells stays at the edge: the
        // width to within the profile's step.
        CHECK(std::abs(b.width - w) <= b.bin);
        CHECK(b.resolution == Approx(50.0 / 32 * 3 / std::sqrt(5.0)));
    }
}

TEST_CASE("a band narrower than a map cell is flagged below the resolution", "[strain][band]")
{
    const Box box{0, 40, 0, 40};
    GridMap m = cell_mean_map(box, 5, [&](double x, double y) {
        return std::abs(across(box, 1, 1, 0.37, x, y)) < 0.2 ? 10.0 : 1.0;  // 0.4 wide, cells 1.25
    });
    const Band b = measure_band(m, BandOptions{});
    REQUIRE(b.found);
    CHECK(b.p == 1);
    CHECK(b.q == 1);
    CHECK(b.below_resolution());
    CHECK(b.resolution == Approx(1.25 * std::sqrt(2.0)));
    CHECK(b.width > 0.4);  // the map cannot show it narrower than its cells
}

TEST_CASE("maps without a band report none", "[strain][band]")
{
    const Box box{0, 60, 0, 45};
    // Uncorrelated noise: the permutation test at alpha = 0.01 may fire by chance
    // about once in a hundred maps; 30 maps are allowed one.
    int found = 0;
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        Random rng(seed);
        GridMap m = cell_mean_map(box, 5, [](double, double) { return 0.0; });
        for (double& v : m.value) v = rng.uniform(0.5, 1.5);
        BandOptions o;
        o.permutations = 199;
        o.seed = seed + 100;
        found += measure_band(m, o).found;
    }
    CHECK(found <= 1);
    // A constant field and a single hot spot are no band either.
    GridMap flat = cell_mean_map(box, 4, [](double, double) { return 2.0; });
    CHECK(!measure_band(flat, BandOptions{}).found);
    GridMap spot = cell_mean_map(box, 5, [](double x, double y) {
        return 1 + 5 * std::exp(-((x - 20) * (x - 20) + (y - 30) * (y - 30)) / 8);
    });
    const Band s = measure_band(spot, BandOptions{});
    CHECK(s.p_value < 0.01);  // the spot is significant...
    CHECK(s.coverage < 0.5);  // ...but it is not a line across the cell
    CHECK(!s.found);
    std::ostringstream out;
    write_band(out, s, spot, 2.0);
    CHECK(out.str().find("\nfound 0\nwidth none\n") != std::string::npos);
}

TEST_CASE("the map reader places cells on the grid and refuses what is not a map", "[strain][band]")
{
    const std::string head = "# cell 8 4\n# origin 1 -2\n# level 2\n# cellsize 2 1\n# cx cy L shear\n";
    const auto t = io::parse_table(head + "2 -1.5 1 0.1\n8 1.5 1 0.2\n", "m.txt");
    const GridMap m = grid_map_from_table(t, "shear");
    CHECK(m.i == std::vector<int>{0, 3});
    CHECK(m.j == std::vector<int>{0, 3});
    CHECK(m.value == std::vector<double>{0.1, 0.2});
    CHECK_THROWS_AS(grid_map_from_table(t, "div"), InputError);
    const auto off = io::parse_table(head + "2.5 -1.5 1 0.1\n", "m.txt");
    CHECK_THROWS_WITH(grid_map_from_table(off, "shear"), "cell centre is not on the grid of level 2");
    // Centres printed with 6 digits (awk) are still placed: within 1e-3 of a cell.
    CHECK(grid_map_from_table(io::parse_table(head + "2.0002 -1.4999 1 0.1\n", "m.txt"), "shear").i[0] == 0);
    const auto coarse = io::parse_table("# cell 8 4\n# origin 0 0\n# level 1\n# cx cy shear\n2 1 0.1\n", "m.txt");
    CHECK_THROWS_AS(grid_map_from_table(coarse, "shear"), InputError);
    // Half the cells missing: too little to measure.
    GridMap sparse = cell_mean_map(Box{0, 8, 0, 8}, 2, [](double, double) { return 1.0; });
    sparse.i.resize(7);
    sparse.j.resize(7);
    sparse.value.resize(7);
    CHECK_THROWS_AS(measure_band(sparse, BandOptions{}), Failure);
}
