// Tests of the broken-power-law crossover fit (scaling/crossover).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/random.hpp"
#include "scaling/crossover.hpp"
#include "scaling/synthetic.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

/// y = (L / L*)^-rho below L*, 1 above, on L = 2^k, k = 0..11, optionally noisy.
Curve broken(double Lstar, double rho, double rel_err, Random* noise)
{
    Curve c;
    c.eps1 = 0.01;
    for (int k = 0; k < 12; ++k) {
        Point p;
        p.L = std::pow(2.0, k);
        p.y = p.L < Lstar ? std::pow(p.L / Lstar, -rho) : 1.0;
        if (noise) p.y *= std::exp(rel_err * normal(*noise));
        p.yerr = rel_err * p.y;
        c.points.push_back(p);
    }
    return c;
}

} // namespace

TEST_CASE("a planted crossover length and exponent are recovered exactly without noise", "[scaling][crossover]")
{
    for (double Lstar : {5.0, 37.0, 300.0}) {
        Crossover f = fit_crossover(broken(Lstar, 0.6, 0.01, nullptr));
        CHECK(f.Lstar == Approx(Lstar).epsilon(1e-3));
        CHECK(f.rho == Approx(0.6).epsilon(1e-3));
        CHECK(f.plateau == Approx(1).epsilon(1e-3));
        CHECK(f.chi2 < 1e-6);
        CHECK(f.Lstar_err > 0);
    }
}

TEST_CASE("with noise, the planted L* lies within three reported errors nearly always", "[scaling][crossover]")
{
    int inside = 0, inside1 = 0, n = 200;
    for (int seed = 1; seed <= n; ++seed) {
        Random random(seed);
        Crossover f = fit_crossover(broken(37, 0.6, 0.03, &random));
        inside += std::abs(f.Lstar - 37) <= 3 * f.Lstar_err;
        inside1 += std::abs(f.Lstar - 37) <= f.Lstar_err;
    }
    INFO("1 sigma: " << inside1 << " / " << n << ", 3 sigma: " << inside << " / " << n);
    CHECK(inside >= 0.97 * n);
    CHECK(inside1 >= 0.5 * n);
    CHECK(inside1 <= 0.9 * n);
}

TEST_CASE("a curve without a plateau, or too short, has no crossover", "[scaling][crossover]")
{
    Curve power = broken(1e6, 0.5, 0.01, nullptr);
    CHECK_THROWS_AS(fit_crossover(power), Failure);
    Curve flat = broken(0.5, 0.5, 0.01, nullptr);
    CHECK_THROWS_AS(fit_crossover(flat), Failure);
    Curve short_curve = broken(4, 0.5, 0.01, nullptr);
    short_curve.points.resize(3);
    CHECK_THROWS_AS(fit_crossover(short_curve), Failure);
}

TEST_CASE("a curve without a crossover is an answer of try_fit_crossover, not an error", "[scaling][crossover]")
{
    CHECK_FALSE(try_fit_crossover(broken(1e6, 0.5, 0.01, nullptr)).has_value());
    CHECK(try_fit_crossover(broken(37, 0.5, 0.01, nullptr))->Lstar == Approx(37).epsilon(1e-3));
    Curve short_curve = broken(4, 0.5, 0.01, nullptr);
    short_curve.points.resize(3);
    CHECK_THROWS_AS(try_fit_crossover(short_curve), Failure);
}

namespace {

CrossoverRow row(double eps1, double Lstar, double err)
{
    CrossoverRow r;
    r.eps1 = eps1;
    r.found = Lstar > 0;
    r.fit.eps1 = eps1;
    r.fit.Lstar = Lstar;
    r.fit.Lstar_err = err;
    return r;
}

} // namespace

TEST_CASE("L* that grows then stops gives the saturation length of the plateau", "[scaling][crossover]")
{
    // L* = 10, 14, 20, 30, then 40 +- 2, 41 +- 2, 39 +- 4 (given out of order): the
    // curve at 0.005 is the first within sqrt(2^2 + 2^2) of the largest (41), so the
    // last three are saturated; Lsat = (40/4 + 41/4 + 39/16) / (1/4 + 1/4 + 1/16),
    // error max(1/sqrt(sum w), scatter) = 1/sqrt(9/16) = 4/3.
    std::vector<CrossoverRow> rows{row(0.005, 40, 2), row(0.001, 10, 1), row(0.002, 14, 1), row(0.003, 20, 1),
                                   row(0.004, 30, 2), row(0.006, 41, 2), row(0.007, 39, 4)};
    const Saturation s = find_saturation(rows);
    REQUIRE(s.saturated_from.has_value());
    CHECK(*s.saturated_from == Approx(0.005));
    CHECK(s.max_eps == Approx(0.0045));
    CHECK(s.saturated == 3);
    CHECK(s.Lsat == Approx((40.0 / 4 + 41.0 / 4 + 39.0 / 16) / (0.5625)));
    CHECK(s.Lsat_err == Approx(4.0 / 3));
    CHECK(rows[0].eps1 == 0.001);
    CHECK_FALSE(rows[3].saturated);
    CHECK(rows[4].saturated);
    CHECK(rows[6].saturated);
}

TEST_CASE("saturation: the largest L* itself, or a missing crossover past it, saturates; the fit keeps its minimum",
          "[scaling][crossover]")
{
    // The largest L* (30 at 0.004) lies within its own error: saturated from there, with
    // the two curves past it that have no crossover; Lsat is the only saturated L*.
    std::vector<CrossoverRow> rows{row(0.001, 10, 1), row(0.002, 15, 1), row(0.003, 20, 1), row(0.004, 30, 1),
                                   row(0.005, 0, 0), row(0.006, 0, 0)};
    Saturation s = find_saturation(rows);
    CHECK(*s.saturated_from == Approx(0.004));
    CHECK(s.max_eps == Approx(0.0035));
    CHECK(s.Lsat == 30);
    CHECK(s.Lsat_err == 1);
    CHECK(s.saturated == 3);
    // Three curves growing to the end and min_fit 3: nothing saturates; Lsat is the
    // largest L* (a lower bound), max_eps above every curve.
    std::vector<CrossoverRow> growing{row(0.001, 10, 1), row(0.002, 15, 1), row(0.003, 20, 1)};
    s = find_saturation(growing);
    CHECK_FALSE(s.saturated_from.has_value());
    CHECK(s.saturated == 0);
    CHECK(s.Lsat == 20);
    CHECK(s.max_eps > 0.003);
    // Saturated at once: min_fit curves are still kept for the collapse.
    std::vector<CrossoverRow> flat{row(0.001, 30, 2), row(0.002, 30, 2), row(0.003, 30, 2), row(0.004, 30, 2)};
    s = find_saturation(flat, 3);
    CHECK(*s.saturated_from == Approx(0.004));
    std::vector<CrossoverRow> none{row(0.001, 0, 0)};
    CHECK_THROWS_AS(find_saturation(none), Failure);
}

TEST_CASE("plateau onset of a sharp break: where the power law comes within 1 + f of the plateau",
          "[scaling][crossover][onset]")
{
    // y = (L/60)^-0.6 below 60, 1 above, on L = 1.1^k: the onset (1 + f) = (L/60)^-0.6 lies
    // at 60 (1.1)^(-1/0.6) = 51.2 for f = 0.1, between two points of the power law
    // (49.8 and 54.8), so the log-log interpolation is exact; before the break.
    Curve c;
    c.eps1 = 0.01;
    for (int k = 0; k <= 60; ++k) {
        Point p;
        p.L = std::pow(1.1, k);
        p.y = p.L < 60 ? std::pow(p.L / 60, -0.6) : 1.0;
        p.yerr = 0.01 * p.y;
        c.points.push_back(p);
    }
    for (double f : {0.1, 0.3}) {
        const Crossover x = fit_crossover(c, f);
        CHECK(x.Lstar == Approx(60).epsilon(1e-3));
        CHECK(x.plateau == Approx(1).epsilon(1e-6));
        REQUIRE(x.onset_found);
        CHECK_FALSE(x.onset_below);
        CHECK(x.Lonset == Approx(60 * std::pow(1 + f, -1 / 0.6)).epsilon(1e-4));
        CHECK(x.Lonset < x.Lstar);
        // Errors of 1 % and the plateau's the other way: the band edge moves by
        // (0.01 + dP/P) / 0.6 in ln L either way.
        CHECK(x.plateau_err > 0);
        CHECK(x.Lonset_err == Approx(x.Lonset * (0.01 + x.plateau_err / x.plateau) / 0.6).epsilon(0.02));
    }
}

TEST_CASE("plateau onset of a smooth crossover lies above the asymptotes' intersection", "[scaling][crossover][onset]")
{
    // y = L^-rho (1 + (L/L*)^2)^(rho/2), rho 0.6, L* = 20, on L = 2^(k/4) up to 2^10: against
    // its fitted plateau P the onset solves y = 1.1 P; with the true plateau L*^-rho it
    // would be L* / sqrt(1.1^(2/rho) - 1) = 1.64 L*.
    const double rho = 0.6, Ls = 20;
    auto y_of = [&](double L) { return std::pow(L, -rho) * std::pow(1 + (L / Ls) * (L / Ls), rho / 2); };
    Curve c;
    c.eps1 = 0.02;
    for (int k = 0; k <= 40; ++k) {
        Point p;
        p.L = std::pow(2.0, k / 4.0);
        p.y = y_of(p.L);
        p.yerr = 0.002 * p.y;
        c.points.push_back(p);
    }
    const Crossover x = fit_crossover(c);
    CHECK(x.plateau == Approx(std::pow(Ls, -rho)).epsilon(0.03));
    // Bisection on the exact curve for y = 1.1 P (y falls monotonically towards P).
    double lo = 1, hi = 1024;
    for (int it = 0; it < 100; ++it) {
        const double mid = std::sqrt(lo * hi);
        (y_of(mid) > 1.1 * x.plateau ? lo : hi) = mid;
    }
    REQUIRE(x.onset_found);
    // The interpolation between points 2^(1/4) apart on a curved log-log line: within 1 %.
    CHECK(x.Lonset == Approx(lo).epsilon(0.01));
    CHECK(x.Lonset > x.Lstar);      // the fitted L* (25 here: the fit of a smooth curve)
    CHECK(x.Lonset > 1.3 * Ls);
    CHECK(Ls / std::sqrt(std::pow(1.1, 2 / rho) - 1) == Approx(1.64 * Ls).epsilon(0.01));
}

TEST_CASE("plateau onset: a curve still falling at its end has none, one inside the band from the start is below",
          "[scaling][crossover][onset]")
{
    Curve c;
    for (int k = 0; k < 8; ++k) c.points.push_back({std::pow(2.0, k), std::pow(2.0, -0.5 * k), 0.01, 0, false, 0});
    // Against a plateau far below the curve's end: not reached.
    Onset o = plateau_onset(c, 1e-3, 1e-5, 0.1);
    CHECK_FALSE(o.found);
    // Against a plateau at the first value: the whole curve lies within the band.
    o = plateau_onset(c, 1.0, 0.01, 0.1);
    CHECK(o.found);
    CHECK(o.below);
    CHECK(o.L == 1);
    CHECK_THROWS_AS(plateau_onset(c, 1.0, 0.01, 0), Failure);
}

TEST_CASE("the error walk ends for scales that agree to rounding (issue 29: a loop without a bound)",
          "[scaling][crossover]")
{
    // Scales L = exp(460 + k 5e-12): the scan's grid step (1.5e-11 / 2000) is below the
    // rounding of ln L (ulp 5.7e-14), so b + step == b; the old walk added the step for ever.
    // ln y = 1e10 max(460 + 1.25e-11 - ln L, 0): a break inside the data.
    Curve c;
    c.eps1 = 0.003;
    for (int k = 0; k < 6; ++k) {
        Point p;
        const double u = 460 + k * 5e-12;
        p.L = std::exp(u);
        p.y = std::exp(1e10 * std::max(460 + 1.25e-11 - u, 0.0)) * (1 + 1e-3 * ((k * 7) % 3 - 1));
        p.yerr = 0.01 * p.y;
        c.points.push_back(p);
    }
    auto x = try_fit_crossover(c);
    if (x) {
        CHECK(std::isfinite(x->Lstar));
        CHECK(std::isfinite(x->Lstar_err));
        CHECK(x->Lstar_err >= 0);
    }
}
