// Tests of lib/strain/displacement and lib/strain/gradient: unwrapping, matching
// by id, triangle gradients under affine and periodic fields, degenerate triangles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/table.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"

using namespace gran;

namespace {

/// Random grains in a box with a non-zero origin, shuffled ids and image counters.
io::Configuration random_grains(std::size_t n, std::uint64_t seed, Box box)
{
    Random rng(seed);
    io::Configuration c;
    c.box = box;
    c.has_images = true;
    c.resize(n);
    std::vector<std::int64_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::int64_t>(5 * i + 2);
    rng.shuffle(ids);
    for (std::size_t i = 0; i < n; ++i) {
        c.id[i] = ids[i];
        c.x[i] = rng.uniform(box.xlo, box.xhi);
        c.y[i] = rng.uniform(box.ylo, box.yhi);
        c.radius[i] = rng.uniform(0.5, 1.5);
        c.ix[i] = static_cast<std::int32_t>(rng.below(5)) - 2;
        c.iy[i] = static_cast<std::int32_t>(rng.below(5)) - 2;
    }
    return c;
}

/// The t2 configuration: every grain's unwrapped position mapped affinely from box a.box
/// onto box2, plus a fluctuation f(x, y) periodic in a.box, wrapped into box2. Rows are
/// written in reverse order, so matching by id is exercised.
template <class F>
io::Configuration deformed(const io::Configuration& a, Box box2, F fluct, bool images = true)
{
    io::Configuration b = a;
    b.box = box2;
    b.has_images = images;
    const double fx = box2.lx() / a.box.lx(), fy = box2.ly() / a.box.ly();
    const std::size_t n = a.size();
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = n - 1 - k;
        const double xu = a.x_unwrapped(i), yu = a.y_unwrapped(i);
        const Vec2 f = fluct(a.x[i], a.y[i]);
        double x = box2.xlo + (xu - a.box.xlo) * fx + f.x, y = box2.ylo + (yu - a.box.ylo) * fy + f.y;
        std::int32_t ix = 0, iy = 0;
        wrap_coordinate(x, ix, box2.xlo, box2.lx());
        wrap_coordinate(y, iy, box2.ylo, box2.ly());
        b.id[k] = a.id[i];
        b.x[k] = x;
        b.y[k] = y;
        b.radius[k] = a.radius[i];
        b.ix[k] = images ? ix : 0;
        b.iy[k] = images ? iy : 0;
    }
    return b;
}

Vec2 no_fluctuation(double, double) { return {0, 0}; }

const Box box1{-3.25, 17.9, 5.5, 21.125};
// Compressed by 2e-3 along y, expanded by 1e-3 along x, and moved.
const Box box2{-3.25 + 0.4, -3.25 + 0.4 + 21.15 * 1.001, 5.5 - 0.15, 5.5 - 0.15 + 15.625 * 0.998};

} // namespace

TEST_CASE("displacements match grains by id and unwrap with image counters", "[strain][displacement]")
{
    auto a = random_grains(50, 1, box1);
    auto b = deformed(a, box2, no_fluctuation);
    strain::Unwrap how;
    auto d = strain::displacements(a, b, "a", "b", &how);
    REQUIRE(how == strain::Unwrap::images);
    REQUIRE(d.size() == 50);
    REQUIRE(std::is_sorted(d.id.begin(), d.id.end()));
    for (std::size_t k = 0; k < d.size(); ++k) {
        // The copy at (x, y) in box 1 goes to its affine image in box 2.
        const double ex = box2.xlo + (d.x[k] - box1.xlo) * 1.001 - d.x[k];
        const double ey = box2.ylo + (d.y[k] - box1.ylo) * 0.998 - d.y[k];
        REQUIRE(d.u[k] == Approx(ex).margin(1e-12));
        REQUIRE(d.v[k] == Approx(ey).margin(1e-12));
        REQUIRE(d.x[k] >= box1.xlo);
        REQUIRE(d.x[k] < box1.xhi);
    }
    SECTION("the minimum image gives the same answer without image counters")
    {
        auto a0 = a, b0 = deformed(a, box2, no_fluctuation, false);
        a0.has_images = false;
        auto d0 = strain::displacements(a0, b0, "a", "b", &how);
        REQUIRE(how == strain::Unwrap::minimum_image);
        for (std::size_t k = 0; k < d.size(); ++k) {
            REQUIRE(d0.u[k] == Approx(d.u[k]).margin(1e-12));
            REQUIRE(d0.v[k] == Approx(d.v[k]).margin(1e-12));
        }
    }
}

TEST_CASE("the minimum image follows a grain across the boundary and refuses large motions",
          "[strain][displacement]")
{
    io::Configuration a;
    a.box = {10, 20, -5, 5};
    a.resize(2);
    a.id = {1, 2};
    a.x = {19.99, 15};
    a.y = {0, -4.995};
    a.radius = {0.5, 0.5};
    io::Configuration b = a;
    b.x = {10.01, 15};  // moved +0.02 across x = 20
    b.y = {0, 4.995};   // moved −0.01 across y = −5
    auto d = strain::displacements(a, b, "a", "b");
    REQUIRE(d.u[0] == Approx(0.02).margin(1e-12));
    REQUIRE(d.v[1] == Approx(-0.01).margin(1e-12));
    b.x[1] = 15 + 2.6; // over a quarter of the 10-wide cell
    REQUIRE_THROWS_WITH(strain::displacements(a, b, "a", "b"), Catch::Contains("minimum image cannot resolve"));
}

TEST_CASE("different grain sets are refused naming the missing grain", "[strain][displacement]")
{
    auto a = random_grains(10, 2, box1);
    auto b = a;
    b.id[3] = 1000;
    REQUIRE_THROWS_AS(strain::displacements(a, b, "a", "b"), InputError);
    REQUIRE_THROWS_WITH(strain::displacements(a, b, "a", "b"), Catch::Contains("(present in a)"));
    auto c = a;
    c.resize(9);
    REQUIRE_THROWS_WITH(strain::displacements(a, c, "a", "c"), Catch::Contains("a has 10 grains, c has 9"));
}

TEST_CASE("the displacement table round-trips through text", "[strain][displacement]")
{
    auto a = random_grains(30, 3, box1);
    auto d = strain::displacements(a, deformed(a, box2, no_fluctuation), "a", "b");
    std::ostringstream s;
    strain::write_displacements(s, d);
    auto e = strain::displacements_from_table(io::parse_table(s.str(), "t"));
    REQUIRE(e.box.xlo == d.box.xlo);
    REQUIRE(e.box2.ly() == Approx(d.box2.ly()).epsilon(1e-15));
    REQUIRE(e.id == d.id);
    REQUIRE(e.u == d.u);
    REQUIRE(e.x == d.x);
}

TEST_CASE("the gradient of a linear field is exact on any triangle", "[strain][gradient]")
{
    // u = G·x with G = [[a, b], [c, d]].
    const double a = 0.3, b = -1.2, c = 2.5, d = 0.01;
    auto field = [&](Vec2 p) { return Vec2{a * p.x + b * p.y, c * p.x + d * p.y}; };
    const Vec2 p0{1, 2}, p1{4, 2.5}, p2{0.5, 7};
    auto g = strain::gradient(p1 - p0, p2 - p0, field(p1) - field(p0), field(p2) - field(p0));
    REQUIRE(g.dudx == Approx(a));
    REQUIRE(g.dudy == Approx(b));
    REQUIRE(g.dvdx == Approx(c));
    REQUIRE(g.dvdy == Approx(d));
    REQUIRE(strain::divergence(g) == Approx(a + d));
    // Shear invariant: sqrt((a − d)² + (b + c)²); a rotation has none.
    REQUIRE(strain::shear(g) == Approx(std::hypot(a - d, b + c)));
    REQUIRE(strain::shear({0, -0.7, 0.7, 0}) == Approx(0).margin(1e-15));
}

TEST_CASE("degenerate triangles give finite gradients", "[strain][gradient]")
{
    // Collinear: the fit along the line recovers the derivative along it.
    auto g = strain::gradient({2, 0}, {1, 0}, {0.2, 0.4}, {0.1, 0.2});
    REQUIRE(std::isfinite(g.dudx + g.dudy + g.dvdx + g.dvdy));
    REQUIRE(g.dudx == Approx(0.1));
    REQUIRE(g.dvdx == Approx(0.2));
    REQUIRE(g.dudy == 0);
    // Nearly collinear (|2A| = 1e-14 for edges of length 1): no amplification.
    auto h = strain::gradient({1, 0}, {0.5, 1e-14}, {0, 0}, {0, 1e-3});
    REQUIRE(std::abs(h.dvdy) < 1e-2);
    // Inverted by rounding (clockwise): finite as well.
    auto k = strain::gradient({1, 0}, {0.5, -1e-15}, {0.1, 0}, {0.05, 0});
    REQUIRE(k.dudx == Approx(0.1));
    // Three coincident points: zero.
    auto z = strain::gradient({0, 0}, {0, 0}, {1, 1}, {1, 1});
    REQUIRE(z.dudx == 0);
    REQUIRE(z.dvdy == 0);
}

TEST_CASE("affine motion of a deformed cell: every triangle has the affine gradient", "[strain][gradient]")
{
    auto a = random_grains(400, 4, box1);
    for (bool images : {true, false}) {
        auto b = deformed(a, box2, no_fluctuation, images);
        auto d = strain::displacements(a, b, "a", "b");
        auto f = strain::triangulate_gradients(d);
        REQUIRE(f.size() == 800);
        std::size_t boundary = 0;
        for (std::size_t t = 0; t < f.size(); ++t) {
            // Rounding: displacements ~0.5 known to ~1e-15, edges ~1: gradients to ~1e-14.
            REQUIRE(f.grad[t].dudx == Approx(1.001 - 1).margin(1e-11));
            REQUIRE(f.grad[t].dvdy == Approx(0.998 - 1).margin(1e-11));
            REQUIRE(f.grad[t].dudy == Approx(0).margin(1e-11));
            REQUIRE(f.grad[t].dvdx == Approx(0).margin(1e-11));
            REQUIRE(f.cx[t] >= box1.xlo);
            REQUIRE(f.cx[t] < box1.xhi);
            REQUIRE(f.cy[t] >= box1.ylo);
            REQUIRE(f.cy[t] < box1.yhi);
            REQUIRE(f.i[t] < f.j[t]);
            REQUIRE(f.i[t] < f.k[t]);
        }
        // Boundary triangles are among them: some vertex is more than a cell-half away.
        auto e = strain::triangulate_gradients(d, true);
        for (std::size_t t = 0; t < e.size(); ++t)
            for (int v = 0; v < 3; ++v)
                if (e.vertices[6 * t + 2 * v] < box1.xlo || e.vertices[6 * t + 2 * v] >= box1.xhi) ++boundary;
        REQUIRE(boundary > 10);
    }
}

TEST_CASE("affine plus a periodic fluctuation: the area-weighted mean gradient is the affine part",
          "[strain][gradient]")
{
    auto a = random_grains(500, 5, box1);
    const double kx = 2 * M_PI / box1.lx(), ky = 2 * M_PI / box1.ly();
    auto fluct = [&](double x, double y) {
        const double px = x - box1.xlo, py = y - box1.ylo;
        return Vec2{0.05 * std::sin(kx * px + 0.3) * std::cos(2 * ky * py),
                    0.03 * std::cos(3 * kx * px) * std::sin(ky * py + 1.1) + 0.01 * std::sin(kx * px - ky * py)};
    };
    auto d = strain::displacements(a, deformed(a, box2, fluct), "a", "b");
    auto f = strain::triangulate_gradients(d);
    double area = 0;
    strain::Gradient mean;
    double spread = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
        area += f.area[t];
        mean.dudx += f.area[t] * f.grad[t].dudx;
        mean.dudy += f.area[t] * f.grad[t].dudy;
        mean.dvdx += f.area[t] * f.grad[t].dvdx;
        mean.dvdy += f.area[t] * f.grad[t].dvdy;
        spread = std::max(spread, std::abs(f.grad[t].dudx - 1e-3));
    }
    REQUIRE(area == Approx(box1.area()).epsilon(1e-12));
    REQUIRE(spread > 1e-3); // the fluctuation is really there
    // Sums of 1000 terms of size ~1e-2 · area: rounding well below 1e-13.
    REQUIRE(mean.dudx / area == Approx(1e-3).margin(1e-13));
    REQUIRE(mean.dvdy / area == Approx(-2e-3).margin(1e-13));
    REQUIRE(mean.dudy / area == Approx(0).margin(1e-13));
    REQUIRE(mean.dvdx / area == Approx(0).margin(1e-13));
}

TEST_CASE("the triangle table is canonical: independent of input order and round-trips",
          "[strain][gradient]")
{
    auto a = random_grains(120, 6, box1);
    auto d = strain::displacements(a, deformed(a, box2, no_fluctuation), "a", "b");
    // Shuffle the rows of the displacement field.
    auto e = d;
    Random rng(9);
    std::vector<std::size_t> perm(d.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    rng.shuffle(perm);
    for (std::size_t i = 0; i < perm.size(); ++i) {
        e.id[i] = d.id[perm[i]];
        e.x[i] = d.x[perm[i]];
        e.y[i] = d.y[perm[i]];
        e.u[i] = d.u[perm[i]];
        e.v[i] = d.v[perm[i]];
    }
    std::ostringstream s1, s2;
    strain::write_triangles(s1, strain::triangulate_gradients(d));
    strain::write_triangles(s2, strain::triangulate_gradients(e));
    REQUIRE(s1.str() == s2.str());
    auto back = strain::triangles_from_table(io::parse_table(s1.str(), "t"));
    std::ostringstream s3;
    strain::write_triangles(s3, back);
    REQUIRE(s3.str() == s1.str());
}

TEST_CASE("near-duplicate grains give finite gradients and the right mean", "[strain][gradient]")
{
    auto a = random_grains(80, 8, box1);
    // Grain 1 sits 1e-9 from grain 0 (and moves with the affine field plus a kick).
    a.x[1] = a.x[0] + 1e-9;
    a.y[1] = a.y[0];
    a.ix[1] = a.ix[0];
    a.iy[1] = a.iy[0];
    auto b = deformed(a, box2, no_fluctuation);
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.id[k] == a.id[1]) b.x[k] += 1e-3;
    auto f = strain::triangulate_gradients(strain::displacements(a, b, "a", "b"));
    REQUIRE(f.size() == 160);
    double area = 0, mean = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
        REQUIRE(std::isfinite(f.grad[t].dudx + f.grad[t].dudy + f.grad[t].dvdx + f.grad[t].dvdy));
        area += f.area[t];
        mean += f.area[t] * f.grad[t].dudx;
    }
    // The kick is a localised fluctuation: the area-weighted mean is still the affine part.
    REQUIRE(area == Approx(box1.area()).epsilon(1e-12));
    REQUIRE(mean / area == Approx(1e-3).margin(1e-12));
}
