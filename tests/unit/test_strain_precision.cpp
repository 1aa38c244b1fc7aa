// Tests of lib/strain/precision: the digits a coordinate carries, the rounding they
// imply, and the warning's threshold.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "core/random.hpp"
#include "strain/precision.hpp"

using namespace gran;

TEST_CASE("significant digits are the fewest that print a double back exactly", "[strain][precision]")
{
    REQUIRE(strain::significant_digits(0.0) == 0);
    REQUIRE(strain::significant_digits(2.5) == 2);
    REQUIRE(strain::significant_digits(0.1) == 1);
    REQUIRE(strain::significant_digits(23.9739) == 6);
    REQUIRE(strain::significant_digits(-1.0e-7) == 1);
    REQUIRE(strain::significant_digits(1.0 / 3) >= 16);
    REQUIRE(strain::significant_digits(0.1 + 0.2) == 17);
}

TEST_CASE("coordinates printed with %g carry the rounding of six digits", "[strain][precision]")
{
    // Uniform positions in [10, 60): six digits leave a step of 1e-4, RMS 1e-4 / sqrt(12).
    Random rng(5);
    std::vector<double> x(4000), y(4000), xf(4000), yf(4000);
    char buf[64];
    for (std::size_t i = 0; i < x.size(); ++i) {
        xf[i] = rng.uniform(10, 60);
        yf[i] = rng.uniform(10, 60);
        std::snprintf(buf, sizeof buf, "%g", xf[i]);
        x[i] = std::strtod(buf, nullptr);
        std::snprintf(buf, sizeof buf, "%g", yf[i]);
        y[i] = std::strtod(buf, nullptr);
    }
    auto r = strain::coordinate_rounding(x, y);
    REQUIRE(r.digits == 6);
    REQUIRE(r.rms == Approx(1e-4 / std::sqrt(12.0)).epsilon(1e-9));
    // Full precision: no rounding, even with a few short exact values among them.
    xf[0] = 0;
    xf[1] = 12.5;
    auto full = strain::coordinate_rounding(xf, yf);
    REQUIRE(full.digits >= 15);
    REQUIRE(full.rms == 0);
}

TEST_CASE("the precision warning compares the rounding with the non-affine displacements", "[strain][precision]")
{
    strain::DisplacementField d;
    d.box = d.box2 = {0, 10, 0, 10};
    d.resize(4);
    for (std::size_t i = 0; i < 4; ++i) {
        d.id[i] = static_cast<std::int64_t>(i);
        d.x[i] = 1.0 + 2.0 * static_cast<double>(i);
        d.y[i] = 3.0;
        d.u[i] = (i % 2 ? 1 : -1) * 1e-3; // non-affine RMS (one component) 1e-3 / sqrt(2)
        d.v[i] = 0;
    }
    strain::Rounding small{1e-6, 8}, large{1e-4, 5};
    auto quiet = strain::estimate_precision(d, small, small);
    REQUIRE(quiet.fluct_rms == Approx(1e-3 / std::sqrt(2.0)));
    REQUIRE(quiet.sigma_u == Approx(std::sqrt(2.0) * 1e-6));
    REQUIRE(strain::precision_warning(quiet).empty());
    auto loud = strain::estimate_precision(d, large, large);
    const auto w = strain::precision_warning(loud);
    REQUIRE(w.find("about 5 significant digits") != std::string::npos);
    REQUIRE(w.find("20 % of the non-affine displacement") != std::string::npos);
    // Exact inputs never warn.
    REQUIRE(strain::precision_warning(strain::estimate_precision(d, {}, {})).empty());
}
