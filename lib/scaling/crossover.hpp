// Crossover length of one curve: a broken power law in log space, a small-scale
// power law y ~ L^-rho meeting a plateau at L*, fitted by weighted least squares.
#pragma once
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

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

/// The same fit, with "no crossover inside the data" as an answer (nullopt) instead of
/// an error; every other failure (too few points, no range) still throws Failure.
/// end (when given) is set to "smallest" or "largest": where the best break lay.
std::optional<Crossover> try_fit_crossover(const Curve& curve, std::string* end = nullptr);

/// One curve's row of the crossover table: a fit, or found = false.
struct CrossoverRow {
    double eps1 = 0;
    bool found = false;
    Crossover fit;           ///< meaningful when found
    bool saturated = false;  ///< set by find_saturation
};

/// Saturation of L* along the strains. L* grows as eps1 approaches the critical strain
/// until it stops growing: going up in eps1, the first curve whose L* lies within the
/// combined error sqrt(err_k^2 + err_max^2) of the largest L* (or, past the largest, has
/// no crossover at all) starts the saturated regime; at least min_fit curves are always
/// left unsaturated. Lsat is the error-weighted mean L* of the saturated curves that have
/// one, its error the larger of the weighted mean's (1/sqrt(sum w)) and the standard
/// error of their scatter. With nothing saturated, Lsat is the largest L* (a lower bound)
/// and saturated_from is empty. max_eps is midway between the last growing curve and the
/// first saturated one (for gran-collapse --max-eps), or above every curve.
struct Saturation {
    double Lsat = 0, Lsat_err = 0, max_eps = 0;
    std::optional<double> saturated_from;
    std::size_t saturated = 0;   ///< number of saturated curves
};
/// Rows in any order (sorted by eps1 inside; the rows' saturated flags are set).
/// Throws Failure when no row has a crossover.
Saturation find_saturation(std::vector<CrossoverRow>& rows, std::size_t min_fit = 3);

/// "# param value err" rows Lsat, max_eps, saturated_from (absent when nothing
/// saturates: a "# saturated none" line instead) and nsaturated.
void write_saturation(std::ostream& out, const Saturation& s);

} // namespace gran::scaling
