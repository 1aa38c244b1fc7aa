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
    double plateau_err = 0;            ///< its standard error (scaled like rho_err)
    double chi2 = 0;
    std::size_t ndf = 0;               ///< points - 3
    /// Onset of the plateau (see plateau_onset): the L where the curve first comes within
    /// a factor 1 + onset_fraction of the fitted plateau; onset_found = false when the
    /// curve never comes that close (Lonset is then 0).
    double Lonset = 0, Lonset_err = 0;
    bool onset_found = false;
    bool onset_below = false;          ///< the whole curve is within the band: Lonset is its first L (an upper bound)
};

/// Default fraction of the plateau onset (gran-crossover --onset-fraction).
inline constexpr double default_onset_fraction = 0.1;

/// The plateau onset of a curve (points sorted by L) against a plateau P: going up in L,
/// the first point with y <= (1 + fraction) P; the onset is where the straight line in
/// (ln L, ln y) from the point before it crosses (1 + fraction) P. (The first entry, not
/// the last: a noisy plateau whose points scatter by more than the fraction would
/// otherwise push the onset to the end of the data.)
/// Lonset_err: half the distance between the onsets of the curve shifted up and down by
/// its standard errors (ln y ± yerr/y), P moved by its error the other way. The curve
/// never above the band: onset_below, Lonset = the first L. No point inside it: not
/// found. fraction > 0.
struct Onset {
    double L = 0, err = 0;
    bool found = false, below = false;
};
Onset plateau_onset(const Curve& curve, double plateau, double plateau_err, double fraction);

/// Fit ln y = ln A + rho max(ln L* - ln L, 0) with weights (y / yerr)^2, L* searched
/// between the second and the second-to-last L (so both regimes have data).
/// Uncertainty of L*: the interval where chi2 rises by max(1, chi2_min/ndf) above its
/// minimum (profile over L*; the scale factor inflates errors of a poor fit);
/// Lstar_err is half its width. Throws Failure (naming eps1) with fewer than 4 points,
/// or when the best L* is at an end of the range (no crossover inside the data).
Crossover fit_crossover(const Curve& curve, double onset_fraction = default_onset_fraction);

/// The same fit, with "no crossover inside the data" as an answer (nullopt) instead of
/// an error; every other failure (too few points, no range) still throws Failure.
/// end (when given) is set to "smallest" or "largest": where the best break lay.
std::optional<Crossover> try_fit_crossover(const Curve& curve, std::string* end = nullptr,
                                           double onset_fraction = default_onset_fraction);

/// A power law over a range of scales: ln y = ln A − rho ln L, weighted least squares
/// with weights (y / yerr)², over the points with l_min <= L <= l_max (and not level 0
/// unless keep_whole_cell: the whole-cell row is the cell's own strain, not a scale of
/// the field). rho_err is the least-squares error times sqrt(max(1, chi2/ndf)).
struct PowerLaw {
    double rho = 0, rho_err = 0, A = 0, A_err = 0;
    double L_min = 0, L_max = 0;   ///< the range of the points used
    double chi2 = 0;
    std::size_t npoints = 0, ndf = 0;
};
struct PowerLawRange {
    double l_min = 0, l_max = 1e300;
    bool keep_whole_cell = false;
};
/// The points of curve a power-law fit over range uses (has_level: the points carry the
/// table's level, so the whole-cell row can be recognised).
std::vector<Point> power_law_points(const Curve& curve, const PowerLawRange& range, bool has_level = true);
/// Throws Failure (naming eps1) with fewer than 3 points in range or a zero error.
PowerLaw fit_power_law(const Curve& curve, const PowerLawRange& range, bool has_level = true);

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
    /// The same mean over the saturated curves' plateau onsets (those that have one);
    /// with nothing saturated, the largest onset (a lower bound). Absent without onsets.
    std::optional<double> Lsat_onset, Lsat_onset_err;
    std::optional<double> saturated_from;
    std::size_t saturated = 0;   ///< number of saturated curves
};
/// Rows in any order (sorted by eps1 inside; the rows' saturated flags are set).
/// Throws Failure when no row has a crossover.
Saturation find_saturation(std::vector<CrossoverRow>& rows, std::size_t min_fit = 3);

/// "# param value err" rows Lsat, Lsat_onset (when there are onsets), max_eps, saturated_from (absent when nothing
/// saturates: a "# saturated none" line instead) and nsaturated.
void write_saturation(std::ostream& out, const Saturation& s);

} // namespace gran::scaling
