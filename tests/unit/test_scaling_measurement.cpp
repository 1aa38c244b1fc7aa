// The collapse as a measurement (issue 25): a quality continuous in the exponents, exact
// families on the project's grid recovered, a verdict that rejects what cannot collapse,
// one-sided bounds where the search box pins a parameter, Birge-scaled errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "scaling/collapse.hpp"
#include "scaling/synthetic.hpp"

using namespace gran::scaling;

namespace {

FitSettings fixed_ec(double ec)
{
    FitSettings s;
    s.ec = ec;
    return s;
}

/// The largest change of S between neighbouring values of nu on [a, b] with step h.
double largest_step(const CollapseProblem& problem, double rho, double ec, double a, double b, double h)
{
    double worst = 0, prev = problem.quality({rho, a, ec}).S;
    for (double nu = a + h; nu <= b; nu += h) {
        const double S = problem.quality({rho, nu, ec}).S;
        worst = std::max(worst, std::abs(S - prev));
        prev = S;
    }
    return worst;
}

} // namespace

TEST_CASE("the quality is continuous in nu: its steps shrink with the grid step", "[scaling][collapse][measure]")
{
    // On the project's grid the stages' ln Delta differ by ratios that make points of two
    // curves coincide at many nu (the old notches). A continuous S changes by O(h) between
    // neighbours h apart: halving h halves the largest step. A jump would not shrink.
    const CurveSet set = make_family(project_family(0.55, 1.5, 0.03, 0.005));
    for (Interpolant how : {Interpolant::cubic, Interpolant::line}) {
        CollapseOptions o;
        o.interpolant = how;
        CollapseProblem problem(set, o);
        const double coarse = largest_step(problem, 0.6, 0.03, 1.2, 2.2, 2e-4);
        const double fine = largest_step(problem, 0.6, 0.03, 1.2, 2.2, 1e-4);
        INFO((how == Interpolant::cubic ? "cubic" : "line") << ": largest step " << coarse << " at h = 2e-4, " << fine
                                                              << " at h = 1e-4");
        CHECK(coarse > 0);
        CHECK(fine < 0.6 * coarse);
    }
}

TEST_CASE("exact families with nu stepping from 1.40 to 1.60 are followed within 0.01, monotonically",
          "[scaling][collapse][measure]")
{
    double prev = 0;
    for (int k = 0; k <= 10; ++k) {
        const double nu = 1.40 + 0.02 * k;
        const CurveSet set = make_family(project_family(0.55, nu, 0.03, 0.005));
        CollapseProblem problem(set, {});
        const FitResult r = fit_collapse(problem, fixed_ec(0.03));
        INFO("true nu " << nu << ": fitted " << r.p.nu << " +- " << r.err.nu << ", rho " << r.p.rho << ", S " << r.q.S);
        CHECK(std::abs(r.p.nu - nu) < 0.01);
        CHECK(r.p.nu > prev);
        CHECK_FALSE(r.rejected);
        prev = r.p.nu;
    }
}

TEST_CASE("exact families on the project's grid are recovered within 2 errors and 3 %, ec fixed and fitted",
          "[scaling][collapse][measure]")
{
    struct Truth {
        double rho, nu;
    };
    for (const Truth t : {Truth{0.55, 1 / 0.55}, Truth{0.3, 2.0}})
        for (bool fit_ec : {false, true}) {
            const CurveSet set = make_family(project_family(t.rho, t.nu, 0.03, 0.005));
            CollapseProblem problem(set, {});
            FitSettings s = fixed_ec(0.03);
            s.fit_ec = fit_ec;
            const FitResult r = fit_collapse(problem, s);
            INFO("truth rho " << t.rho << " nu " << t.nu << (fit_ec ? ", ec fitted: " : ", ec fixed: ") << "rho " << r.p.rho
                              << " +- " << r.err.rho << ", nu " << r.p.nu << " +- " << r.err.nu << ", ec " << r.p.ec
                              << " +- " << r.err.ec << ", S " << r.q.S);
            CHECK_FALSE(r.rejected);
            CHECK(r.unconstrained.empty());
            CHECK(std::abs(r.p.rho - t.rho) <= std::min(2 * r.err.rho, 0.03 * t.rho));
            CHECK(std::abs(r.p.nu - t.nu) <= std::min(2 * r.err.nu, 0.03 * t.nu));
            if (fit_ec) CHECK(std::abs(r.p.ec - 0.03) <= std::min(2 * r.err.ec, 0.03 * 0.03));
            for (int d = 0; d < (fit_ec ? 3 : 2); ++d) CHECK(r.bound[d].side == Bound::determined);
        }
}

TEST_CASE("families that cannot collapse are rejected; the exact and noisy good ones are not",
          "[scaling][collapse][measure]")
{
    // Two halves with different rho: the four stages nearest ec carry an extra L^-0.15.
    SyntheticFamily halves = project_family(0.55, 1 / 0.55, 0.03, 0.005);
    const double ec = 0.03;
    halves.H = [](double x) { return 1 + std::pow(x, 0.55); };
    CurveSet two = make_family(halves);
    for (auto& c : two.curves)
        if ((ec - c.eps1) / ec <= 0.3 + 1e-9)
            for (auto& p : c.points) p.y *= std::pow(p.L, -0.15), p.yerr *= std::pow(p.L, -0.15);
    // A kink: the same curves bend up by (L/4)^0.3 beyond L = 4.
    CurveSet kink = make_family(halves);
    for (auto& c : kink.curves)
        if ((ec - c.eps1) / ec <= 0.3 + 1e-9)
            for (auto& p : c.points)
                if (p.L > 4) p.y *= std::pow(p.L / 4, 0.3), p.yerr *= std::pow(p.L / 4, 0.3);
    for (const CurveSet* set : {&two, &kink}) {
        CollapseProblem problem(*set, {});
        const FitResult r = fit_collapse(problem, fixed_ec(ec));
        INFO((set == &two ? "two halves" : "kink") << ": S/dof " << r.quality_per_dof << ", level " << r.reject_level);
        CHECK(r.rejected);
        CHECK(r.quality_per_dof > r.reject_level);
    }
    // The same family without the defect, exact and with 3 % noise (20 seeds: a 3-sigma
    // rule rejects very few good collapses).
    CollapseProblem exact(make_family(halves), {});
    CHECK_FALSE(fit_collapse(exact, fixed_ec(ec)).rejected);
    SyntheticFamily noisy = project_family(0.55, 1 / 0.55, ec, 0.03);
    int rejected = 0;
    for (int seed = 1; seed <= 20; ++seed) {
        gran::Random random(seed);
        CollapseProblem problem(make_family(noisy, &random), {});
        FitSettings s = fixed_ec(ec);
        rejected += fit_collapse(problem, s).rejected;
    }
    INFO(rejected << " of 20 noisy good collapses rejected");
    CHECK(rejected <= 1);
}

TEST_CASE("a parameter pinned on the edge of the search box is a one-sided bound", "[scaling][collapse][measure]")
{
    const CurveSet set = make_family(project_family(0.55, 1 / 0.55, 0.03, 0.01));
    CollapseProblem problem(set, {});
    FitSettings s = fixed_ec(0.03);
    s.nu_max = 1.6; // below the truth: the minimum sits on the upper edge
    const FitResult r = fit_collapse(problem, s);
    INFO("nu " << r.p.nu << " +- " << r.err.nu << ", bound " << r.bound[1].value);
    CHECK(r.p.nu == Approx(1.6).margin(1e-6));
    CHECK(r.bound[1].side == Bound::lower);
    CHECK(r.bound[1].value < 1.6);
    CHECK(r.bound[1].value > s.nu_min);
    // the error is half the reach to the bound, never the box's standard deviation
    CHECK(r.err.nu == Approx((1.6 - r.bound[1].value) / 2));
    CHECK(r.interval_hi[1].nu == s.nu_max);
    // Mirror: the box's lower edge above the truth gives an upper bound.
    FitSettings up = fixed_ec(0.03);
    up.nu_min = 2.0;
    const FitResult u = fit_collapse(problem, up);
    CHECK(u.bound[1].side == Bound::upper);
    CHECK(u.bound[1].value > 2.0);
    CHECK(u.bound[1].value < up.nu_max);
}

TEST_CASE("errors of a fit with S/dof above 1 carry the Birge factor", "[scaling][collapse][measure]")
{
    // The same noisy ensemble with its error bars understated by 1.15: chi2/dof rises by
    // 1.15^2 exactly (same optimum), and the Birge factor gives the errors back.
    SyntheticFamily f = project_family(0.55, 1 / 0.55, 0.03, 0.02);
    gran::Random random(11);
    const CurveSet honest = make_family(f, &random);
    CurveSet understated = honest;
    for (auto& c : understated.curves)
        for (auto& p : c.points) p.yerr /= 1.15;
    const FitResult a = fit_collapse(CollapseProblem(honest, {}), fixed_ec(0.03));
    const FitResult b = fit_collapse(CollapseProblem(understated, {}), fixed_ec(0.03));
    INFO("honest S/dof " << a.quality_per_dof << " (Birge " << a.birge << "), understated " << b.quality_per_dof
                         << " (Birge " << b.birge << ")");
    REQUIRE_FALSE(b.rejected);
    CHECK(b.quality_per_dof == Approx(a.quality_per_dof * 1.3225).epsilon(0.1));
    CHECK(b.birge > 1);
    // err^2 goes as max(1, chi2/dof) / curvature, the curvature 1.3225 times larger for b:
    const double q = a.quality_per_dof, expected = std::sqrt(std::max(1.0, 1.3225 * q) / (1.3225 * std::max(1.0, q)));
    CHECK(b.err.nu / a.err.nu == Approx(expected).epsilon(0.1));
    CHECK(b.err.rho / a.err.rho == Approx(expected).epsilon(0.1));
    // without the factor the understated bars would give errors 1.15 times too small
    CHECK(b.err.nu > a.err.nu / 1.15 * 1.05);
}

TEST_CASE("the profile of nu has its minimum at the fit and rises on both sides", "[scaling][collapse][measure]")
{
    const CurveSet set = make_family(project_family(0.55, 1 / 0.55, 0.03, 0.005));
    CollapseProblem problem(set, {});
    FitSettings s = fixed_ec(0.03);
    const FitResult r = fit_collapse(problem, s);
    std::vector<double> values;
    for (int i = 0; i <= 100; ++i) values.push_back(s.nu_min + (s.nu_max - s.nu_min) * i / 100);
    const auto rows = profile_scan(problem, s, r, 1, values);
    REQUIRE(rows.size() == 101);
    double best = INFINITY, at = 0;
    for (const auto& row : rows)
        if (row.ok) {
            CHECK(row.S >= r.q.S - 1e-9);
            if (row.S < best) best = row.S, at = row.value;
        }
    CHECK(std::abs(at - r.p.nu) <= (s.nu_max - s.nu_min) / 100);
    CHECK(rows.front().S > r.q.S + 1);
    CHECK(rows.back().S > r.q.S + 1);
}
