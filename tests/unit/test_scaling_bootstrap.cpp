// Tests of the bootstrap over samples (scaling/bootstrap).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"
#include "scaling/bootstrap.hpp"
#include "scaling/ensemble.hpp"
#include "scaling/synthetic.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

/// A planted family (rho 0.5, nu 1.2, ec 0.05, the bump master curve) measured on n
/// samples, each value with log-normal scatter sigma: the per-sample long table.
io::Table planted_samples(int n, double sigma, Random& random)
{
    SyntheticFamily f;
    f.rho = 0.5;
    f.nu = 1.2;
    f.ec = 0.05;
    f.eps1 = {0.01, 0.02, 0.0275, 0.035, 0.04};
    f.L0 = 0.05;
    f.levels = 12;
    f.H = [](double x) { return 1 + 0.8 * std::exp(-0.5 * std::log(x) * std::log(x)); };
    const CurveSet truth = make_family(f);
    std::string text = "# sample eps1 level W L y\n";
    for (int s = 1; s <= n; ++s)
        for (const auto& c : truth.curves)
            for (const auto& p : c.points)
                text += std::to_string(s) + " " + io::to_text(c.eps1) + " " + io::to_text(p.level) + " " +
                        (p.mesh ? "0 " : "1 ") + io::to_text(p.L) + " " +
                        io::to_text(p.y * std::exp(sigma * normal(random))) + "\n";
    return io::parse_table(text, "samples");
}

} // namespace

TEST_CASE("the means of all samples are the ensemble means of gran-mean", "[scaling][bootstrap]")
{
    Random random(1);
    io::Table t = planted_samples(5, 0.1, random);
    SampleTable s = read_samples(t, "y");
    REQUIRE(s.sample_ids.size() == 5);
    CurveSet all = curves_from_samples(s, s.sample_ids);
    REQUIRE(all.size() == 5);
    // The same numbers through ensemble_mean, one table per sample at the first strain.
    std::vector<io::Table> tables;
    for (int id = 1; id <= 5; ++id) {
        std::string text = "# level L y\n";
        for (std::size_t r = 0; r < t.rows(); ++r)
            if (t.at(r, 0) == id && t.at(r, 1) == 0.01)
                text += io::to_text(t.at(r, 2)) + " " + io::to_text(t.at(r, 4)) + " " + io::to_text(t.at(r, 5)) + "\n";
        tables.push_back(io::parse_table(text, "s"));
    }
    EnsembleMean m = ensemble_mean(tables);
    const Curve& c = all.curves[0];
    REQUIRE(c.points.size() == m.level.size());
    for (std::size_t k = 0; k < c.points.size(); ++k) {
        // Curve points go by L, mean levels by level: level 11 - k holds the k-th smallest L.
        const std::size_t j = m.level.size() - 1 - k;
        CHECK(c.points[k].y == Approx(m.mean[0][j]).epsilon(1e-14));
        CHECK(c.points[k].yerr == Approx(m.err[0][j]).epsilon(1e-12));
    }
    CHECK(c.points[0].mesh);
    CHECK_NOTHROW(check_samples_match(s, all));
    // Drawing sample 1 twice and 2 once weights sample 1 twice.
    CurveSet drawn = curves_from_samples(s, {1, 1, 2});
    const double y1 = t.at(0, 5), y2 = t.at(static_cast<std::size_t>(t.rows() / 5), 5);
    CHECK(drawn.curves[0].points.front().y == Approx((2 * y1 + y2) / 3));
}

TEST_CASE("samples that do not reproduce the long table are rejected", "[scaling][bootstrap]")
{
    Random random(2);
    SampleTable s = read_samples(planted_samples(4, 0.1, random), "y");
    CurveSet some = curves_from_samples(s, {1, 2, 3});
    CHECK_THROWS_AS(check_samples_match(s, some), InputError);
    CHECK_THROWS_AS(read_samples(io::parse_table("# sample eps1 level L y\n1 0.1 0 1 1\n1 0.1 0 1 2\n", "t"), "y"),
                    InputError);
}

TEST_CASE("bootstrap errors match the scatter of estimates over independent ensembles", "[scaling][bootstrap]")
{
    // 12 ensembles of 10 samples each: the standard deviation of their rho and nu
    // estimates against the mean bootstrap error (30 replicates each). A factor of 2
    // either way allows for the scatter of a 12-value standard deviation (about 20 %)
    // and of 30-replicate errors.
    Random random(7);
    std::vector<double> rho, nu, err_rho, err_nu;
    FitSettings settings;
    settings.ec = 0.05;
    settings.grid_rho = settings.grid_nu = 21;
    Preparation how;
    for (int e = 0; e < 12; ++e) {
        SampleTable s = read_samples(planted_samples(10, 0.1, random), "y");
        Prepared prep = prepare_curves(curves_from_samples(s, s.sample_ids), how);
        CollapseProblem problem(prep.fit, {});
        FitResult fit = fit_collapse(problem, settings);
        BootstrapResult b = bootstrap_collapse(s, how, {}, settings, fit.p, 30, 100 + e);
        CHECK(b.replicates == 30);
        rho.push_back(fit.p.rho);
        nu.push_back(fit.p.nu);
        err_rho.push_back(b.err.rho);
        err_nu.push_back(b.err.nu);
    }
    auto sd = [](const std::vector<double>& v) {
        double m = 0, ss = 0;
        for (double x : v) m += x;
        m /= v.size();
        for (double x : v) ss += (x - m) * (x - m);
        return std::sqrt(ss / (v.size() - 1));
    };
    auto mean = [](const std::vector<double>& v) {
        double m = 0;
        for (double x : v) m += x;
        return m / v.size();
    };
    INFO("rho: scatter " << sd(rho) << ", bootstrap " << mean(err_rho) << "; nu: scatter " << sd(nu)
                         << ", bootstrap " << mean(err_nu));
    CHECK(mean(err_rho) > 0.5 * sd(rho));
    CHECK(mean(err_rho) < 2 * sd(rho));
    CHECK(mean(err_nu) > 0.5 * sd(nu));
    CHECK(mean(err_nu) < 2 * sd(nu));
    CHECK(std::abs(mean(rho) - 0.5) < 3 * sd(rho));
    CHECK(std::abs(mean(nu) - 1.2) < 3 * sd(nu));
}
