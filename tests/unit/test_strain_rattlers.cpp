// Tests of lib/strain/rattlers: contacts in the periodic cell (cell list against brute
// force), iterative removal on hand-built packings with known rattlers, and the
// three rattler choices of the gradient field on an affine field with noisy rattlers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "strain/rattlers.hpp"

using namespace gran;
using namespace gran::strain;

namespace {

struct Disks {
    Box box;
    std::vector<double> x, y, r;
    void add(double px, double py, double pr)
    {
        x.push_back(px);
        y.push_back(py);
        r.push_back(pr);
    }
};

/// n x n square lattice of disks of radius 0.5 at spacing a < 1 (each touches its 4
/// neighbours, overlap 1 − a), with a disk of radius rh at the centre of each hole
/// listed in holes (hole (i, j) is the square whose lower-left grain is (i, j)).
Disks lattice_with_holes(int n, double a, const std::vector<std::pair<int, int>>& holes, double rh,
                         double x0 = 0, double y0 = 0)
{
    Disks d;
    d.box = {x0, x0 + n * a, y0, y0 + n * a};
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) d.add(d.box.xlo + (i + 0.25) * a, d.box.ylo + (j + 0.25) * a, 0.5);
    for (auto [i, j] : holes) d.add(d.box.xlo + (i + 0.75) * a, d.box.ylo + (j + 0.75) * a, rh);
    return d;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_contacts(const Disks& d)
{
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::size_t i = 0; i < d.x.size(); ++i)
        for (std::size_t j = i + 1; j < d.x.size(); ++j) {
            const Vec2 s = d.box.minimum_image({d.x[j] - d.x[i], d.y[j] - d.y[i]});
            if (d.r[i] + d.r[j] - std::sqrt(norm2(s)) > 0) out.emplace_back(std::uint32_t(i), std::uint32_t(j));
        }
    return out;
}

DisplacementField field_of(const Disks& d)
{
    DisplacementField f;
    f.box = d.box;
    f.box2 = d.box;
    f.resize(d.x.size());
    for (std::size_t i = 0; i < d.x.size(); ++i) {
        f.id[i] = static_cast<std::int64_t>(3 * i + 1);
        f.x[i] = d.x[i];
        f.y[i] = d.y[i];
        f.r[i] = d.r[i];
    }
    return f;
}

} // namespace

TEST_CASE("a square lattice with small disks in its holes: exactly those disks are rattlers",
          "[strain][rattlers]")
{
    const std::vector<std::pair<int, int>> holes{{0, 0}, {3, 5}, {7, 7}, {9, 2}};
    // Origin away from 0 and the last hole column wrapping across the boundary.
    const Disks d = lattice_with_holes(10, 0.98, holes, 0.1, -4.5, 12.25);
    const Rattlers rat = find_rattlers(d.x, d.y, d.r, d.box, 2);
    REQUIRE(rat.count == holes.size());
    for (std::size_t i = 0; i < 100; ++i) {
        CHECK(rat.rattler[i] == 0);
        CHECK(rat.contacts[i] == 4);  // every lattice disk keeps its 4 neighbours, across the boundary too
    }
    for (std::size_t i = 100; i < d.x.size(); ++i) CHECK(rat.rattler[i] == 1);
    CHECK(rat.pairs == 200);  // 2 n^2 bonds of the periodic square lattice
    CHECK(rat.fraction() == Approx(4.0 / 104));
    // Threshold 5: the lattice itself has only 4 contacts per grain, so everything goes.
    CHECK(find_rattlers(d.x, d.y, d.r, d.box, 5).count == d.x.size());
}

TEST_CASE("iterative removal follows a chain back to the load-bearing grains", "[strain][rattlers]")
{
    // Three mutually touching disks (2 contacts each), a disk D touching the first
    // and a disk E touching only D, and an isolated disk F, in a large cell.
    Disks d;
    d.box = {0, 20, 0, 20};
    d.add(5, 5, 1);
    d.add(6.9, 5, 1);
    d.add(5.95, 5 + 1.9 * std::sqrt(3.0) / 2, 1);
    d.add(3.1, 5, 1);   // D
    d.add(1.2, 5, 1);   // E
    d.add(15, 15, 1);   // F
    // K = 2: E has one contact; without E, D has one: both go, the triangle stays.
    const Rattlers two = find_rattlers(d.x, d.y, d.r, d.box, 2);
    CHECK(std::vector<int>(two.rattler.begin(), two.rattler.end()) == std::vector<int>{0, 0, 0, 1, 1, 1});
    CHECK(two.contacts[0] == 2);  // D no longer counts
    // A single pass would have found E and F only.
    CHECK(two.count == 3);
    // K = 3: the triangle's grains have 2 contacts once D is gone: everything goes.
    CHECK(find_rattlers(d.x, d.y, d.r, d.box, 3).count == 6);
    // K = 1: only the isolated disk.
    const Rattlers one = find_rattlers(d.x, d.y, d.r, d.box, 1);
    CHECK(std::vector<int>(one.rattler.begin(), one.rattler.end()) == std::vector<int>{0, 0, 0, 0, 0, 1});

    // The result does not depend on the order of the grains.
    std::vector<std::size_t> perm{4, 2, 5, 0, 3, 1};
    Disks p;
    p.box = d.box;
    for (std::size_t k : perm) p.add(d.x[k], d.y[k], d.r[k]);
    const Rattlers q = find_rattlers(p.x, p.y, p.r, p.box, 2);
    for (std::size_t k = 0; k < perm.size(); ++k) CHECK(q.rattler[k] == two.rattler[perm[k]]);
}

TEST_CASE("contacts across the periodic boundary hold a ring together", "[strain][rattlers]")
{
    // Ten disks in a row along x: each touches its two neighbours only if the row
    // closes on itself through the boundary.
    auto ring = [](double lx) {
        Disks d;
        d.box = {-3, -3 + lx, 1, 11};
        for (int i = 0; i < 10; ++i) d.add(-3 + 0.3 + 0.98 * i, 6, 0.5);
        return d;
    };
    const Disks closed = ring(9.8);
    const auto c = contacts(closed.x, closed.y, closed.r, closed.box);
    CHECK(c.size() == 10);
    CHECK(std::find(c.begin(), c.end(), std::pair<std::uint32_t, std::uint32_t>{0, 9}) != c.end());
    CHECK(find_rattlers(closed.x, closed.y, closed.r, closed.box, 2).count == 0);
    // Opened by a gap at the boundary, the chain unravels from both ends.
    const Disks open = ring(10.5);
    CHECK(contacts(open.x, open.y, open.r, open.box).size() == 9);
    CHECK(find_rattlers(open.x, open.y, open.r, open.box, 2).count == 10);
}

TEST_CASE("the cell list finds exactly the contacts of a brute-force search", "[strain][rattlers]")
{
    Random rng(11);
    for (double side : {4.0, 13.0, 61.0}) {  // 4: three cells narrower than a cutoff (the brute-force path)
        Disks d;
        d.box = {2.5, 2.5 + side, -1, -1 + 0.8 * side};
        const std::size_t n = static_cast<std::size_t>(side * 0.8 * side);  // about 3 contacts per disk
        for (std::size_t i = 0; i < n; ++i)
            d.add(rng.uniform(d.box.xlo, d.box.xhi), rng.uniform(d.box.ylo, d.box.yhi), rng.uniform(0.25, 0.75));
        const auto want = brute_contacts(d);
        CHECK(contacts(d.x, d.y, d.r, d.box) == want);
        CHECK(want.size() > n / 2);  // dense enough to mean something
    }
    Disks tiny;
    tiny.box = {0, 3, 0, 3};
    tiny.add(0.5, 0.5, 1);
    tiny.add(2, 2, 1);
    CHECK_THROWS_AS(contacts(tiny.x, tiny.y, tiny.r, tiny.box), Failure);
}

TEST_CASE("affine field with noisy rattlers: dropping them recovers the affine gradient",
          "[strain][rattlers]")
{
    const int n = 10;
    const double a = 0.98;
    const std::vector<std::pair<int, int>> holes{{1, 1}, {4, 6}, {8, 3}, {9, 9}};
    const Disks disks = lattice_with_holes(n, a, holes, 0.1, 1.5, -2);
    DisplacementField d = field_of(disks);
    // Affine motion of a cell stretched along x and shortened along y; the rattlers
    // get a random extra displacement of order 0.05 (a cage's rattle).
    const double exx = 2e-3, eyy = -3e-3;
    d.box2 = {d.box.xlo, d.box.xlo + d.box.lx() * (1 + exx), d.box.ylo, d.box.ylo + d.box.ly() * (1 + eyy)};
    Random rng(5);
    for (std::size_t i = 0; i < d.size(); ++i) {
        d.u[i] = exx * (d.x[i] - d.box.xlo);
        d.v[i] = eyy * (d.y[i] - d.box.ylo);
        if (i >= std::size_t(n * n)) {
            d.u[i] += rng.uniform(-0.05, 0.05);
            d.v[i] += rng.uniform(-0.05, 0.05);
        }
    }
    auto area = [](const TriangleField& f) { return std::accumulate(f.area.begin(), f.area.end(), 0.0); };
    auto max_error = [&](const TriangleField& f) {
        double e = 0;
        for (const auto& g : f.grad)
            e = std::max({e, std::abs(g.dudx - exx), std::abs(g.dvdy - eyy), std::abs(g.dudy), std::abs(g.dvdx)});
        return e;
    };
    const double cell = d.box.area(), hole = a * a;

    const TriangleField keep = triangulate_gradients(d, RattlerChoice::keep, 2, false);
    const TriangleField plain = triangulate_gradients(d, false);
    CHECK(keep.i == plain.i);
    CHECK(keep.area == plain.area);
    CHECK(!keep.rattlers);
    CHECK(keep.size() == 2 * d.size());
    CHECK(max_error(keep) > 1e-2);  // the rattlers' triangles carry their noise

    RattlerReport rep;
    const TriangleField dt = triangulate_gradients(d, RattlerChoice::drop_triangles, 2, false, &rep);
    CHECK(rep.rattlers == holes.size());
    CHECK(rep.triangles == 2 * d.size());
    CHECK(rep.dropped == 4 * holes.size());  // each hole's disk is the apex of its square's 4 triangles
    CHECK(dt.size() == 2 * std::size_t(n * n) - 2 * holes.size());
    CHECK(area(dt) == Approx(cell - holes.size() * hole).epsilon(1e-12));
    CHECK(max_error(dt) < 1e-12);  // relative to |u| ~ 1e-2: rounding only
    REQUIRE(dt.rattlers);
    CHECK(dt.rattlers->count == holes.size());
    CHECK(dt.rattlers->choice == "drop-triangles");

    const TriangleField dg = triangulate_gradients(d, RattlerChoice::drop_grains, 2, false, &rep);
    CHECK(dg.size() == 2 * std::size_t(n * n));
    CHECK(rep.triangles == dg.size());
    CHECK(area(dg) == Approx(cell).epsilon(1e-12));
    CHECK(max_error(dg) < 1e-12);
    for (std::size_t t = 0; t < dg.size(); ++t)  // no rattler id among the vertices
        for (std::int64_t id : {dg.i[t], dg.j[t], dg.k[t]}) CHECK(id < 3 * n * n + 1);
}

TEST_CASE("the rattler choice is recorded in the table and refused without radii", "[strain][rattlers]")
{
    const Disks disks = lattice_with_holes(6, 0.98, {{2, 2}}, 0.1);
    DisplacementField d = field_of(disks);
    std::ostringstream keep, drop;
    write_triangles(keep, triangulate_gradients(d, RattlerChoice::keep, 2, false), 1);
    write_triangles(drop, triangulate_gradients(d, RattlerChoice::drop_grains, 2, false), 1);
    CHECK(keep.str().find("rattler") == std::string::npos);
    CHECK(drop.str().find("# rattlers 0.02702702702702703 1 37\n# rattler_choice drop-grains\n"
                          "# rattler_min_contacts 2\n") != std::string::npos);
    d.has_radius = false;
    CHECK_THROWS_AS(triangulate_gradients(d, RattlerChoice::drop_triangles, 2, false), Failure);
    CHECK_NOTHROW(triangulate_gradients(d, RattlerChoice::keep, 2, false));
    CHECK(parse_rattler_choice("drop-grains") == RattlerChoice::drop_grains);
    CHECK_THROWS_AS(parse_rattler_choice("drop"), UsageError);
}
