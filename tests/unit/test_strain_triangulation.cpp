// Tests of lib/strain/triangulation: the periodic Delaunay triangulation on
// lattices (co-circular points), random sets, degenerate sets, small N.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "core/random.hpp"
#include "strain/triangulation.hpp"

using namespace gran;
using strain::PeriodicTriangle;

namespace {

struct Points {
    Box box;
    std::vector<double> x, y;
    void add(double px, double py)
    {
        std::int32_t m = 0;
        wrap_coordinate(px, m, box.xlo, box.lx());
        wrap_coordinate(py, m, box.ylo, box.ly());
        x.push_back(px);
        y.push_back(py);
    }
};

Vec2 position(const Points& p, const PeriodicTriangle& t, int k)
{
    return {p.x[t.v[k]] + t.nx[k] * p.box.lx(), p.y[t.v[k]] + t.ny[k] * p.box.ly()};
}

double signed_area(const Points& p, const PeriodicTriangle& t)
{
    Vec2 a = position(p, t, 0), b = position(p, t, 1), c = position(p, t, 2);
    return 0.5 * cross(b - a, c - a);
}

/// A valid periodic triangulation: 2N counter-clockwise triangles covering the
/// cell, and every periodic edge shared by exactly two triangles, once each way.
void require_periodic_triangulation(const Points& p, const std::vector<PeriodicTriangle>& tris)
{
    const std::size_t n = p.x.size();
    REQUIRE(tris.size() == 2 * n);
    long double total = 0; // long double: naive double summation of 10^5 areas drifts by ~1e-12
    // Directed edge (a, b, shift of b relative to a) -> count.
    std::map<std::tuple<std::uint32_t, std::uint32_t, int, int>, int> edges;
    for (const auto& t : tris) {
        const double a = signed_area(p, t);
        REQUIRE(a > 0);
        total += a;
        for (int k = 0; k < 3; ++k) {
            int l = (k + 1) % 3;
            edges[{t.v[k], t.v[l], t.nx[l] - t.nx[k], t.ny[l] - t.ny[k]}] += 1;
        }
    }
    // Each area carries rounding of ~1e-14 relative (coordinates ~ the cell size).
    REQUIRE(static_cast<double>(total) == Approx(p.box.area()).epsilon(1e-12));
    REQUIRE(edges.size() == 6 * n); // 3N periodic edges, each once in each direction
    for (const auto& [e, count] : edges) {
        REQUIRE(count == 1);
        auto [a, b, sx, sy] = e;
        REQUIRE(edges.count({b, a, -sx, -sy}) == 1);
    }
}

/// Brute-force Delaunay check: no copy of any point strictly inside a circumcircle.
void require_empty_circumcircles(const Points& p, const std::vector<PeriodicTriangle>& tris)
{
    for (const auto& t : tris) {
        Vec2 a = position(p, t, 0), b = position(p, t, 1), c = position(p, t, 2);
        Vec2 e1 = b - a, e2 = c - a;
        double d = 2 * cross(e1, e2);
        Vec2 u{(e2.y * norm2(e1) - e1.y * norm2(e2)) / d, (e1.x * norm2(e2) - e2.x * norm2(e1)) / d};
        Vec2 centre = a + u;
        double r2 = norm2(u);
        for (std::size_t i = 0; i < p.x.size(); ++i)
            for (int sx = -2; sx <= 2; ++sx)
                for (int sy = -2; sy <= 2; ++sy) {
                    Vec2 q{p.x[i] + sx * p.box.lx(), p.y[i] + sy * p.box.ly()};
                    // A point inside by more than rounding would violate the Delaunay property.
                    REQUIRE(norm2(q - centre) >= r2 * (1 - 1e-9));
                }
    }
}

/// The set of triangles as rotation-normalised vertex triples (grain indices).
std::multiset<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> triples(const std::vector<PeriodicTriangle>& tris)
{
    std::multiset<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> s;
    for (const auto& t : tris) {
        int f = 0;
        for (int k = 1; k < 3; ++k)
            if (t.v[k] < t.v[f]) f = k;
        s.insert({t.v[f], t.v[(f + 1) % 3], t.v[(f + 2) % 3]});
    }
    return s;
}

} // namespace

TEST_CASE("a square lattice gives exactly 2N triangles covering the cell", "[strain][triangulation]")
{
    for (int side : {1, 2, 3, 8}) {
        Points p;
        p.box = {-3.5, -3.5 + side * 1.0, 2.0, 2.0 + side * 1.0};
        for (int i = 0; i < side; ++i)
            for (int j = 0; j < side; ++j) p.add(p.box.xlo + i, p.box.ylo + j);
        auto tris = strain::periodic_delaunay(p.x, p.y, p.box);
        require_periodic_triangulation(p, tris);
    }
}

TEST_CASE("rectangular lattices in rectangular cells with inexact spacings triangulate consistently",
          "[strain][triangulation]")
{
    // 0.1 and 0.3 are not representable: the copies of the cell differ by rounding
    // unless the triangulation snaps them to exact translates.
    for (auto [nx, ny, ax, ay] : {std::tuple{7, 5, 0.1, 0.3}, std::tuple{12, 3, 0.7, 0.7}, std::tuple{5, 16, 1.3, 0.1}}) {
        Points p;
        p.box = {0.1, 0.1 + nx * ax, -7.3, -7.3 + ny * ay};
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) p.add(0.1 + (i + 0.5) * ax, -7.3 + (j + 0.25) * ay);
        auto tris = strain::periodic_delaunay(p.x, p.y, p.box);
        require_periodic_triangulation(p, tris);
        require_empty_circumcircles(p, tris);
    }
}

TEST_CASE("hexagonal and honeycomb lattices give exactly 2N triangles", "[strain][triangulation]")
{
    const double h = std::sqrt(3.0) / 2;
    SECTION("triangular lattice")
    {
        const int nx = 6, ny = 8; // ny even for periodicity
        Points p;
        p.box = {0, nx * 1.0, 0, ny * h};
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) p.add(i + 0.5 * (j % 2), j * h);
        auto tris = strain::periodic_delaunay(p.x, p.y, p.box);
        require_periodic_triangulation(p, tris);
        require_empty_circumcircles(p, tris);
    }
    SECTION("honeycomb: six co-circular points around every empty hexagon")
    {
        const int nx = 4, ny = 4;
        Points p;
        p.box = {5, 5 + nx * 3.0, -1, -1 + ny * 2 * h};
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                double x0 = 5 + 3.0 * i, y0 = -1 + 2 * h * j;
                p.add(x0, y0);
                p.add(x0 + 1, y0);
                p.add(x0 + 1.5, y0 + h);
                p.add(x0 + 2.5, y0 + h);
            }
        auto tris = strain::periodic_delaunay(p.x, p.y, p.box);
        require_periodic_triangulation(p, tris);
        require_empty_circumcircles(p, tris);
    }
}

TEST_CASE("random points: a Delaunay triangulation, independent of translation and order",
          "[strain][triangulation]")
{
    Random rng(42);
    Points p;
    p.box = {-10, 15, 3, 21}; // 25 × 18
    const int n = 150;
    for (int i = 0; i < n; ++i) p.add(rng.uniform(p.box.xlo, p.box.xhi), rng.uniform(p.box.ylo, p.box.yhi));
    auto tris = strain::periodic_delaunay(p.x, p.y, p.box);
    require_periodic_triangulation(p, tris);
    require_empty_circumcircles(p, tris);

    // Shifted by a third of the cell (and wrapped): the same triangles.
    Points q;
    q.box = p.box;
    for (int i = 0; i < n; ++i) q.add(p.x[i] + 25.0 / 3, p.y[i] - 5.5);
    REQUIRE(triples(strain::periodic_delaunay(q.x, q.y, q.box)) == triples(tris));

    // Reversed input order: the same triangles, up to the renumbering.
    Points r;
    r.box = p.box;
    for (int i = n - 1; i >= 0; --i) r.add(p.x[i], p.y[i]);
    auto tr = strain::periodic_delaunay(r.x, r.y, r.box);
    for (auto& t : tr)
        for (auto& v : t.v) v = static_cast<std::uint32_t>(n - 1) - v;
    REQUIRE(triples(tr) == triples(tris));
}

TEST_CASE("a sparse set whose triangles span the cell still triangulates", "[strain][triangulation]")
{
    // Few points: circumcircles comparable with the cell, so the ghost margin must grow.
    Random rng(3);
    for (int n : {1, 2, 3, 5}) {
        Points p;
        p.box = {0, 10, 0, 4};
        for (int i = 0; i < n; ++i) p.add(rng.uniform(0, 10), rng.uniform(0, 4));
        strain::TriangulationInfo info;
        auto tris = strain::periodic_delaunay(p.x, p.y, p.box, nullptr, &info);
        require_periodic_triangulation(p, tris);
        REQUIRE(info.attempts >= 1);
    }
}

TEST_CASE("collinear points give a valid periodic triangulation", "[strain][triangulation]")
{
    SECTION("one row along x")
    {
        Points p;
        p.box = {0, 10, 0, 10};
        for (int i = 0; i < 10; ++i) p.add(i + 0.5, 3.0);
        require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    }
    SECTION("one row along the diagonal of an elongated cell")
    {
        Points p;
        p.box = {0, 20, 0, 2};
        for (int i = 0; i < 10; ++i) p.add(2.0 * i + 0.25, 0.2 * i + 0.1);
        require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    }
}

TEST_CASE("coincident points are refused with a message naming both grains", "[strain][triangulation]")
{
    Points p;
    p.box = {0, 5, 0, 5};
    p.add(1, 1);
    p.add(2, 3);
    p.add(1, 1);
    p.add(4, 4);
    std::vector<std::int64_t> ids{10, 20, 30, 40};
    REQUIRE_THROWS_WITH(strain::periodic_delaunay(p.x, p.y, p.box, &ids),
                        Catch::Contains("grains 10 and 30 are at the same position"));
    // The same point at both edges of a periodic cell is a duplicate too.
    Points q;
    q.box = {0, 5, 0, 5};
    q.add(0, 2);
    q.add(3, 3);
    q.x.push_back(std::nextafter(5.0, 0.0));
    q.y.push_back(2);
    REQUIRE_THROWS_AS(strain::periodic_delaunay(q.x, q.y, q.box), Failure);
    Points empty;
    REQUIRE_THROWS_AS(strain::periodic_delaunay(empty.x, empty.y, empty.box), Failure);
}

TEST_CASE("lattices with arbitrary origins and spacings triangulate consistently", "[strain][triangulation]")
{
    // Far-from-zero origins and spacings that are not representable: shifted copies of
    // the cell are not exact translates in floating point, and co-circular quadruples
    // would be split differently in different copies without the snapping.
    Random rng(11);
    for (int trial = 0; trial < 40; ++trial) {
        const int nx = 3 + static_cast<int>(rng.below(6)), ny = 3 + static_cast<int>(rng.below(6));
        const double ax = rng.uniform(0.05, 3), ay = trial % 2 ? ax : rng.uniform(0.05, 3);
        Points p;
        const double x0 = rng.uniform(-1e3, 1e3), y0 = rng.uniform(-1e3, 1e3);
        p.box = {x0, x0 + nx * ax, y0, y0 + ny * ay};
        const double fx = rng.uniform(0, 1), fy = rng.uniform(0, 1);
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) p.add(x0 + (i + fx) * ax, y0 + (j + fy) * ay);
        require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    }
}

TEST_CASE("honeycombs with arbitrary origins and scales triangulate consistently", "[strain][triangulation]")
{
    // Six rounded, nearly co-circular points per hexagon: without snapping the copies to
    // exact translates, about a third of these cells came out with a wrong triangle count.
    Random rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        const int nx = 1 + static_cast<int>(rng.below(5)), ny = 1 + static_cast<int>(rng.below(5));
        const double s = rng.uniform(0.01, 5), h = std::sqrt(3.0) / 2 * s;
        const double x0 = trial % 2 ? rng.uniform(-1e2, 1e2) : 0, y0 = trial % 2 ? rng.uniform(-1e2, 1e2) : 0;
        Points p;
        p.box = {x0, x0 + nx * 3 * s, y0, y0 + ny * 2 * h};
        const double fx = rng.uniform(0, 1) * s, fy = rng.uniform(0, 1) * s;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const double X = x0 + fx + 3 * s * i, Y = y0 + fy + 2 * h * j;
                p.add(X, Y);
                p.add(X + s, Y);
                p.add(X + 1.5 * s, Y + h);
                p.add(X + 2.5 * s, Y + h);
            }
        require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    }
}

TEST_CASE("lattices perturbed at every scale down to rounding stay valid triangulations",
          "[strain][triangulation]")
{
    // Nearly co-circular quadruples: perturbations from far below the snapping grid
    // (which snaps them back onto the lattice) to well above it.
    Random rng(13);
    for (double eps : {1e-17, 1e-15, 1e-13, 1e-11, 1e-9, 1e-6}) {
        Points p;
        p.box = {-1.7, -1.7 + 9 * 0.7, 3.1, 3.1 + 7 * 0.9};
        for (int i = 0; i < 9; ++i)
            for (int j = 0; j < 7; ++j)
                p.add(-1.7 + (i + 0.3) * 0.7 + eps * rng.uniform(-1, 1), 3.1 + (j + 0.6) * 0.9 + eps * rng.uniform(-1, 1));
        require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    }
}

TEST_CASE("nearly coincident points triangulate with tiny but valid triangles", "[strain][triangulation]")
{
    Random rng(17);
    Points p;
    p.box = {0, 10, 0, 10};
    for (int i = 0; i < 40; ++i) p.add(rng.uniform(0, 10), rng.uniform(0, 10));
    p.add(p.x[3] + 1e-9, p.y[3]);          // a near-duplicate, 1e-10 of the cell away
    p.add(p.x[5] + 1e-11, p.y[5] - 1e-11); // three steps of the snapping grid (3.6e-12 here)
    require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
}

TEST_CASE("a 45 000-point random set and a 200 x 200 square lattice triangulate exactly", "[strain][triangulation][.][slow]")
{
    Random rng(23);
    Points p;
    p.box = {-211.3, 236.9, 17.25, 447.5};
    for (int i = 0; i < 45000; ++i) p.add(rng.uniform(p.box.xlo, p.box.xhi), rng.uniform(p.box.ylo, p.box.yhi));
    require_periodic_triangulation(p, strain::periodic_delaunay(p.x, p.y, p.box));
    Points q;
    q.box = {0.1, 0.1 + 200 * 1.1, 0.3, 0.3 + 200 * 1.1};
    for (int i = 0; i < 200; ++i)
        for (int j = 0; j < 200; ++j) q.add(0.1 + (i + 0.5) * 1.1, 0.3 + (j + 0.5) * 1.1);
    require_periodic_triangulation(q, strain::periodic_delaunay(q.x, q.y, q.box));
}
