// NeighbourList on its own: the cell list against an all-pairs search in a periodic,
// deformed (non-square) cell, with and without the spatial sort and on the path without
// cells; the Verlet-skin guarantee; the springs carried across a rebuild; the slots.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "dem/neighbours.hpp"

using namespace gran;
using namespace gran::dem;

namespace {

/// n grains of radii in [0.5, 1.5] at random reduced positions in [0, 1) (overlaps allowed:
/// the list does not care).
std::vector<Grain> random_grains(std::size_t n, std::uint64_t seed)
{
    Random rng(seed);
    std::vector<Grain> g(n);
    for (Grain& q : g) {
        q = Grain{};
        q.sx = rng.uniform();
        q.sy = rng.uniform();
        q.a = rng.uniform(0.5, 1.5);
        q.inv_m = q.inv_I = 1;
    }
    return g;
}

/// Minimum-image distance of grains i and j, from scratch.
double distance(const Grain& a, const Grain& b, double Lx, double Ly)
{
    double dx = (b.sx - a.sx) * Lx, dy = (b.sy - a.sy) * Ly;
    dx -= Lx * std::nearbyint(dx / Lx);
    dy -= Ly * std::nearbyint(dy / Ly);
    return std::sqrt(dx * dx + dy * dy);
}

using IdPairs = std::set<std::pair<int, int>>;

/// Every pair (by identity) closer than a_i + a_j + extra.
IdPairs brute_force(const std::vector<Grain>& g, const std::vector<int>& id, double Lx, double Ly, double extra)
{
    IdPairs s;
    for (std::size_t i = 0; i < g.size(); ++i)
        for (std::size_t j = i + 1; j < g.size(); ++j)
            if (distance(g[i], g[j], Lx, Ly) < g[i].a + g[j].a + extra) s.insert(std::minmax(id[i], id[j]));
    return s;
}

/// A list over grains g that keeps the identities id with the grains through the sort.
struct Tracked {
    std::vector<Grain> g;
    std::vector<int> id;
    NeighbourList list;
    void rebuild(double Lx, double Ly, double skin, bool sort)
    {
        list.rebuild(g, Lx, Ly, skin, sort, 1, [&](const std::vector<std::int32_t>& order) {
            std::vector<Grain> tg(g.size());
            std::vector<int> ti(g.size());
            for (std::size_t k = 0; k < order.size(); ++k) tg[k] = g[order[k]], ti[k] = id[order[k]];
            g.swap(tg);
            id.swap(ti);
        });
    }
    IdPairs listed() const
    {
        IdPairs s;
        for (std::size_t k = 0; k < list.size(); ++k) s.insert(std::minmax(id[list.first()[k]], id[list.second()[k]]));
        return s;
    }
};

Tracked tracked(std::size_t n, std::uint64_t seed)
{
    Tracked t;
    t.g = random_grains(n, seed);
    t.id.resize(n);
    for (std::size_t i = 0; i < n; ++i) t.id[i] = static_cast<int>(i);
    return t;
}

} // namespace

TEST_CASE("the neighbour list holds exactly the pairs within a_i + a_j + skin of an all-pairs search", "[dem][neighbours]")
{
    const double skin = 0.3;
    for (bool sort : {true, false})
        for (auto [Lx, Ly] : {std::pair{61.3, 37.9}, std::pair{29.0, 83.5}}) { // deformed cells, either way
            CAPTURE(sort, Lx, Ly);
            Tracked t = tracked(900, 3);
            t.rebuild(Lx, Ly, skin, sort);
            const IdPairs expected = brute_force(t.g, t.id, Lx, Ly, skin);
            CHECK(expected.size() > 900); // the test has pairs to find, across the periodic edges too
            CHECK(t.list.size() == expected.size()); // none twice
            CHECK(t.listed() == expected);
            // half list: i < j, sorted by i, each i's partners sorted
            for (std::size_t k = 0; k < t.list.size(); ++k) {
                REQUIRE(t.list.first()[k] < t.list.second()[k]);
                if (k) {
                    REQUIRE(t.list.first()[k - 1] <= t.list.first()[k]);
                    if (t.list.first()[k - 1] == t.list.first()[k]) REQUIRE(t.list.second()[k - 1] < t.list.second()[k]);
                }
            }
            if (sort) { // grains in bin order: partners are near in memory (most within a few rows of bins)
                std::size_t near = 0;
                for (std::size_t k = 0; k < t.list.size(); ++k) near += t.list.second()[k] - t.list.first()[k] < 300;
                CHECK(near > t.list.size() / 2);
            }
        }
}

TEST_CASE("on a cell fewer than three bins wide the list searches all pairs and finds the same", "[dem][neighbours]")
{
    // 2 a_max + skin = 3.3: an edge of 9 holds two bins (no cell list), and must exceed 6.6.
    Tracked t = tracked(60, 8);
    t.rebuild(9.0, 40.0, 0.3, true);
    CHECK(t.listed() == brute_force(t.g, t.id, 9.0, 40.0, 0.3));
    Tracked small = tracked(60, 8);
    CHECK_THROWS_AS(small.rebuild(6.5, 40.0, 0.3, true), Failure);
}

TEST_CASE("while the skin criterion holds, every pair in contact is in the list", "[dem][neighbours]")
{
    const double skin = 0.2, Lx0 = 55.0, Ly0 = 47.0;
    Tracked t = tracked(700, 21);
    t.rebuild(Lx0, Ly0, skin, true);
    CHECK_FALSE(t.list.stale(0, Lx0, Ly0, skin));
    const IdPairs listed = t.listed();
    Random rng(5);
    std::vector<double> ux(t.g.size()), uy(t.g.size());
    for (std::size_t i = 0; i < t.g.size(); ++i) ux[i] = rng.uniform(-1, 1), uy[i] = rng.uniform(-1, 1);
    bool went_stale = false;
    int checked = 0;
    // Grains move by up to d along random directions while the cell is compressed along y.
    for (double d = 0; d < 0.2; d += 0.004) {
        const double Lx = Lx0, Ly = Ly0 * (1 - 0.02 * d);
        std::vector<Grain> moved = t.g;
        double max_disp2 = 0;
        for (std::size_t i = 0; i < moved.size(); ++i) {
            const double norm = std::hypot(ux[i], uy[i]);
            moved[i].sx += d * ux[i] / norm / Lx;
            moved[i].sy += d * uy[i] / norm / Ly;
            const double ex = (moved[i].sx - t.list.build_x()[i]) * Lx, ey = (moved[i].sy - t.list.build_y()[i]) * Ly;
            max_disp2 = std::max(max_disp2, ex * ex + ey * ey);
        }
        if (t.list.stale(max_disp2, Lx, Ly, skin)) {
            went_stale = true;
            break;
        }
        ++checked;
        const IdPairs contacts = brute_force(moved, t.id, Lx, Ly, 0.0);
        for (const auto& c : contacts) REQUIRE(listed.count(c));
    }
    CHECK(checked > 5);
    CHECK(went_stale); // 2 d reaches the skin before d = 0.1
}

TEST_CASE("a rebuild carries each pair's spring to the new numbering and drops the rest", "[dem][neighbours]")
{
    Tracked t = tracked(500, 4);
    t.rebuild(45.0, 41.0, 0.3, false); // unsorted first: the rebuild below renumbers every grain
    std::map<std::pair<int, int>, double> spring;
    for (std::size_t k = 0; k < t.list.size(); k += 3) {
        t.list.springs()[k] = 0.5 + static_cast<double>(k);
        spring[std::minmax(t.id[t.list.first()[k]], t.id[t.list.second()[k]])] = t.list.springs()[k];
    }
    // Move one grain far away: its pairs leave the list, their springs with them.
    const int gone = t.id[t.list.first()[0]];
    t.g[t.list.first()[0]].sx = std::fmod(t.g[t.list.first()[0]].sx + 0.5, 1.0);
    const std::vector<int> before_ids = t.id;
    t.rebuild(45.0, 41.0, 0.3, true);
    CHECK(t.id != before_ids); // the sort renumbered the grains
    std::size_t carried = 0;
    for (std::size_t k = 0; k < t.list.size(); ++k) {
        const auto key = std::minmax(t.id[t.list.first()[k]], t.id[t.list.second()[k]]);
        const auto it = spring.find(key);
        const bool moved_pair = key.first == gone || key.second == gone;
        if (it != spring.end() && !moved_pair) {
            REQUIRE(t.list.springs()[k] == it->second);
            ++carried;
        } else if (it == spring.end()) {
            REQUIRE(t.list.springs()[k] == 0);
        }
    }
    CHECK(carried > spring.size() / 2);
    CHECK(t.list.rebuilds() == 2);
}

TEST_CASE("each grain's incidence slots hold its pairs as first, then as second, lane-interleaved", "[dem][neighbours]")
{
    Tracked t = tracked(203, 9); // not a multiple of the group size
    t.rebuild(35.0, 33.0, 0.3, true);
    const std::size_t n = t.g.size();
    constexpr int L = layout::inc_lanes;
    const auto& base = t.list.groups();
    REQUIRE(base.size() == (n + L - 1) / L + 1);
    CHECK(t.list.slots() == static_cast<std::size_t>(base.back()));
    std::vector<int> owner(t.list.slots(), -1);
    for (std::size_t i = 0; i < n; ++i) {
        // the expected order: pairs k with first == i, then with second == i, each by k
        std::vector<std::int32_t> expected;
        for (std::size_t k = 0; k < t.list.size(); ++k)
            if (t.list.first()[k] == static_cast<std::int32_t>(i)) expected.push_back(t.list.slot_i()[k]);
        for (std::size_t k = 0; k < t.list.size(); ++k)
            if (t.list.second()[k] == static_cast<std::int32_t>(i)) expected.push_back(t.list.slot_j()[k]);
        const std::size_t q = i / L;
        const int width = (base[q + 1] - base[q]) / L;
        REQUIRE(static_cast<int>(expected.size()) <= width);
        for (std::size_t p = 0; p < expected.size(); ++p) {
            REQUIRE(expected[p] == base[q] + L * static_cast<std::int32_t>(p) + static_cast<std::int32_t>(i % L));
            REQUIRE(owner[expected[p]] == -1); // no slot shared
            owner[expected[p]] = static_cast<int>(i);
        }
    }
}
