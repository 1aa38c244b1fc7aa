// Tests of the power-law fit over a range of scales (scaling/crossover fit_power_law,
// scaling/slope): planted power laws with noise, the range, the bootstrap over samples.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"
#include "scaling/crossover.hpp"
#include "scaling/slope.hpp"
#include "scaling/synthetic.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

/// y = 3 L^-rho exp(rel_err * normal) on L = 2^k, k = 0..n-1 (level k - 1, so the first
/// point is the mesh row and the second level 0), with errors rel_err * y.
Curve planted(double rho, double rel_err, Random& noise, int n = 10)
{
    Curve c;
    c.eps1 = 0.004;
    for (int k = 0; k < n; ++k) {
        Point p;
        p.L = std::pow(2.0, k);
        p.y = 3 * std::pow(p.L, -rho) * std::exp(rel_err * normal(noise));
        p.yerr = rel_err * p.y;
        p.level = k - 1;
        p.mesh = k == 0;
        c.points.push_back(p);
    }
    return c;
}

} // namespace

TEST_CASE("a planted power law without noise gives its exponent and amplitude", "[scaling][slope]")
{
    Random r(1);
    Curve c = planted(0.55, 0, r);
    for (auto& p : c.points) p.yerr = 0.01 * p.y;
    PowerLawRange all;
    all.keep_whole_cell = true;
    const PowerLaw f = fit_power_law(c, all);
    CHECK(f.rho == Approx(0.55).epsilon(1e-12));
    CHECK(f.A == Approx(3).epsilon(1e-12));
    CHECK(f.chi2 < 1e-20);
    CHECK(f.npoints == 10);
    // The error of a slope over 10 points a factor 2 apart with 1 % errors: 0.01 / sqrt(Σ(u - ū)²).
    double mean = 0, ss = 0;
    for (int k = 0; k < 10; ++k) mean += k * std::log(2.0) / 10;
    for (int k = 0; k < 10; ++k) ss += std::pow(k * std::log(2.0) - mean, 2);
    CHECK(f.rho_err == Approx(0.01 / std::sqrt(ss)).epsilon(1e-9));
}

TEST_CASE("the range: level 0 is left out unless asked, and L limits select points", "[scaling][slope]")
{
    Random r(2);
    Curve c = planted(0.5, 0, r);
    for (auto& p : c.points) p.yerr = 0.01 * p.y;
    c.points[1].y *= 10; // level 0 (L = 2): off the power law, like the cell's own strain
    PowerLawRange def;
    PowerLaw f = fit_power_law(c, def);
    CHECK(f.npoints == 9);
    CHECK(f.rho == Approx(0.5).epsilon(1e-12));
    CHECK(f.L_min == 1);
    CHECK(f.L_max == 512);
    PowerLawRange kept;
    kept.keep_whole_cell = true;
    CHECK(fit_power_law(c, kept).rho != Approx(0.5).epsilon(1e-3));
    PowerLawRange cut;
    cut.l_min = 3;
    cut.l_max = 100;
    f = fit_power_law(c, cut);
    CHECK(f.npoints == 5); // 4, 8, 16, 32, 64
    CHECK(f.L_min == 4);
    CHECK(f.L_max == 64);
    cut.l_max = 7;
    CHECK_THROWS_AS(fit_power_law(c, cut), Failure); // 4 only
}

TEST_CASE("planted power laws with noise: the exponent lies within its error as often as it should",
          "[scaling][slope]")
{
    int in1 = 0, in2 = 0;
    const int n = 400;
    double pull_sum = 0;
    for (int seed = 1; seed <= n; ++seed) {
        Random r(seed);
        const PowerLaw f = fit_power_law(planted(0.6, 0.05, r), {});
        const double pull = (f.rho - 0.6) / f.rho_err;
        pull_sum += pull;
        in1 += std::abs(pull) <= 1;
        in2 += std::abs(pull) <= 2;
    }
    INFO("1 sigma " << in1 << ", 2 sigma " << in2 << " of " << n);
    // The error is inflated by sqrt(chi2/dof) when that exceeds 1, so the coverage is a
    // little above the Gaussian 68 / 95 %.
    CHECK(in1 >= 0.62 * n);
    CHECK(in1 <= 0.85 * n);
    CHECK(in2 >= 0.93 * n);
    CHECK(std::abs(pull_sum / n) < 0.15);
}

TEST_CASE("the bootstrap over samples agrees with the least-squares error on independent noise",
          "[scaling][slope]")
{
    // 12 samples, each y_s(L) = 2 L^-0.4 (1 + 0.2 g): the mean table and the per-sample
    // table written as gran-mean writes them.
    const int ns = 12, nl = 9;
    Random r(7);
    std::vector<std::vector<double>> y(ns, std::vector<double>(nl));
    for (auto& s : y)
        for (int k = 0; k < nl; ++k) s[k] = 2 * std::pow(2.0, -0.4 * k) * (1 + 0.2 * normal(r));
    std::string mean = "# level W L div div_err n eps1\n", per = "# sample level W L div eps1\n";
    auto num = [](double v) { std::string s; io::append_number(s, v); return s; };
    for (int k = 0; k < nl; ++k) {
        double m = 0, ss = 0;
        for (int s = 0; s < ns; ++s) m += y[s][k] / ns;
        for (int s = 0; s < ns; ++s) ss += (y[s][k] - m) * (y[s][k] - m);
        const double W = k == 0 ? 0 : std::pow(2.0, 9 - k), L = std::pow(2.0, k);
        const int level = k == 0 ? -1 : 9 - k; // level 0 would be the largest L: here 8 is, so no level 0
        mean += num(level) + " " + num(W) + " " + num(L) + " " + num(m) + " " + num(std::sqrt(ss / (ns - 1) / ns)) +
                " 12 0.003\n";
        for (int s = 0; s < ns; ++s)
            per += num(s + 1) + " " + num(level) + " " + num(W) + " " + num(L) + " " + num(y[s][k]) + " 0.003\n";
    }
    const auto t = io::parse_table(mean, "mean.txt");
    const auto ps = io::parse_table(per, "samples.txt");
    SlopeOptions o;
    o.bootstrap = 2000;
    o.seed = 3;
    const SlopeResult res = fit_slope(t, "div", 0.003, &ps, o);
    REQUIRE(res.boot_err);
    CHECK(res.replicates == 2000);
    CHECK(res.fit.npoints == 9);
    CHECK(res.fit.rho == Approx(0.4).margin(3 * res.fit.rho_err));
    // Both estimate the same spread (independent noise per level): within 30 %.
    CHECK(*res.boot_err == Approx(res.fit.rho_err).epsilon(0.3));
    std::ostringstream out;
    write_slope(out, res);
    CHECK(out.str().rfind("# errors bootstrap\n# eps1 0.003\n# param value err\nrho ", 0) == 0);
    // A sample table from another ensemble is refused.
    const auto other = io::parse_table("# sample level W L div eps1\n1 -1 0 1 5 0.003\n2 -1 0 1 6 0.003\n", "x.txt");
    CHECK_THROWS(fit_slope(t, "div", 0.003, &other, o));
    CHECK_THROWS_AS(fit_slope(t, "div", 0.004, nullptr, o), UsageError);
}
