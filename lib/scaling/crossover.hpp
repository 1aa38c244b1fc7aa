// Crossover length of one curve: a broken power law in log space, a small-scale
// power law y ~ L^-rho meeting a plateau at L*, fitted by weighted least squares.
#pragma once
#include <cstddef>
#include <string>

#include "scaling/curves.hpp"

namespace gran::scaling {

struct Crossover {
    double eps1 = 0;
    double Lstar = 0, Lstar_err = 0;   ///< crossover length and its uncertainty (half width)
    double rho = 0, rho_err = 0;       ///< small-scale exponent: y ~ L^-rho below L*
    double plateau = 0;                ///< y above L*
    double chi2 = 0;
    std::size_t ndf = 0;               ///< points - 3
};

/// Fit ln y = ln A + rho max(ln L* - ln L, 0) with weights (y / yerr)^2, L* searched
/// between the second and the second-to-last L (so both regimes have data).
/// Uncertainty of L*: the interval where chi2 rises by max(1, chi2_min/ndf) above its
/// minimum (profile over L*; the scale factor inflates errors of a poor fit);
/// Lstar_err is half its width. Throws Failure (naming eps1) with fewer than 4 points,
/// or when the best L* is at an end of the range (no crossover inside the data).
Crossover fit_crossover(const Curve& curve);

} // namespace gran::scaling
