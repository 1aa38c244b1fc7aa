// Bootstrap over samples for the collapse: resample whole samples (with replacement,
// the same draw at every eps1, since one sample is followed through the strains),
// rebuild the ensemble means and standard errors, and refit.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/table.hpp"
#include "scaling/collapse.hpp"
#include "scaling/curves.hpp"

namespace gran::scaling {

/// Per-sample values of one column: the long table written by gran-mean --per-sample
/// (columns sample eps1 level L COLUMN, W optional), joined over strains with cat.
struct SampleTable {
    std::string source, column;
    bool has_W = false;
    std::vector<double> sample_ids;   ///< sorted, distinct
    struct Entry {
        double L = 0, y = 0;
        bool mesh = false;
    };
    /// (eps1, level) -> sample id -> values.
    std::map<std::pair<double, double>, std::map<double, Entry>> cells;
};

/// Read per-sample rows; throws InputError for a missing column or a repeated
/// (sample, eps1, level).
SampleTable read_samples(const io::Table& t, const std::string& column);

/// Mean curves of the samples drawn (ids with repetitions): per (eps1, level) the mean
/// of L and y over the drawn samples present there, and the standard error of the mean.
CurveSet curves_from_samples(const SampleTable& s, const std::vector<double>& drawn);

/// Throws InputError unless the samples' means reproduce the long table's curves
/// (matched by eps1 and level, relative tolerance 1e-9): the files must belong together.
void check_samples_match(const SampleTable& s, const CurveSet& raw);

struct BootstrapResult {
    CollapseParams err;          ///< standard deviation of the replicate estimates
    std::size_t replicates = 0;  ///< replicates that gave a fit
    std::size_t failed = 0;      ///< replicates that could not be fitted
};

/// n replicates: draw as many samples as there are, with replacement (seeded), prepare
/// the curves as the data were, and refit the collapse: the better of a full fit (grid
/// and local refinement) and a local refinement from the data's optimum. Throws
/// Failure when fewer than half the replicates (or fewer than 10) can be fitted.
BootstrapResult bootstrap_collapse(const SampleTable& s, const Preparation& how, const CollapseOptions& options,
                                   const FitSettings& settings, const CollapseParams& best, int n,
                                   std::uint64_t seed);

/// gran-collapse's errors and their report line: with `samples` (replicates > 0), the
/// bootstrap's spread over samples times the fit's Birge factor, except for a rejected
/// collapse (its spread would be that of minima of a quality that does not describe the
/// data); otherwise the fit's own (posterior with `bayes`, curvature or profile). Appends
/// "errors" to meta, then "birge" when an accepted HH fit has a Birge factor above 1.
void collapse_errors(FitResult& fit, std::vector<std::pair<std::string, std::string>>& meta,
                     const SampleTable* samples, const Preparation& how, const CollapseOptions& options,
                     const FitSettings& settings, int replicates, std::uint64_t seed, bool bayes);

} // namespace gran::scaling
