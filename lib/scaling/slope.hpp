// The exponent of one curve as a power law over a range of scales (gran-slope), with a
// bootstrap over samples: the method's reading of rho at the critical stage.
#pragma once
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "io/table.hpp"
#include "scaling/crossover.hpp"

namespace gran::scaling {

struct SlopeOptions {
    PowerLawRange range;
    int bootstrap = 0;          ///< replicates (0: least-squares errors only)
    std::uint64_t seed = 1;
};

struct SlopeResult {
    double eps1 = 0;
    PowerLaw fit;                   ///< the data's fit (least-squares errors)
    std::optional<double> boot_err; ///< standard deviation of the bootstrap refits of rho
    std::optional<double> boot_A_err;
    std::size_t replicates = 0;
};

/// Fit the curve at eps (or the only curve of table) of column y. With samples (a
/// gran-mean --per-sample table of the same ensemble, checked against table), also
/// bootstrap: options.bootstrap draws of as many samples with replacement, each mean
/// curve refitted over the same range with the data's errors as weights. Throws
/// UsageError when eps is needed or matches no curve, Failure for a fit that cannot be made.
SlopeResult fit_slope(const io::Table& table, const std::string& y, std::optional<double> eps,
                      const io::Table* samples, const SlopeOptions& options);

/// '# errors lsq|bootstrap', then '# param value err' rows rho A L_min L_max npoints
/// chi2_dof (with the bootstrap also rho_lsq and replicates).
void write_slope(std::ostream& out, const SlopeResult& r);

} // namespace gran::scaling
