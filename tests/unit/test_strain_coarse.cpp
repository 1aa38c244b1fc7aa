// Tests of lib/strain/coarse: coarse-graining a hand-made triangle table against
// values computed by hand, field selection, the map, the null-test shuffle.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/table.hpp"
#include "strain/coarse.hpp"

using namespace gran;

namespace {

/// Cell 4 × 2 with lower corner (1, −1); level 1 cells are 2 × 1.
strain::TriangleField hand_made()
{
    strain::TriangleField f;
    f.box = {1, 5, -1, 1};
    f.box2 = f.box;
    auto add = [&](double cx, double cy, double a, strain::Gradient g) {
        f.cx.push_back(cx);
        f.cy.push_back(cy);
        f.area.push_back(a);
        f.grad.push_back(g);
    };
    add(1.5, -0.5, 1, {1, 0, 0, 0});   // cell (0, 0)
    add(2.5, -0.8, 3, {0, 0, 0, -1});  // cell (0, 0)
    add(4.0, 0.5, 2, {0, 1, 1, 0});    // cell (1, 1)
    add(5.2, 0.5, 2, {2, 0, 0, 2});    // outside: its image at x = 1.2 is in cell (0, 1)
    return f;
}

} // namespace

TEST_CASE("coarse-graining a hand-made table gives the hand-computed values", "[strain][coarse]")
{
    auto f = hand_made();
    REQUIRE(strain::default_max_level(f.size()) == 1);
    auto rows = strain::coarse_grain(f, {}, 1);
    REQUIRE(rows.size() == 3);
    // Mesh row: |div| = 1, 1, 0, 4; shear = 1, 1, 2, 0; L = sqrt(area).
    REQUIRE(rows[0].level == -1);
    REQUIRE(rows[0].W == 0);
    REQUIRE(rows[0].ncells == 4);
    REQUIRE(rows[0].L == Approx((1 + std::sqrt(3.0) + 2 * std::sqrt(2.0)) / 4));
    REQUIRE(rows[0].div == Approx(1.5));
    REQUIRE(rows[0].shear == Approx(1.0));
    // Level 0: mean gradient (5, 2, 2, 1)/8: div 0.75, shear hypot(0.5, 0.5).
    REQUIRE(rows[1].level == 0);
    REQUIRE(rows[1].W == 4);
    REQUIRE(rows[1].ncells == 1);
    REQUIRE(rows[1].L == Approx(std::sqrt(8.0)));
    REQUIRE(rows[1].div == Approx(0.75));
    REQUIRE(rows[1].shear == Approx(std::sqrt(0.5)));
    // Level 1: cells (0,0) [div −0.5, shear 1, L 2], (1,1) [0, 2, √2], (0,1) [4, 0, √2]; (1,0) empty.
    REQUIRE(rows[2].level == 1);
    REQUIRE(rows[2].W == 2);
    REQUIRE(rows[2].ncells == 3);
    REQUIRE(rows[2].L == Approx((2 + 2 * std::sqrt(2.0)) / 3));
    REQUIRE(rows[2].div == Approx(1.5));
    REQUIRE(rows[2].shear == Approx(1.0));
}

TEST_CASE("zero-area triangles and empty cells are skipped", "[strain][coarse]")
{
    auto f = hand_made();
    // A zero-area sliver alone in cell (1, 0), with a huge gradient.
    f.cx.push_back(4);
    f.cy.push_back(-0.5);
    f.area.push_back(0);
    f.grad.push_back({1e300, 0, 0, 1e300});
    auto rows = strain::coarse_grain(f, {}, 1);
    REQUIRE(rows[0].ncells == 4);
    REQUIRE(rows[0].div == Approx(1.5));
    REQUIRE(rows[1].div == Approx(0.75));
    REQUIRE(rows[2].ncells == 3);
    REQUIRE(rows[2].div == Approx(1.5));
}

TEST_CASE("the per-cell map lists the non-empty cells with signed divergence", "[strain][coarse]")
{
    auto f = hand_made();
    auto cells = strain::cell_map(f, {}, 1);
    REQUIRE(cells.size() == 3);
    // Row by row from the lower corner: (0,0), then (0,1) and (1,1) of the upper row.
    REQUIRE(cells[0].cx == 2);
    REQUIRE(cells[0].cy == -0.5);
    REQUIRE(cells[0].div == Approx(-0.5));
    REQUIRE(cells[0].absdiv == Approx(0.5));
    REQUIRE(cells[0].shear == Approx(1));
    REQUIRE(cells[0].L == Approx(2));
    REQUIRE(cells[1].cx == 2);
    REQUIRE(cells[1].cy == 0.5);
    REQUIRE(cells[1].div == Approx(4));
    REQUIRE(cells[2].cx == 4);
    REQUIRE(cells[2].shear == Approx(2));
    std::ostringstream s;
    strain::write_cell_map(s, cells, {true, false}, f.box, 1);
    auto t = io::parse_table(s.str(), "map");
    REQUIRE(t.columns == std::vector<std::string>{"cx", "cy", "L", "div", "absdiv"});
    REQUIRE(t.meta_numbers("cellsize", 2) == std::vector<double>{2, 1});
}

TEST_CASE("only the requested fields are computed and written", "[strain][coarse]")
{
    auto f = hand_made();
    auto both = strain::coarse_grain(f, strain::parse_fields("div,shear"), 1);
    auto div = strain::coarse_grain(f, strain::parse_fields("div"), 1);
    auto shear = strain::coarse_grain(f, strain::parse_fields("shear"), 1);
    for (std::size_t r = 0; r < both.size(); ++r) {
        REQUIRE(div[r].div == both[r].div);
        REQUIRE(div[r].shear == 0);
        REQUIRE(shear[r].shear == both[r].shear);
        REQUIRE(shear[r].div == 0);
    }
    std::ostringstream s;
    strain::write_scale_table(s, div, strain::parse_fields("div"), f.box);
    auto t = io::parse_table(s.str(), "scales");
    REQUIRE(t.columns == std::vector<std::string>{"level", "W", "L", "ncells", "div"});
    REQUIRE(t.at(0, 0) == -1);
    REQUIRE_THROWS_AS(strain::parse_fields("div,rot"), UsageError);
    REQUIRE_THROWS_AS(strain::parse_fields(""), UsageError);
}

TEST_CASE("the null-test shuffle permutes the gradients reproducibly", "[strain][coarse]")
{
    strain::TriangleField f;
    f.box = {0, 1, 0, 1};
    for (int t = 0; t < 100; ++t) {
        f.cx.push_back((t % 10 + 0.5) / 10);
        f.cy.push_back((t / 10 + 0.5) / 10);
        f.area.push_back(0.01);
        f.grad.push_back({double(t), 0, 0, 0.5 * t});
    }
    auto a = f, b = f, c = f;
    strain::shuffle_gradients(a, 7);
    strain::shuffle_gradients(b, 7);
    strain::shuffle_gradients(c, 8);
    auto key = [](const strain::TriangleField& g) {
        std::vector<double> k;
        for (const auto& x : g.grad) k.push_back(x.dudx);
        return k;
    };
    REQUIRE(key(a) == key(b));
    REQUIRE(key(a) != key(c));
    REQUIRE(key(a) != key(f));
    auto sorted = key(a);
    std::sort(sorted.begin(), sorted.end());
    REQUIRE(sorted == key(f));
    // Equal areas: the whole-cell mean is unchanged, finer levels are not.
    auto r0 = strain::coarse_grain(f, {}, 2), r1 = strain::coarse_grain(a, {}, 2);
    REQUIRE(r1[1].div == Approx(r0[1].div).margin(1e-12));
    REQUIRE(r1[0].div == Approx(r0[0].div));
    REQUIRE(r1[3].div != Approx(r0[3].div));
}

TEST_CASE("several shuffles: the mean of the single-shuffle tables, and one is the plain shuffle",
          "[strain][coarse]")
{
    strain::TriangleField f;
    f.box = {0, 2, 0, 1};
    for (int t = 0; t < 64; ++t) {
        f.cx.push_back((t % 8 + 0.5) / 4);
        f.cy.push_back((t / 8 + 0.5) / 8);
        f.area.push_back(0.01 * (1 + t % 3));
        f.grad.push_back({std::sin(t), 0.1 * t, -0.2, std::cos(3.0 * t)});
    }
    auto one = f;
    strain::shuffle_gradients(one, 41);
    const auto plain = strain::coarse_grain(one, {}, 3);
    const auto single = strain::coarse_grain_shuffled(f, {}, 3, 41, 1);
    REQUIRE(single.size() == plain.size());
    for (std::size_t r = 0; r < plain.size(); ++r) {
        CHECK(single[r].div == plain[r].div);
        CHECK(single[r].shear == plain[r].shear);
    }
    const auto three = strain::coarse_grain_shuffled(f, {}, 3, 41, 3);
    for (std::size_t r = 0; r < plain.size(); ++r) {
        double div = 0, shear = 0;
        for (std::uint64_t s = 41; s < 44; ++s) {
            auto g = f;
            strain::shuffle_gradients(g, s);
            const auto rows = strain::coarse_grain(g, {}, 3);
            div += rows[r].div / 3;
            shear += rows[r].shear / 3;
            CHECK(rows[r].L == three[r].L);
        }
        CHECK(three[r].div == Approx(div).epsilon(1e-14));
        CHECK(three[r].shear == Approx(shear).epsilon(1e-14));
    }
    std::ostringstream out;
    const std::uint64_t seed = 41;
    strain::write_scale_table(out, three, {}, f.box, &seed, 3);
    CHECK(out.str().find("# shuffle 41\n# shuffles 3\n") != std::string::npos);
}

namespace {

/// A periodic n × n square lattice of cells of side h, each split into two triangles
/// (centroids at 1/3 and 2/3 of the diagonal), all with area h²/2.
strain::TriangleField lattice(std::size_t n, double h)
{
    strain::TriangleField f;
    f.box = {0, h * static_cast<double>(n), 0, h * static_cast<double>(n)};
    f.box2 = f.box;
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i)
            for (double s : {1.0 / 3, 2.0 / 3}) {
                f.cx.push_back(h * (static_cast<double>(i) + s));
                f.cy.push_back(h * (static_cast<double>(j) + (1 - s)));
                f.area.push_back(h * h / 2);
                f.grad.push_back({});
            }
    return f;
}

/// A standard normal number from two uniforms (Box–Muller), so the test does not depend
/// on the standard library's distributions.
double normal(Random& rng)
{
    const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

} // namespace

TEST_CASE("the fluctuation of an affine field is zero at every level", "[strain][coarse][fluctuation]")
{
    // Triangles of unequal areas anywhere in the cell, every one with the same gradient.
    strain::TriangleField f;
    f.box = {-3, 7, 2, 8};
    f.box2 = f.box;
    Random rng(11);
    const strain::Gradient G{1.3e-3, -4e-4, 7e-4, -2.1e-3};
    for (int t = 0; t < 400; ++t) {
        f.cx.push_back(rng.uniform(-3, 7));
        f.cy.push_back(rng.uniform(2, 8));
        f.area.push_back(rng.uniform(0.01, 0.5));
        f.grad.push_back(G);
    }
    const auto m = strain::mean_gradient(f);
    REQUIRE(m.dudx == Approx(G.dudx).epsilon(1e-15));
    REQUIRE(m.dvdy == Approx(G.dvdy).epsilon(1e-15));
    const auto raw = strain::coarse_grain(f, {}, 4);
    const auto s = strain::subtract_mean_gradient(f);
    REQUIRE(s.dudy == Approx(G.dudy).epsilon(1e-15));
    auto rows = strain::coarse_grain(f, {}, 4);
    for (std::size_t r = 0; r < rows.size(); ++r) {
        // The raw field is G everywhere; its fluctuation is zero to rounding (|G| ~ 2e-3).
        REQUIRE(raw[r].div == Approx(std::abs(G.dudx + G.dvdy)).epsilon(1e-12));
        REQUIRE(rows[r].div <= 1e-18);
        REQUIRE(rows[r].shear <= 1e-18);
        REQUIRE(rows[r].ncells == raw[r].ncells);
    }
    strain::drop_whole_cell(rows);
    REQUIRE(rows.size() == raw.size() - 1);
    REQUIRE(std::none_of(rows.begin(), rows.end(), [](const auto& r) { return r.level == 0; }));
    REQUIRE(rows[0].level == -1);
    REQUIRE(rows[1].level == 1);
}

TEST_CASE("a zero-mean uncorrelated field: the mean |fluctuation divergence| falls as 1/L",
          "[strain][coarse][fluctuation]")
{
    // 256 × 256 × 2 triangles with independent normal gradients plus an affine part.
    // A cell of level k holds m = 2 (256/2^k)^2 triangles of equal area, so its mean
    // divergence is normal with variance 2/m (dudx + dvdy, each of variance 1):
    // <|div|> = sqrt(2/pi) sqrt(2/m), and L = sqrt(m a): <|div|> ∝ 1/L.
    auto f = lattice(256, 1.0);
    Random rng(5);
    for (auto& g : f.grad) g = {normal(rng) + 3, normal(rng), normal(rng) - 1, normal(rng) + 2};
    const auto s = strain::subtract_mean_gradient(f);
    // The subtracted mean is the affine part, up to the noise of 131 072 draws.
    REQUIRE(s.dudx == Approx(3).margin(0.02));
    REQUIRE(s.dvdy == Approx(2).margin(0.02));
    auto rows = strain::coarse_grain(f, {}, 8);
    strain::drop_whole_cell(rows);
    std::vector<double> lnL, lny;
    for (const auto& r : rows) {
        if (r.level < 4) continue; // levels 1 .. 3: at most 64 cells, a noisy mean
        const double m = 2 * std::pow(256.0 / std::ldexp(1.0, r.level), 2);
        REQUIRE(r.L == Approx(std::sqrt(m * 0.5)).epsilon(1e-12));
        // The relative standard error of a mean of |normal| over 4^k cells is
        // sqrt(pi/2 - 1)/2^k = 0.755/2^k: within 3.5 of them.
        REQUIRE(r.div == Approx(std::sqrt(2 / M_PI) * std::sqrt(2 / m)).epsilon(2.7 / std::ldexp(1.0, r.level) + 1e-3));
        lnL.push_back(std::log(r.L));
        lny.push_back(std::log(r.div));
    }
    // Least-squares slope of ln <|div|> against ln L over levels 4 .. 8 (its noise ~0.02).
    const double n = static_cast<double>(lnL.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < lnL.size(); ++k) {
        sx += lnL[k], sy += lny[k], sxx += lnL[k] * lnL[k], sxy += lnL[k] * lny[k];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    REQUIRE(slope == Approx(-1).margin(0.05));
}

TEST_CASE("the shuffled fluctuation subtracts each shuffle's own mean", "[strain][coarse][fluctuation]")
{
    auto f = hand_made();
    const auto rows = strain::coarse_grain_shuffled(f, {}, 1, 3, 1, true);
    auto g = f;
    strain::shuffle_gradients(g, 3);
    strain::subtract_mean_gradient(g);
    const auto want = strain::coarse_grain(g, {}, 1);
    REQUIRE(rows.size() == want.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
        REQUIRE(rows[r].div == Approx(want[r].div).margin(1e-15));
        REQUIRE(rows[r].shear == Approx(want[r].shear).margin(1e-15));
    }
    REQUIRE(rows[1].div == Approx(0).margin(1e-15)); // level 0: the whole cell
}

TEST_CASE("the cell's strain comes from the two boxes", "[strain][coarse][fluctuation]")
{
    strain::TriangleField f;
    f.box = {1, 5, -1, 1};
    f.box2 = {0.9, 5.1, -1, 0.99};
    const auto g = strain::cell_gradient(f);
    REQUIRE(g.dudx == Approx(0.05));
    REQUIRE(g.dvdy == Approx(-0.005));
    REQUIRE(g.dudy == 0);
    REQUIRE(g.dvdx == 0);
}
