// Tests of lib/scaling/null: ratios of measured to reshuffled means against hand
// computations, the bootstrap error against an exact enumeration of the draws, and
// the summary's largest ratio and onset.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "io/table.hpp"
#include "scaling/null.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

/// A scale table "level W L ncells div shear" with the given rows.
io::Table scale_table(const std::string& name, const std::vector<std::array<double, 4>>& rows)
{
    std::ostringstream text;
    text << "# cell 8 8\n# level W L ncells div shear\n";
    for (const auto& r : rows)
        text << r[0] << " " << (r[0] < 0 ? 0 : 8 / std::pow(2, r[0])) << " " << r[1] << " 1 " << r[2] << " " << r[3] << "\n";
    return io::parse_table(text.str(), name);
}

} // namespace

TEST_CASE("the ratio is the ratio of the ensemble sums, with the exact bootstrap error", "[scaling][null]")
{
    // Three samples, two levels. Level 0: div proportional (R = 2 in every draw, error
    // 0); shear 1, 1, 1 against 1, 2, 3 (R = 0.5).
    std::vector<io::Table> m, z;
    const double dm[3] = {2, 4, 6}, dz[3] = {1, 2, 3}, sz[3] = {1, 2, 3};
    for (int s = 0; s < 3; ++s) {
        m.push_back(scale_table(s == 0 ? "m0" : s == 1 ? "m1" : "m2", {{{-1, 1, 1, 1}}, {{0, 8, dm[s], 1}}}));
        z.push_back(scale_table(s == 0 ? "z0" : s == 1 ? "z1" : "z2", {{{-1, 1, 1, 1}}, {{0, 8, dz[s], sz[s]}}}));
    }
    const NullRatio r = null_ratio(m, z, 40000, 3);
    REQUIRE(r.fields == std::vector<std::string>{"div", "shear"});
    REQUIRE(r.level == std::vector<double>{-1, 0});
    CHECK(r.ratio[0][1] == Approx(2));
    CHECK(r.err[0][1] == Approx(0).margin(1e-12));
    CHECK(r.ratio[1][1] == Approx(0.5));
    CHECK(r.ratio[0][0] == Approx(1));
    // The exact bootstrap distribution: all 27 draws, equally likely.
    double sum = 0, sum2 = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            for (int c = 0; c < 3; ++c) {
                const double R = 3 / (sz[a] + sz[b] + sz[c]);
                sum += R;
                sum2 += R * R;
            }
    const double exact = std::sqrt(sum2 / 27 - (sum / 27) * (sum / 27));
    CHECK(r.err[1][1] == Approx(exact).epsilon(0.02));  // 40 000 replicates: about 0.4 % of sampling error
    CHECK(r.n == 3);
    // The same seed gives the same errors; the table has the documented columns.
    CHECK(null_ratio(m, z, 40000, 3).err[1][1] == r.err[1][1]);
    std::ostringstream out;
    write_null_ratio(out, r, {Tag{"eps1", 0.003}});
    const auto t = io::parse_table(out.str(), "out");
    CHECK(t.columns == std::vector<std::string>{"level", "W", "L", "div_ratio", "div_ratio_err", "shear_ratio",
                                                "shear_ratio_err", "n", "eps1"});
}

TEST_CASE("the summary finds the largest ratio and where it exceeds 1 by two errors", "[scaling][null]")
{
    NullRatio r;
    r.fields = {"div"};
    r.level = {-1, 0, 1, 2, 3};
    r.L = {1, 64, 32, 16, 8};
    r.ratio = {{1.0, 1.6, 1.5, 1.3, 1.05}};
    r.err = {{0.0, 0.5, 0.2, 0.1, 0.1}};
    r.n = 4;
    // Up from the finest cells (L = 8): 1.05 +- 0.1 is 1; 1.3 +- 0.1 is not (L = 16).
    const NullSummary s = summarise(r, 0);
    CHECK(s.max_ratio == 1.6);
    CHECK(s.max_ratio_err == 0.5);
    CHECK(s.max_ratio_L == 64);
    REQUIRE(s.onset_L);
    CHECK(*s.onset_L == 16);
    CHECK(s.onset_L_err == 8);
    std::ostringstream out;
    write_null_summary(out, r, 4);
    CHECK(out.str() == "# key value err\ndiv_max_ratio 1.6 0.5\ndiv_max_ratio_L 16 0\ndiv_onset_L 4 2\n");
    // Everything within two errors: no onset.
    r.err = {{0.0, 0.5, 0.3, 0.2, 0.1}};
    CHECK(!summarise(r, 0).onset_L);
    std::ostringstream none;
    write_null_summary(none, r, 1);
    CHECK(none.str().find("div_onset_L none none\n") != std::string::npos);
    // The finest cells already depart: the onset's error reaches down to the mesh.
    r.err = {{0.0, 0.01, 0.01, 0.01, 0.01}};
    CHECK(*summarise(r, 0).onset_L == 8);
    CHECK(summarise(r, 0).onset_L_err == 7);
    // Below 1 (anticorrelated) is no onset.
    r.ratio = {{1.0, 1.6, 1.5, 1.3, 0.8}};
    r.err = {{0.0, 0.5, 0.2, 0.1, 0.05}};
    CHECK(*summarise(r, 0).onset_L == 16);
    // A ratio above 1 in every draw (error 0) is an onset; a single sample has none.
    r.ratio = {{1.0, 1.6, 1.5, 1.3, 1.05}};
    r.err = {{0.0, 0.0, 0.0, 0.0, 0.0}};
    CHECK(*summarise(r, 0).onset_L == 8);
    r.n = 1;
    CHECK(!summarise(r, 0).onset_L);
}

TEST_CASE("tables that do not belong together are refused", "[scaling][null]")
{
    const auto a = scale_table("a", {{{-1, 1, 1, 1}}, {{0, 8, 1, 1}}});
    const auto other_l = scale_table("b", {{{-1, 1, 1, 1}}, {{0, 7.5, 1, 1}}});
    const auto other_levels = scale_table("c", {{{-1, 1, 1, 1}}, {{1, 4, 1, 1}}});
    CHECK_THROWS_WITH(null_ratio({a}, {other_l}, 100, 1), "L differs from a at level 0: not a reshuffle of the same triangles");
    CHECK_THROWS_AS(null_ratio({a}, {other_levels}, 100, 1), InputError);
    CHECK_THROWS_AS(null_ratio({a, a}, {a}, 100, 1), UsageError);
    // One sample: the ratio, no error.
    const NullRatio one = null_ratio({a}, {a}, 100, 1);
    CHECK(one.ratio[0][1] == 1);
    CHECK(one.err[0][1] == 0);
    CHECK(one.replicates == 0);
}
