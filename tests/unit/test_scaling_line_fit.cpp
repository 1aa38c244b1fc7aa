// Tests of the weighted straight-line fit (scaling/line_fit) shared by the power-law and
// crossover fits: hand-computed fits, an exact line, weights as repeated points, and the
// degenerate case.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "scaling/line_fit.hpp"

using namespace gran::scaling;

TEST_CASE("the weighted line fit of three points matches the closed form by hand", "[scaling][line-fit]")
{
    // x = 0 1 2, y = 1 2 4, unit weights: x̄ = 1, ȳ = 7/3, Sxx = 2, Sxy = 3, so b = 3/2 and
    // a = ȳ − b x̄ = 5/6; D = W Wxx − Wx² = 3·5 − 9 = 6, var_b = W / D = 1/2, var_a = Wxx / D
    // = 5/6; the residuals 1/6, −1/3, 1/6 give chi2 = 1/6.
    const std::vector<double> x{0, 1, 2}, y{1, 2, 4}, w{1, 1, 1};
    const LineFit f = fit_line(x, y, w);
    REQUIRE(f.ok);
    CHECK(f.b == Approx(1.5).epsilon(1e-14));
    CHECK(f.a == Approx(5.0 / 6).epsilon(1e-14));
    CHECK(f.var_b == Approx(0.5).epsilon(1e-14));
    CHECK(f.var_a == Approx(5.0 / 6).epsilon(1e-14));
    CHECK(f.chi2 == Approx(1.0 / 6).epsilon(1e-14));
}

TEST_CASE("points on a line give that line with chi2 zero, whatever the weights", "[scaling][line-fit]")
{
    std::vector<double> x, y, w;
    for (int k = 0; k < 12; ++k) {
        x.push_back(std::log(1.0 + 3 * k));   // uneven spacing, as ln L
        y.push_back(2.5 - 0.55 * x.back());
        w.push_back(1 + 0.3 * k * k);          // very unequal weights
    }
    const LineFit f = fit_line(x, y, w);
    REQUIRE(f.ok);
    CHECK(f.b == Approx(-0.55).epsilon(1e-12));
    CHECK(f.a == Approx(2.5).epsilon(1e-12));
    CHECK(f.chi2 < 1e-24); // rounding only: residuals of order 1e-15, weights of order 30
}

TEST_CASE("a weight of 2 is the same point given twice; scaling every weight scales only the variances",
          "[scaling][line-fit]")
{
    const std::vector<double> x{0.1, 0.7, 1.3, 2.2}, y{3.0, 2.1, 1.9, 0.4};
    const LineFit twice = fit_line(std::vector<double>{0.1, 0.1, 0.7, 1.3, 2.2},
                                   std::vector<double>{3.0, 3.0, 2.1, 1.9, 0.4}, std::vector<double>(5, 1.0));
    const LineFit weighted = fit_line(x, y, std::vector<double>{2, 1, 1, 1});
    CHECK(weighted.a == Approx(twice.a).epsilon(1e-13));
    CHECK(weighted.b == Approx(twice.b).epsilon(1e-13));
    CHECK(weighted.var_a == Approx(twice.var_a).epsilon(1e-13));
    CHECK(weighted.var_b == Approx(twice.var_b).epsilon(1e-13));
    CHECK(weighted.chi2 == Approx(twice.chi2).epsilon(1e-13));
    // Weights times 4 (errors halved): the same line, variances / 4, chi2 × 4.
    const LineFit quad = fit_line(x, y, std::vector<double>{8, 4, 4, 4});
    CHECK(quad.a == Approx(weighted.a).epsilon(1e-13));
    CHECK(quad.b == Approx(weighted.b).epsilon(1e-13));
    CHECK(quad.var_b == Approx(weighted.var_b / 4).epsilon(1e-13));
    CHECK(quad.var_a == Approx(weighted.var_a / 4).epsilon(1e-13));
    CHECK(quad.chi2 == Approx(weighted.chi2 * 4).epsilon(1e-13));
}

TEST_CASE("x that span no range give no line: the weighted mean, infinite chi2", "[scaling][line-fit]")
{
    const LineFit f = fit_line(std::vector<double>{0.5, 0.5, 0.5}, std::vector<double>{1, 2, 6},
                               std::vector<double>{1, 1, 2});
    CHECK_FALSE(f.ok);
    CHECK(f.a == Approx((1 + 2 + 12) / 4.0).epsilon(1e-14));
    CHECK(f.b == 0);
    CHECK(std::isinf(f.chi2));
}
