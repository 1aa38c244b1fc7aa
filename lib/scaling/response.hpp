// The macroscopic response of an ensemble: gran-biaxial curve tables averaged over
// samples on a common eps1 grid, and the stages measured on the mean curve (eps_cv,
// the maximum of epsv; eps_peak, the maximum of tau) with errors over samples.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/table.hpp"

namespace gran::scaling {

/// One sample's curve: eps1, epsv and tau (columns looked up by name).
struct ResponseCurve {
    std::string source;
    std::vector<double> eps1, epsv, tau;
};

/// Read a curve table (columns eps1, epsv, tau; others ignored), its rows sorted by eps1
/// (then epsv, tau), so the result does not depend on their order. Throws InputError.
ResponseCurve read_response(const io::Table& t);

/// The samples on one eps1 grid: rows binned by round(eps1 / bin) (the first row of a
/// bin counts), only the bins present in every sample kept, in ascending eps1.
struct ResponseEnsemble {
    double bin = 0;
    std::vector<double> eps1;                     ///< per bin: the mean eps1 of the samples
    std::vector<std::vector<double>> epsv, tau;   ///< [sample][bin]
    std::size_t samples() const { return epsv.size(); }
};

/// Bin the curves. bin <= 0: the median eps1 step of the first curve. Throws
/// InputError (naming the curve) for an empty curve, Failure for fewer than 3 common bins.
ResponseEnsemble bin_responses(const std::vector<ResponseCurve>& curves, double bin);

/// The mean curve over the samples listed (with repetitions) and the standard error
/// of the mean over them (0 with one sample).
struct MeanResponse {
    std::vector<double> eps1, epsv, epsv_err, tau, tau_err;
    std::size_t n = 0;
};
MeanResponse mean_response(const ResponseEnsemble& e, const std::vector<std::size_t>& drawn);
/// Over every sample once.
MeanResponse mean_response(const ResponseEnsemble& e);

/// The maximum of y after a running mean of half width h bins (the window shrinks at
/// the ends): the index of the largest smoothed value (ties go to the first), and eps1
/// and the value at the vertex of the parabola through it and its two neighbours (at
/// most half a bin away; at the ends of the grid, the grid point itself).
struct Maximum {
    std::size_t index = 0;
    double eps1 = 0, value = 0;
};
Maximum smoothed_maximum(const std::vector<double>& eps1, const std::vector<double>& y, int h);

/// A number and its error, with the kind of error it carries.
struct Estimate {
    double value = 0, err = 0;
};

struct PeakSettings {
    double smooth = 0;          ///< half width in eps1 of the running mean before the maxima
    int bootstrap = 200;        ///< replicates of the bootstrap over samples
    std::uint64_t seed = 1;
    std::size_t min_bootstrap = 5; ///< fewer samples: the standard error of per-sample estimates
};

/// eps_cv, eps_peak, epsv_max, tau_peak on the mean curve, and their errors:
/// - errors = "bootstrap": with at least min_bootstrap samples, the standard deviation
///   of the same estimates on the mean curves of `bootstrap` resamplings of whole
///   samples (with replacement);
/// - errors = "scatter": with 2 to min_bootstrap - 1 samples, the standard error of the
///   estimates made on each sample's own curve (sd / sqrt(n));
/// - errors = "none": one sample, errors 0.
/// Throws Failure when the mean curve's maximum of epsv or tau lies within the last
/// smoothing half width (not passed yet: the curves must run further).
struct Peaks {
    Estimate eps_cv, eps_peak, epsv_max, tau_peak;
    std::size_t n = 0;
    std::string errors;        ///< bootstrap, scatter or none
    std::size_t replicates = 0;
};
Peaks measure_peaks(const ResponseEnsemble& e, const PeakSettings& s);

/// "eps1 epsv epsv_err tau tau_err n" table.
void write_mean_response(std::ostream& out, const MeanResponse& m);
/// Metadata "# errors KIND ..." and "# param value err" rows eps_cv eps_peak epsv_max
/// tau_peak nsamp.
void write_peaks(std::ostream& out, const Peaks& p, const PeakSettings& s);

} // namespace gran::scaling
