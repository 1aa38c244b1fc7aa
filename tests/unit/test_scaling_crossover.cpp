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
