// Tests of the ensemble statistics and of the long-table curves (scaling/ensemble, scaling/curves).
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/table.hpp"
#include "scaling/curves.hpp"
#include "scaling/ensemble.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

io::Table table(const std::string& text, const std::string& name = "t.txt") { return io::parse_table(text, name); }

} // namespace

TEST_CASE("the ensemble mean and standard error match a hand computation", "[scaling][ensemble]")
{
    // Three samples with shear 1, 2, 6 at level 0: mean 3, sample variance ((4 + 1 + 9) / 2) = 7,
    // standard error sqrt(7 / 3).
    std::vector<io::Table> t{table("# level W L ncells shear\n0 10 10 1 1\n1 0 1 50 4\n"),
                             table("# level W L ncells shear\n1 0 2 40 4\n0 12 11 1 2\n"),
                             table("# level W L ncells shear\n0 14 12 1 6\n1 0 3 60 4\n")};
    EnsembleMean m = ensemble_mean(t);
    REQUIRE(m.level == std::vector<double>{0, 1});
    REQUIRE(m.value_names == std::vector<std::string>{"shear"});
    CHECK(m.n == 3);
    CHECK(m.L[0] == Approx(11));
    CHECK(m.W[0] == Approx(12));
    CHECK(m.L[1] == Approx(2));
    CHECK(m.mean[0][0] == Approx(3));
    CHECK(m.err[0][0] == Approx(std::sqrt(7.0 / 3)));
    CHECK(m.mean[0][1] == Approx(4));
    CHECK(m.err[0][1] == 0);

    std::ostringstream out;
    write_ensemble_mean(out, m, {parse_tag("eps1=0.01")});
    io::Table back = table(out.str());
    REQUIRE(back.columns == std::vector<std::string>{"level", "W", "L", "shear", "shear_err", "n", "eps1"});
    CHECK(back.at(0, back.column("eps1")) == 0.01);
    CHECK(back.at(1, back.column("n")) == 3);
}

TEST_CASE("a single table is its own mean, with errors 0", "[scaling][ensemble]")
{
    EnsembleMean m = ensemble_mean({table("# level W L ncells shear div\n1 0 1 50 4 -2\n0 10 10 1 1.5 3\n")});
    CHECK(m.n == 1);
    REQUIRE(m.level == std::vector<double>{0, 1});
    CHECK(m.mean[0] == std::vector<double>{1.5, 4});
    CHECK(m.mean[1] == std::vector<double>{3, -2});
    CHECK(m.err[0] == std::vector<double>{0, 0});
    CHECK(m.L == std::vector<double>{10, 1});
}

TEST_CASE("the standard error shrinks as one over sqrt(n) for independent samples", "[scaling][ensemble]")
{
    // Samples drawn uniformly in [0, 1): standard deviation 1/sqrt(12); the mean's error is
    // that over sqrt(n) (checked within 10 %, the scatter of a 400-sample estimate).
    Random random(5);
    std::vector<io::Table> t;
    for (int s = 0; s < 400; ++s)
        t.push_back(table("# level L div\n0 1 " + std::to_string(random.uniform()) + "\n"));
    EnsembleMean m = ensemble_mean(t);
    CHECK(m.mean[0][0] == Approx(0.5).margin(0.05));
    CHECK(m.err[0][0] == Approx(1 / std::sqrt(12.0) / 20).epsilon(0.1));
}

TEST_CASE("tables that disagree on their levels or columns are named", "[scaling][ensemble]")
{
    const std::string a = "# level W L div shear\n0 1 1 1 1\n1 0 0.5 2 2\n";
    try {
        ensemble_mean({table(a, "a"), table("# level W L div shear\n0 1 1 1 1\n", "b")});
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(e.file == "b");
        CHECK(std::string(e.what()).find("no level 1") != std::string::npos);
    }
    try {
        ensemble_mean({table(a, "a"), table(a, "b"), table("# level W L div\n0 1 1 1\n1 0 0.5 2\n", "c")});
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(e.file == "c");
    }
    CHECK_THROWS_AS(ensemble_mean({}), Failure);
    CHECK_THROWS_AS(ensemble_mean({table(a, "a"), table("# level W L div shear\n0 1 1 1 1\n0 0 0.5 2 2\n", "b")}),
                    InputError);
    CHECK_THROWS_AS(parse_tag("eps1"), UsageError);
    CHECK_THROWS_AS(parse_tag("eps1=nan"), UsageError);
}

TEST_CASE("curves from a long table do not depend on the order of its rows", "[scaling][curves]")
{
    std::vector<std::string> rows{"0.02 4 4 0.5 0.01", "0.01 1 0 2 0.02", "0.02 1 0 1 0.01",
                                  "0.01 4 4 0.9 0.02", "0.02 2 2 0.7 0.01", "0.01 2 2 1.2 0.02"};
    auto make = [&](const std::vector<std::string>& r) {
        std::string text = "# eps1 L W shear shear_err\n";
        for (const auto& line : r) text += line + "\n";
        return read_curves(table(text), "shear");
    };
    CurveSet a = make(rows);
    Random random(3);
    random.shuffle(rows);
    CurveSet b = make(rows);
    REQUIRE(a.size() == 2);
    REQUIRE(b.size() == 2);
    for (std::size_t c = 0; c < 2; ++c) {
        CHECK(a.curves[c].eps1 == b.curves[c].eps1);
        for (std::size_t k = 0; k < 3; ++k) {
            CHECK(a.curves[c].points[k].L == b.curves[c].points[k].L);
            CHECK(a.curves[c].points[k].y == b.curves[c].points[k].y);
        }
    }
    CHECK(a.curves[0].eps1 == 0.01);
    CHECK(a.curves[0].points[0].mesh);

    normalize_by_mesh(a);
    CHECK(a.curves[0].points[0].y == 1);
    CHECK(a.curves[0].points[0].yerr == Approx(0.01));
    CHECK(a.curves[0].points[2].y == Approx(0.45));
    CHECK(a.curves[1].points[2].yerr == Approx(0.01));
}

TEST_CASE("excluded curves are set apart, and bad values are rejected with their line", "[scaling][curves]")
{
    CurveSet s = read_curves(table("# eps1 L y y_err\n0.01 1 1 0.1\n0.02 1 1 0.1\n0.03 1 1 0.1\n0.04 1 0 0.1\n"), "y");
    auto dropped = exclude_curves(s, {0.02}, 0.035);
    REQUIRE(s.size() == 2);
    CHECK(s.curves[0].eps1 == 0.01);
    CHECK(s.curves[1].eps1 == 0.03);
    REQUIRE(dropped.size() == 2);
    CHECK(dropped[1].eps1 == 0.04);
    CHECK_NOTHROW(require_positive_values(s));

    CurveSet z = read_curves(table("# eps1 L y y_err\n0.01 1 1 0.1\n0.01 2 0 0.1\n"), "y");
    try {
        require_positive_values(z);
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(e.line == 3);
    }
    CHECK_THROWS_AS(read_curves(table("# eps1 L y y_err\n0.01 1 1 0.1\n0.01 1 2 0.1\n"), "y"), InputError);
    CHECK_THROWS_AS(read_curves(table("# eps1 L y y_err\n0.01 0 1 0.1\n"), "y"), InputError);
    CHECK_THROWS_AS(read_curves(table("# eps1 L W y y_err\n0.01 1 1 1 0.1\n"), "y"), InputError);
    CHECK(default_value_column(table("# eps1 L y y_err\n")) == "y");
    CHECK_THROWS_AS(default_value_column(table("# eps1 L y y_err z z_err\n")), UsageError);
}

TEST_CASE("successive windows: averaged per sample, their spread and lag correlation by hand",
          "[scaling][ensemble][windows]")
{
    // Two samples of three windows; level 0 only. Sample 1: div 1, 2, 3 (mean 2, variance 1,
    // lag sum (-1)(0) + (0)(1) = 0, squares 2); sample 2: div 4, 4, 7 (mean 5, variance 3,
    // lag (-1)(-1) + (-1)(2) = -1, squares 6).
    auto t = [](double div, double shear, double L) {
        return table("# level W L div shear\n0 10 " + std::to_string(L) + " " + std::to_string(div) + " " +
                     std::to_string(shear) + "\n");
    };
    std::vector<io::Table> tabs{t(1, 5, 9), t(2, 5, 10), t(3, 5, 11), t(4, 1, 10), t(4, 2, 10), t(7, 3, 10)};
    const WindowSpread w = window_spread(tabs, 3);
    CHECK(w.samples == 2);
    CHECK(w.windows == 3);
    REQUIRE(w.per_sample.size() == 2);
    REQUIRE(w.value_names == std::vector<std::string>{"div", "shear"});
    // Pooled sd: sqrt((1 + 3) / 2); relative to the mean of all six windows (3.5).
    CHECK(w.wsd[0][0] == Approx(std::sqrt(2.0)));
    CHECK(w.wrel[0][0] == Approx(std::sqrt(2.0) / 3.5));
    CHECK(w.wlag1[0][0] == Approx(-1.0 / 8));
    // Shear: sample 1 constant (variance 0), sample 2: 1, 2, 3 (variance 1).
    CHECK(w.wsd[1][0] == Approx(std::sqrt(0.5)));
    // The ensemble over the two window-averaged samples: means 2 and 5.
    const EnsembleMean m = ensemble_mean(w.per_sample);
    CHECK(m.n == 2);
    CHECK(m.mean[0][0] == Approx(3.5));
    CHECK(m.err[0][0] == Approx(1.5)); // sd of (2, 5) = 2.12, over sqrt(2)
    CHECK(m.L[0] == Approx(10));
    std::ostringstream out;
    write_window_spread(out, w, {{"eps1", 0.003}});
    CHECK(out.str().rfind("# level W L div_wsd div_wrel div_wlag1 shear_wsd shear_wrel shear_wlag1 windows samples eps1\n0 10 10 ", 0) == 0);
    CHECK_THROWS_AS(window_spread(tabs, 4), UsageError);
    CHECK_THROWS_AS(window_spread(tabs, 1), UsageError);
}

TEST_CASE("independent windows have a lag correlation near zero, a drift near one", "[scaling][ensemble][windows]")
{
    Random rng(4);
    std::vector<io::Table> noise, drift;
    for (int s = 0; s < 50; ++s)
        for (int k = 0; k < 8; ++k) {
            noise.push_back(table("# level L div\n0 1 " + std::to_string(10 + rng.uniform(-1, 1)) + "\n"));
            drift.push_back(table("# level L div\n0 1 " + std::to_string(10 + 0.5 * k + 0.01 * rng.uniform(-1, 1)) + "\n"));
        }
    const WindowSpread a = window_spread(noise, 8), b = window_spread(drift, 8);
    // Uniform(-1, 1): sd 1/sqrt(3). The lag-1 estimate of independent values about their own
    // mean is biased by -1/K (here -0.125) and scatters by about 1/sqrt(350).
    CHECK(a.wsd[0][0] == Approx(1 / std::sqrt(3.0)).epsilon(0.08));
    CHECK(a.wlag1[0][0] == Approx(-0.125).margin(0.12));
    CHECK(b.wlag1[0][0] > 0.5);
}

TEST_CASE("each sample's window average is the ensemble mean of its windows, whatever their column and row order",
          "[scaling][ensemble][windows]")
{
    // Two samples of two windows, two levels; the second and third tables list their value
    // columns and rows in another order.
    std::vector<io::Table> tabs{
        table("# level W L div shear\n0 8 8.1 1.5 7\n1 4 4.2 2.5 9\n", "a1"),
        table("# level W L shear div\n1 4 4.4 8 3.25\n0 8 8.3 6 0.75\n", "a2"),
        table("# level L shear W div\n0 8.2 2 8 4\n1 4.1 3 4 5\n", "b1"),
        table("# level W L div shear\n0 8 8.4 5 2.5\n1 4 4.3 7 4\n", "b2"),
    };
    const WindowSpread w = window_spread(tabs, 2);
    REQUIRE(w.value_names == std::vector<std::string>{"div", "shear"}); // the first table's order
    REQUIRE(w.per_sample.size() == 2);
    for (std::size_t s = 0; s < 2; ++s) {
        const EnsembleMean m = ensemble_mean({tabs[2 * s], tabs[2 * s + 1]});
        const io::Table& t = w.per_sample[s];
        REQUIRE(t.columns == std::vector<std::string>{"level", "W", "L", "div", "shear"});
        REQUIRE(t.rows() == 2);
        for (std::size_t k = 0; k < 2; ++k) {
            CHECK(t.at(k, 0) == m.level[k]);
            CHECK(t.at(k, 1) == m.W[k]);
            CHECK(t.at(k, 2) == m.L[k]);
            for (std::size_t v = 0; v < 2; ++v) {
                const std::size_t mv = m.value_names[v] == w.value_names[v] ? v : 1 - v;
                CHECK(t.at(k, 3 + v) == m.mean[mv][k]);
            }
        }
    }
    // By hand: sample 1 div at level 0: 1.5, 0.75 (mean 1.125); sample 2: 4, 5 (mean 4.5);
    // pooled variance ((0.375² · 2) + (0.5² · 2)) / 2 = 0.390625.
    CHECK(w.per_sample[0].at(0, 3) == Approx(1.125));
    CHECK(w.per_sample[1].at(0, 3) == Approx(4.5));
    CHECK(w.per_sample[0].at(1, 4) == Approx(8.5)); // shear at level 1: 9, 8
    CHECK(w.wsd[0][0] == Approx(std::sqrt(0.390625)));
    CHECK(w.L[1] == Approx((4.2 + 4.4 + 4.1 + 4.3) / 4));
}
