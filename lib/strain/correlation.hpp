// Spatial autocorrelation C(r) of a triangle field's fluctuation (periodic), radially
// binned, and its correlation length: where C first falls to 1/e.
#pragma once
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "strain/gradient.hpp"

namespace gran::strain {

/// Which field is correlated: the divergence δεv (a scalar), or the shear as the
/// deviatoric tensor (s1, s2) = (dudx − dvdy, dudy + dvdx), C = <s1 s1' + s2 s2'> / <s1² + s2²>
/// (rotation invariant; the modulus δγ is not zero-mean).
enum class CorrField { div, shear };
/// "div" or "shear"; throws UsageError naming --field.
CorrField parse_corr_field(const std::string& name);

/// The default map level: the deepest k <= 10 with 4^k <= 4 × triangles (cells about
/// half a triangle across, so a cell holds at most a triangle or two).
int default_correlation_level(std::size_t triangles);

/// Σ_c g_c g_{c+d} for every lag d of a periodic side × side grid (x fastest), by FFT
/// (Eigen's): the same as the direct double sum, in O(n log n). side a power of 2.
std::vector<double> periodic_autocorrelation(const std::vector<double>& grid, std::size_t side);

/// C on the lag grid of level k: the triangles are put in the 2^k × 2^k cells of
/// coarse.hpp (by centroid, periodic), S_c = Σ a f (f the field of each triangle, after
/// subtracting the area-weighted mean when subtract_mean) and A_c = Σ a per cell; then
/// C(d) = Σ_c S_c S_{c+d} / Σ_c A_c A_{c+d}, divided by its value at d = 0 (so C(0) = 1),
/// and weight(d) = Σ_c A_c A_{c+d} (zero where no two cells d apart hold triangles).
struct LagCorrelation {
    int level = 0;
    std::size_t side = 1;
    double wx = 0, wy = 0;           ///< cell size
    double lx = 0, ly = 0;           ///< the periodic cell
    std::vector<double> C, weight;   ///< side × side, lag (dx, dy) at dy * side + dx
};
LagCorrelation lag_correlation(const TriangleField& f, CorrField field, int level, bool subtract_mean = true);

/// Radial average of C over lags of minimum-image length r (periodic), bins of width
/// bin centred on 0, bin, 2 bin, ... up to r_max: per bin the weight-weighted mean of C and
/// of r over its lags (bin 0 holds the zero lag only, C = 1, when bin <= the cell size).
struct RadialCorrelation {
    double bin = 0;
    std::vector<std::size_t> index;  ///< bin number b (r about b × bin)
    std::vector<double> r, C;        ///< mean lag length and C of each non-empty bin
    std::vector<std::size_t> lags;   ///< lag vectors in the bin
};
RadialCorrelation radial_average(const LagCorrelation& c, double bin, double r_max);

/// Where C first falls to threshold (1/e): the linear interpolation between the last
/// bin above it and the first at or below it. nullopt when it never does.
std::optional<double> correlation_length(const std::vector<double>& r, const std::vector<double>& C,
                                         double threshold);

/// The ensemble: per sample (triangle tables), the radial correlation on common bins
/// (the level and bin of the first unless given; r_max the smallest half side), the mean
/// and standard error per bin over the samples (bins present in every sample), xi from the
/// mean curve, and each sample's xi.
struct CorrelationOptions {
    CorrField field = CorrField::div;
    std::optional<int> level;
    std::optional<double> bin;
    bool subtract_mean = true;
    double length_unit = 1;          ///< lengths written divided by this
};
struct EnsembleCorrelation {
    int level = 0;
    double bin = 0, cell = 0, r_max = 0;   ///< in the length unit
    std::vector<double> r, C, C_err;
    std::vector<std::size_t> lags;
    std::size_t n = 0;
    std::optional<double> xi;              ///< from the mean curve; nullopt: C stays above 1/e up to r_max
    double xi_err = 0;                     ///< standard error of the samples' xi (those that have one)
    std::size_t n_xi = 0;                  ///< samples with a xi
};
EnsembleCorrelation ensemble_correlation(const std::vector<TriangleField>& samples, const CorrelationOptions& o);

using CorrTag = std::pair<std::string, double>;
/// `r C C_err lags n TAG...` with `# xi VALUE ERR` (or `# xi lower-bound R_MAX`), `# bin`,
/// `# cellsize`, `# level`.
void write_correlation(std::ostream& out, const EnsembleCorrelation& e, const std::vector<CorrTag>& tags);
/// One row `xi xi_err found bin cell level n n_xi TAG...` (found 0: C never fell to 1/e,
/// xi = r_max, a lower bound), for joining the stages with cat.
void write_correlation_summary(std::ostream& out, const EnsembleCorrelation& e, const std::vector<CorrTag>& tags);

} // namespace gran::strain
