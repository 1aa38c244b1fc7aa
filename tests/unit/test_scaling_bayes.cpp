// Tests of the Bayesian (Gaussian-process) collapse and of the flag for exponents the
// data do not determine (scaling/bayes, scaling/collapse).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "scaling/bayes.hpp"
#include "scaling/collapse.hpp"
#include "scaling/synthetic.hpp"

using namespace gran::scaling;

namespace {

SyntheticFamily crossover_family(double rel_err)
{
    SyntheticFamily f;
    f.rho = 0.6;
    f.nu = 1.2;
    f.ec = 0.05;
    f.eps1 = {0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04};
    f.L0 = 1;
    f.levels = 11;
    f.H = [](double x) { return std::pow(1 + (x / 8) * (x / 8), 0.3); };
    f.rel_err = rel_err;
    return f;
}

/// Curves that are the same constant at every eps1: no crossover, nu undetermined.
CurveSet flat_curves(gran::Random& random)
{
    SyntheticFamily f = crossover_family(0.03);
    f.rho = 0;
    f.H = [](double) { return 1.0; };
    return make_family(f, &random);
}

} // namespace

TEST_CASE("the Gaussian-process likelihood matches the closed form of a constant kernel", "[scaling][bayes]")
{
    // With rho = nu = 0 and a length scale far beyond the data, k = a + c for every pair:
    // C = s^2 I + b 1 1^T, b = a + c, so
    //   Y^T C^-1 Y = (|Y|^2 - b (sum Y)^2 / (s^2 + n b)) / s^2,  log det C = n log s^2 + log(1 + n b / s^2).
    CurveSet set;
    const double s = 0.1;
    Curve c1{0.01, {}}, c2{0.02, {}};
    const double y[4] = {1.0, 1.2, 0.9, 1.5};
    c1.points = {{1, y[0], s * y[0]}, {2, y[1], s * y[1]}};
    c2.points = {{1.5, y[2], s * y[2]}, {3, y[3], s * y[3]}};
    set.curves = {c1, c2};
    const double ln_theta[3] = {std::log(0.3), 30, std::log(0.2)};
    const double b = 0.5, n = 4, s2 = s * s;
    double sum = 0, sq = 0;
    for (double v : y) sum += std::log(v), sq += std::log(v) * std::log(v);
    const double quad = (sq - b * sum * sum / (s2 + n * b)) / s2;
    const double logdet = n * std::log(s2) + std::log(1 + n * b / s2);
    const double expected = 0.5 * quad + 0.5 * logdet + 0.5 * n * std::log(2 * M_PI);
    CHECK(bayes_nll(set, {}, {0, 0, 1}, ln_theta) == Approx(expected).epsilon(1e-9));
    // One curve only: no collapse to judge.
    set.curves.pop_back();
    CHECK(std::isinf(bayes_nll(set, {}, {0, 0, 1}, ln_theta)));
}

TEST_CASE("the Bayesian collapse recovers planted exponents within its errors", "[scaling][bayes]")
{
    int inside_rho = 0, inside_nu = 0;
    const int seeds = 6;
    for (int seed = 1; seed <= seeds; ++seed) {
        gran::Random random(seed);
        const CurveSet set = make_family(crossover_family(0.01), &random);
        BayesSettings b;
        b.fit.ec = 0.05;
        const BayesResult r = bayes_collapse(set, {}, b);
        CHECK(r.unconstrained.empty());
        CHECK(r.hessian);
        CHECK(r.err.rho > 0);
        CHECK(r.err.rho < 0.05);
        CHECK(r.err.nu < 0.3);
        // Within 3 sigma every time (a 0.3 % chance each for a calibrated error).
        CHECK(std::abs(r.p.rho - 0.6) < 3 * r.err.rho);
        CHECK(std::abs(r.p.nu - 1.2) < 3 * r.err.nu);
        inside_rho += std::abs(r.p.rho - 0.6) < r.err.rho;
        inside_nu += std::abs(r.p.nu - 1.2) < r.err.nu;
    }
    // 1 sigma about 68 %: at least 2 of 6 (binomial tail below 2: 1.7 %).
    CHECK(inside_rho >= 2);
    CHECK(inside_nu >= 2);
}

TEST_CASE("on flat curves nu is reported unconstrained, with a wide error, by both methods", "[scaling][bayes][collapse]")
{
    gran::Random random(5);
    const CurveSet set = flat_curves(random);
    FitSettings s;
    s.ec = 0.05;
    const double box = (s.nu_max - s.nu_min) / std::sqrt(12.0);
    CollapseProblem problem(set, {});
    FitResult hh = fit_collapse(problem, s);
    CHECK(hh.unconstrained.find("nu") != std::string::npos);
    CHECK(hh.err.nu >= box);
    BayesSettings b;
    b.fit = s;
    const BayesResult r = bayes_collapse(set, {}, b);
    CHECK(r.unconstrained.find("nu") != std::string::npos);
    CHECK(r.err.nu >= box);
    // rho is determined (0: the curves are flat) and not flagged.
    CHECK(hh.unconstrained.find("rho") == std::string::npos);
    CHECK(std::abs(hh.p.rho) < 3 * hh.err.rho + 1e-3);
}

TEST_CASE("a planted family with a crossover leaves no exponent unconstrained", "[scaling][collapse]")
{
    gran::Random random(2);
    const CurveSet set = make_family(crossover_family(0.03), &random);
    FitSettings s;
    s.fit_ec = true;
    CollapseProblem problem(set, {});
    FitResult hh = fit_collapse(problem, s);
    CHECK(hh.unconstrained.empty());
}
