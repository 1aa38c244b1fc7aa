// Planted families of curves for tests and demonstrations: y(L, eps1) = L^-rho H(L Delta^nu),
// Delta = (ec - eps1)/ec, on scales L0 r^k, optionally with log-normal noise.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "core/random.hpp"
#include "scaling/curves.hpp"

namespace gran::scaling {

struct SyntheticFamily {
    double rho = 0.5, nu = 1.5, ec = 0.05;
    std::vector<double> eps1{0.01, 0.02, 0.03, 0.035, 0.04};
    double L0 = 1, ratio = 2;
    int levels = 10;
    /// When not empty, the scales of every curve instead of L0 ratio^k (levels ignored);
    /// the first is the mesh row.
    std::vector<double> scales;
    std::function<double(double)> H = [](double x) { return 1 + x; };
    double rel_err = 0.02;   ///< standard error of ln y given to every point
    /// Heteroscedastic errors: when set, the standard error of ln y at scale index k
    /// (k = 0 the mesh row) is rel_err * err_factor(k).
    std::function<double(int)> err_factor;
};

/// A standard normal deviate (Box–Muller on Random's uniform, platform independent).
double normal(Random& random);

/// The planted curves; with noise, ln y is drawn from N(ln y_true, rel_err^2) and the
/// error given is rel_err * y (so ln y has standard error rel_err; times err_factor(k)
/// when set). The first point of
/// each curve is its mesh row.
CurveSet make_family(const SyntheticFamily& f, Random* noise = nullptr);

/// The project's grid (issue 25): eight stages Delta = 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05
/// below ec, scales L = 66.7 / 2^k (k = 0 ... 8) and a mesh row at L = 0.2, H(x) = 1 + x^rho
/// (a power law L^-rho meeting a plateau at L* = Delta^-nu), errors rel_err.
SyntheticFamily project_family(double rho, double nu, double ec, double rel_err);

} // namespace gran::scaling
