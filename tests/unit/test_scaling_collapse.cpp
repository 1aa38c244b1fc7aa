// Tests of the collapse quality and its fit on planted families (scaling/collapse).
#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/cli.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"
#include "scaling/collapse.hpp"
#include "scaling/synthetic.hpp"

using namespace gran::scaling;

namespace {

struct Shape {
    std::string name;
    std::function<double(double)> H;
};

/// Master curves with different shapes (all with curvature in log-log, so that
/// rho and nu are identifiable).
std::vector<Shape> shapes(double rho)
{
    return {
        {"smooth crossover to a plateau", [rho](double x) { return std::pow(1 + std::pow(x, 2 * rho), 0.5); }},
        {"sharp crossover to a plateau", [rho](double x) { return std::pow(1 + std::pow(x, 4 * rho), 0.25); }},
        {"bump", [](double x) { return 1 + 0.8 * std::exp(-0.5 * std::log(x) * std::log(x)); }},
        {"linear growth", [](double x) { return 1 + x; }},
    };
}

SyntheticFamily family(double rho, double nu, double ec, std::function<double(double)> H)
{
    SyntheticFamily f;
    f.rho = rho;
    f.nu = nu;
    f.ec = ec;
    f.eps1 = {0.2 * ec, 0.4 * ec, 0.55 * ec, 0.7 * ec, 0.8 * ec};
    f.L0 = 0.05;
    f.levels = 12;
    f.H = std::move(H);
    f.rel_err = 0.01;
    return f;
}

} // namespace

TEST_CASE("the quality of two small curves matches a hand computation", "[scaling][collapse]")
{
    // With rho = 0 and nu = 0, X = ln L and Y = ln y. Curve A: X = 0, 1, 2, Y = 0;
    // curve B: X = 0.5, 1.5, Y = 0.1, 0.3; every dY = 0.1. Three points lie inside the
    // other curve's range (straight-line interpolants; the cubic would give the same values
    // but other variances on A):
    // A at X = 1 against B's line (Y_fit 0.2, variance 0.005): 0.04 / 0.015, with the taper
    // weight s(0.5) s(0.5) = 0.25 (B's one interval on either side);
    // B at X = 0.5 and 1.5 against A's line (0, variance 0.005): 0.01 / 0.015 and
    // 0.09 / 0.015, each with the weight s(0.5) s(1.5) = 0.5. S = sum W r^2 / var / sum W.
    CurveSet set;
    Curve a{0.01, {}}, b{0.02, {}};
    for (double X : {0.0, 1.0, 2.0}) a.points.push_back({std::exp(X), 1.0, 0.1});
    b.points.push_back({std::exp(0.5), std::exp(0.1), 0.1 * std::exp(0.1)});
    b.points.push_back({std::exp(1.5), std::exp(0.3), 0.1 * std::exp(0.3)});
    set.curves = {a, b};
    CollapseOptions o;
    o.min_overlap = 0.2; // the compared weight is 1.25 of the 5 admitted points
    o.interpolant = Interpolant::line;
    CollapseProblem problem(set, o);
    Quality q = problem.quality({0, 0, 1});
    REQUIRE(q.ok);
    CHECK_FALSE(CollapseProblem(set, {}).quality({0, 0, 1}).ok); // below the default half
    CHECK(q.npoints == 3);
    CHECK(q.admitted == 5);
    CHECK(q.weight == Approx(1.25).epsilon(1e-12));
    CHECK(q.S == Approx((0.25 * 0.04 + 0.5 * 0.01 + 0.5 * 0.09) / 0.015 / 1.25).epsilon(1e-12));
}

TEST_CASE("the quality vanishes at the planted exponents when the master curve is straight in log-log",
          "[scaling][collapse]")
{
    // Linear interpolation is exact for H(x) = x^0.7, so S is round-off at the truth
    // (a curved H leaves an interpolation error of the order of its curvature).
    auto f = family(0.5, 1.5, 0.05, [](double x) { return std::pow(x, 0.7); });
    CurveSet set = make_family(f);
    CollapseProblem problem(set, {});
    Quality q = problem.quality({0.5, 1.5, 0.05});
    REQUIRE(q.ok);
    CHECK(q.S < 1e-20);
    CHECK(q.npoints > set.point_count() / 2);
    CHECK(problem.quality({0.5, 1.6, 0.05}).S > 1);
}

TEST_CASE("the cubic interpolant is exact for a master curve that is a parabola in log-log",
          "[scaling][collapse]")
{
    // ln H = 0.3 (ln x)^2: HH's straight lines leave an interpolation error, the cubic
    // Hermite with the three-point parabolas' slopes none (round-off).
    auto f = family(0.5, 1.5, 0.05, [](double x) { return std::exp(0.3 * std::log(x) * std::log(x)); });
    CurveSet set = make_family(f);
    CollapseOptions line, quad;
    line.interpolant = Interpolant::line;
    Quality ql = CollapseProblem(set, line).quality({0.5, 1.5, 0.05});
    Quality qq = CollapseProblem(set, quad).quality({0.5, 1.5, 0.05});
    REQUIRE(ql.ok);
    REQUIRE(qq.ok);
    INFO("line " << ql.S << ", quadratic " << qq.S);
    CHECK(ql.S > 1);
    CHECK(qq.S < 1e-12);
    CHECK(qq.npoints == ql.npoints);
}

TEST_CASE("the overlap safeguard rejects curves slid apart", "[scaling][collapse]")
{
    auto f = family(0.5, 1.5, 0.05, shapes(0.5)[0].H);
    CurveSet set = make_family(f);
    CollapseProblem problem(set, {});
    CHECK(problem.quality({0.5, 1.5, 0.05}).ok);
    // nu = 40 shifts the curves by 40 ln(Delta) apart: no point is bracketed any more.
    Quality q = problem.quality({0.5, 40, 0.05});
    CHECK_FALSE(q.ok);
    CHECK(q.npoints < q.admitted / 2);
}

TEST_CASE("rho and nu of noiseless planted families are recovered within 0.02", "[scaling][collapse]")
{
    for (double rho : {0.3, 0.8})
        for (double nu : {0.7, 2.0})
            for (const auto& shape : shapes(rho)) {
                INFO(shape.name << ", rho " << rho << ", nu " << nu);
                CurveSet set = make_family(family(rho, nu, 0.05, shape.H));
                CollapseProblem problem(set, {});
                FitSettings s;
                s.ec = 0.05;
                FitResult r = fit_collapse(problem, s);
                CHECK(std::abs(r.p.rho - rho) < 0.02);
                CHECK(std::abs(r.p.nu - nu) < 0.02);
                CHECK(r.q.S < 3); // the interpolation error of a curved H on a factor-2 grid
            }
}

TEST_CASE("ec is recovered within a few percent with fit_ec", "[scaling][collapse]")
{
    for (const auto& shape : shapes(0.5)) {
        INFO(shape.name);
        CurveSet set = make_family(family(0.5, 1.2, 0.05, shape.H));
        CollapseProblem problem(set, {});
        FitSettings s;
        s.fit_ec = true;
        FitResult r = fit_collapse(problem, s);
        CHECK(std::abs(r.p.ec - 0.05) < 0.03 * 0.05);
        CHECK(std::abs(r.p.rho - 0.5) < 0.02);
        CHECK(std::abs(r.p.nu - 1.2) < 0.02 * 1.2 + 0.02);
    }
}

namespace {

/// Fraction of seeds whose true value lies within k reported standard errors, k = 1, 2, 3.
struct Coverage {
    int n = 0, in[3][3] = {};
    void add(const double truth[3], const double est[3], const double err[3], int dims)
    {
        ++n;
        for (int d = 0; d < dims; ++d)
            for (int k = 1; k <= 3; ++k) in[d][k - 1] += std::abs(est[d] - truth[d]) <= k * err[d];
    }
    double fraction(int d, int k) const { return static_cast<double>(in[d][k - 1]) / n; }
};

Coverage coverage_study(const Shape& shape, bool fit_ec, int seeds, double rel_err, bool quadratic = false)
{
    Coverage c;
    for (int seed = 1; seed <= seeds; ++seed) {
        auto f = family(0.5, 1.2, 0.05, shape.H);
        f.rel_err = rel_err;
        gran::Random random(seed);
        CurveSet set = make_family(f, &random);
        CollapseOptions options;
        options.interpolant = quadratic ? Interpolant::cubic : Interpolant::line;
        CollapseProblem problem(set, options);
        FitSettings s;
        s.fit_ec = fit_ec;
        s.ec = 0.05;
        FitResult r = fit_collapse(problem, s);
        const double truth[3] = {0.5, 1.2, 0.05}, est[3] = {r.p.rho, r.p.nu, r.p.ec},
                     err[3] = {r.err.rho, r.err.nu, r.err.ec};
        c.add(truth, est, err, fit_ec ? 3 : 2);
    }
    return c;
}

} // namespace

TEST_CASE("with noise, the planted exponents lie inside three reported standard errors nearly always",
          "[scaling][collapse]")
{
    // 40 seeds per shape keep this fast; the [slow] study below uses 200 and fits ec too.
    for (const auto& shape : shapes(0.5)) {
        Coverage c = coverage_study(shape, false, 40, 0.03);
        for (int d = 0; d < 2; ++d) {
            INFO(shape.name << ", parameter " << d << ": 1 sigma " << c.fraction(d, 1) << ", 2 sigma "
                            << c.fraction(d, 2) << ", 3 sigma " << c.fraction(d, 3));
            CHECK(c.fraction(d, 3) >= 0.95);
            CHECK(c.fraction(d, 1) >= 0.5);
            CHECK(c.fraction(d, 1) <= 0.95); // errors not so wide that they say nothing
        }
    }
}

TEST_CASE("coverage of the curvature errors over 200 seeds, with and without fitting ec", "[scaling][collapse][.][slow]")
{
    for (bool fit_ec : {false, true})
        for (const auto& shape : shapes(0.5)) {
            Coverage c = coverage_study(shape, fit_ec, 200, 0.03);
            for (int d = 0; d < (fit_ec ? 3 : 2); ++d) {
                WARN((fit_ec ? "fit ec, " : "fixed ec, ") << shape.name << ", " << (d == 0 ? "rho" : d == 1 ? "nu" : "ec")
                                                          << ": within 1/2/3 sigma " << c.fraction(d, 1) << " "
                                                          << c.fraction(d, 2) << " " << c.fraction(d, 3));
                // Measured (c = 2): within 3 sigma 0.995-1 with ec fixed, 0.945-1 with ec fitted.
                CHECK(c.fraction(d, 3) >= (fit_ec ? 0.93 : 0.97));
                CHECK(c.fraction(d, 1) >= 0.55);
            }
        }
}

TEST_CASE("an x window cannot be won by sliding a curve out of it", "[scaling][collapse]")
{
    auto f = family(0.5, 1.5, 0.05, shapes(0.5)[0].H);
    CurveSet set = make_family(f);
    CollapseOptions window;
    window.x_min = 0.5;
    window.x_max = 20;
    CollapseProblem problem(set, window);
    Quality truth = problem.quality({0.5, 1.5, 0.05});
    REQUIRE(truth.ok);
    CHECK(truth.admitted < set.point_count());
    // With nu = 6 the curve nearest ec (Delta = 0.2) has x = L 0.2^6 <= 0.007 (L <= 102),
    // wholly left of the window: rejected, whatever its S.
    Quality slid = problem.quality({0.5, 6, 0.05});
    CHECK_FALSE(slid.ok);
}

TEST_CASE("the fit does not depend on the number of threads", "[scaling][collapse]")
{
    auto f = family(0.5, 1.2, 0.05, shapes(0.5)[1].H);
    gran::Random noise(4);
    CurveSet set = make_family(f, &noise);
    CollapseProblem problem(set, {});
    FitSettings one, two;
    one.fit_ec = two.fit_ec = true;
    two.threads = 2;
    FitResult a = fit_collapse(problem, one), b = fit_collapse(problem, two);
    CHECK(a.p.rho == b.p.rho);
    CHECK(a.p.nu == b.p.nu);
    CHECK(a.p.ec == b.p.ec);
    CHECK(a.err.ec == b.err.ec);
}

TEST_CASE("the fit does not depend on the order of the input rows", "[scaling][collapse]")
{
    auto f = family(0.5, 1.2, 0.05, shapes(0.5)[2].H);
    gran::Random noise(11);
    CurveSet set = make_family(f, &noise);
    std::vector<std::string> rows;
    for (const auto& c : set.curves)
        for (const auto& p : c.points)
            rows.push_back(gran::io::to_text(c.eps1) + " " + gran::io::to_text(p.L) + " " + gran::io::to_text(p.y) +
                           " " + gran::io::to_text(p.yerr));
    auto fit = [&](const std::vector<std::string>& r) {
        std::string text = "# eps1 L y y_err\n";
        for (const auto& line : r) text += line + "\n";
        CurveSet s = read_curves(gran::io::parse_table(text, "t"), "y");
        FitSettings settings;
        settings.fit_ec = true;
        return fit_collapse(CollapseProblem(s, {}), settings);
    };
    FitResult a = fit(rows);
    gran::Random random(2);
    random.shuffle(rows);
    FitResult b = fit(rows);
    CHECK(a.p.rho == b.p.rho);
    CHECK(a.p.nu == b.p.nu);
    CHECK(a.p.ec == b.p.ec);
    CHECK(a.q.S == b.q.S);
    CHECK(a.err.nu == b.err.nu);
}

TEST_CASE("coverage of the curvature errors with the quadratic local fit", "[scaling][collapse][.][slow]")
{
    for (bool fit_ec : {false, true})
        for (const auto& shape : shapes(0.5)) {
            Coverage c = coverage_study(shape, fit_ec, 200, 0.03, true);
            for (int d = 0; d < (fit_ec ? 3 : 2); ++d) {
                WARN("quadratic, " << (fit_ec ? "fit ec, " : "fixed ec, ") << shape.name << ", "
                                   << (d == 0 ? "rho" : d == 1 ? "nu" : "ec") << ": within 1/2/3 sigma "
                                   << c.fraction(d, 1) << " " << c.fraction(d, 2) << " " << c.fraction(d, 3));
                // Measured: rho 0.99-1, but nu 0.85-0.91 and ec 0.84-0.9 within 3 sigma: the
                // parabola follows the noise, so these errors are too small (docs/scaling.md
                // says to use the bootstrap with it). This guards against getting worse.
                CHECK(c.fraction(d, 3) >= 0.8);
                CHECK(c.fraction(d, 1) >= 0.45);
            }
        }
}

TEST_CASE("l_min leaves out the small scales after dividing by the mesh value", "[scaling][collapse]")
{
    using namespace gran::scaling;
    CurveSet set;
    set.column = "y";
    Curve c;
    c.eps1 = 0.001;
    // mesh row y = 4, then L = 1, 2, 4, 8 with y = 2, 1, 0.5, 0.25
    c.points = {{0.5, 4, 0.4, 0, true, 1}, {1, 2, 0.2, 0, false, 2}, {2, 1, 0.1, 0, false, 3},
                {4, 0.5, 0.05, 0, false, 4}, {8, 0.25, 0.025, 0, false, 5}};
    set.curves.push_back(c);
    Preparation how;
    how.normalize = true;
    how.l_min = 2;
    const Prepared prep = prepare_curves(set, how);
    REQUIRE(prep.fit.curves.size() == 1);
    const auto& pts = prep.fit.curves[0].points;
    REQUIRE(pts.size() == 3);
    CHECK(pts[0].L == 2);
    CHECK(pts[0].y == Approx(0.25));   // 1 / 4: still the mesh value's scale
    CHECK(pts[2].y == Approx(0.0625));
    how.l_min = 0;
    CHECK(prepare_curves(set, how).fit.curves[0].points.size() == 5);
}

TEST_CASE("a mesh value known only loosely is an offset the quality absorbs", "[scaling][collapse]")
{
    // Scaling a normalised curve's other points by a constant is what an error in its
    // mesh value does. With a huge mesh error the offset is free and S does not change;
    // with the mesh value's own error it costs at most the offset's penalty c delta^2 / s^2.
    // H straight in log-log and the curves marked as normalised without dividing them, so
    // that they collapse exactly (S = 0 with no offset).
    auto f = family(0.5, 1.5, 0.05, [](double x) { return std::pow(x, 0.7); });
    CurveSet set = make_family(f);
    for (auto& c : set.curves) c.norm_err = 0.01;
    const CollapseParams truth{0.5, 1.5, 0.05};
    const Quality q0 = CollapseProblem(set, {}).quality(truth);
    REQUIRE(q0.ok);
    REQUIRE(q0.S < 1e-12);
    CurveSet shifted = set;
    const double delta = 0.05; // five of the mesh value's errors
    for (auto& p : shifted.curves[2].points)
        if (!p.mesh) p.y *= std::exp(delta), p.yerr *= std::exp(delta);
    const Quality q1 = CollapseProblem(shifted, {}).quality(truth);
    REQUIRE(q1.npoints == q0.npoints);
    const double N = static_cast<double>(q0.npoints), cost = N * (q1.S - q0.S);
    INFO("N S rises by " << cost);
    CHECK(cost > 0);
    CHECK(cost <= 2 * delta * delta / (0.01 * 0.01) + 1e-6);
    CurveSet loose = set, loose_shifted = shifted;
    loose.curves[2].norm_err = loose_shifted.curves[2].norm_err = 1e3;
    const Quality a = CollapseProblem(loose, {}).quality(truth), b = CollapseProblem(loose_shifted, {}).quality(truth);
    CHECK(b.S == Approx(a.S).margin(1e-9));
}

TEST_CASE("with ec fitted and 10 % noise on mesh-normalised curves ec is not pulled to the data",
          "[scaling][collapse][.][slow]")
{
    // make bench-coverage's worst row before the offsets: the mean pull of ec was -3.8
    // (a noisy mesh value absorbed by sliding the last curve, ec towards eps1 = 0.04).
    SyntheticFamily f;
    f.rho = 0.6, f.nu = 1.2, f.ec = 0.05, f.levels = 11, f.L0 = 1, f.rel_err = 0.1;
    f.eps1 = {0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04};
    f.H = [](double x) { return std::pow(1 + (x / 8) * (x / 8), 0.3); };
    double pull = 0;
    const int seeds = 20;
    for (int seed = 1; seed <= seeds; ++seed) {
        gran::Random noise(500 + seed);
        CurveSet set = make_family(f, &noise);
        normalize_by_mesh(set);
        CollapseProblem problem(set, {});
        FitSettings s;
        s.fit_ec = true;
        FitResult r = fit_collapse(problem, s);
        pull += (r.p.ec - f.ec) / r.err.ec / seeds;
    }
    CHECK(std::abs(pull) < 1); // 20 unbiased pulls of unit spread average within +-0.25
}

TEST_CASE("a profile that flattens beyond one sigma widens the error to the two-sigma reach",
          "[scaling][collapse]")
{
    // make bench-coverage's 10 % homoscedastic row with ec fitted, seed 4: ec lands just
    // above the largest eps1 (0.04), where the (nu, ec) valley bends; the profile rises
    // fast to one sigma, then stays on a shelf that reaches the true ec = 0.05 (where it has
    // risen by 1.2 sigma^2 only). The half width of the one-sigma interval gave
    // ec 0.0432 +- 0.0014, the truth 5 errors away.
    SyntheticFamily f;
    f.rho = 0.6, f.nu = 1.2, f.ec = 0.05, f.levels = 11, f.L0 = 1, f.ratio = 2, f.rel_err = 0.1;
    f.eps1 = {0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04};
    f.H = [](double x) { return std::pow(1 + (x / 8) * (x / 8), 0.3); };
    gran::Random noise(4 * 7919 + 100 + 1000000); // bench/coverage.cpp's seed
    Preparation how;
    how.normalize = true;
    const Prepared prep = prepare_curves(make_family(f, &noise), how);
    CollapseProblem problem(prep.fit, {});
    FitSettings s;
    s.fit_ec = true;
    s.ec = f.ec;
    const FitResult r = fit_collapse(problem, s);
    REQUIRE_FALSE(r.hessian);
    INFO("ec " << r.p.ec << " +- " << r.err.ec << ", one-sigma interval [" << r.interval_lo[0].ec << ", "
               << r.interval_hi[0].ec << "], two-sigma [" << r.interval_lo[1].ec << ", " << r.interval_hi[1].ec << "]");
    CHECK(r.p.ec < 0.045); // the case still is the lopsided one
    CHECK(r.interval_lo[1].ec <= r.interval_lo[0].ec);
    CHECK(r.interval_lo[0].ec <= r.p.ec);
    CHECK(r.interval_hi[0].ec >= r.p.ec);
    CHECK(r.interval_hi[1].ec >= r.interval_hi[0].ec);
    CHECK(r.interval_hi[1].ec - r.p.ec > 2 * (r.interval_hi[0].ec - r.p.ec)); // the shelf
    CHECK(r.err.ec >= (r.interval_hi[0].ec - r.interval_lo[0].ec) / 2);
    CHECK(f.ec <= r.interval_hi[1].ec);                // the truth inside the two-sigma interval
    CHECK(std::abs(r.p.ec - f.ec) <= 2 * r.err.ec); // and within two errors
}

TEST_CASE("the profiles of --profile: a block per fitted parameter, zero at the optimum, rising away from it",
          "[scaling][collapse][profile]")
{
    SyntheticFamily f = family(0.5, 1.5, 0.05, shapes(0.5)[0].H);
    f.rel_err = 0.03;
    gran::Random noise(7);
    CollapseProblem problem(make_family(f, &noise), {});
    FitSettings s;
    s.ec = 0.05;
    const FitResult fit = fit_collapse(problem, s);
    std::ostringstream text;
    write_profiles(text, problem, s, fit);
    std::istringstream in(text.str());
    std::string line;
    REQUIRE(std::getline(in, line));
    CHECK(line.rfind("# quality_min ", 0) == 0);
    const double unit = 2 * fit.birge * fit.birge;
    CHECK(line.find(" unit " + gran::cli::format_number(unit)) != std::string::npos);
    // Blocks: "# profile NAME", the header, rows "value quality chi2 rho nu ec".
    struct Row { double value, S, chi2, p[3]; };
    std::vector<std::string> names;
    std::vector<std::vector<Row>> blocks;
    int blank = 0;
    while (std::getline(in, line)) {
        if (line.empty()) { ++blank; continue; }
        if (line.rfind("# profile ", 0) == 0) {
            names.push_back(line.substr(10));
            blocks.emplace_back();
            continue;
        }
        if (line[0] == '#') { CHECK(line == "# value quality chi2 rho nu ec"); continue; }
        Row r{};
        std::istringstream row(line);
        row >> r.value >> r.S >> r.chi2 >> r.p[0] >> r.p[1] >> r.p[2];
        REQUIRE(row);
        REQUIRE_FALSE(blocks.empty());
        blocks.back().push_back(r);
    }
    CHECK(names == std::vector<std::string>{"rho", "nu"}); // ec is fixed: no block
    CHECK(blank == 2);                                     // the blocks apart by two blank lines
    const double best[2] = {fit.p.rho, fit.p.nu}, err[2] = {fit.err.rho, fit.err.nu};
    const double lo[2] = {s.rho_min, s.nu_min}, hi[2] = {s.rho_max, s.nu_max};
    for (int d = 0; d < 2; ++d) {
        INFO(names[d] << " " << best[d] << " +- " << err[d]);
        const auto& b = blocks[d];
        REQUIRE(b.size() > 100); // the grid over the box and the points in the valley
        const Row* min_row = &b.front();
        for (std::size_t i = 0; i < b.size(); ++i) {
            if (i > 0) CHECK(b[i].value > b[i - 1].value);        // sorted by value
            CHECK(b[i].value >= lo[d]);
            CHECK(b[i].value <= hi[d]);
            CHECK(b[i].p[d] == Approx(b[i].value).epsilon(1e-12)); // the profiled parameter held at the value
            CHECK(b[i].p[2] == s.ec);
            CHECK(b[i].chi2 >= 0);
            CHECK(b[i].chi2 == Approx(std::max(fit.q.weight * (b[i].S - fit.q.S) / unit, 0.0)).margin(1e-9));
            if (b[i].chi2 < min_row->chi2) min_row = &b[i];
        }
        // The profile's minimum is the fit's, and three errors away it has risen well past one sigma.
        CHECK(min_row->chi2 < 0.1);
        CHECK(std::abs(min_row->value - best[d]) < err[d]);
        for (double side : {-1.0, 1.0}) {
            const Row* far = nullptr;
            for (const auto& r : b)
                if (!far || std::abs(r.value - (best[d] + side * 3 * err[d])) < std::abs(far->value - (best[d] + side * 3 * err[d])))
                    far = &r;
            CHECK(far->chi2 > 2);
        }
    }
}
