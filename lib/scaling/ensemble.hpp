// Ensemble statistics of scale tables: the mean over samples, level by level,
// and the standard error of the mean (sample standard deviation with n - 1, over sqrt(n)).
#pragma once
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "io/table.hpp"

namespace gran::scaling {

/// A constant column added to the output (gran-mean --tag NAME=VALUE).
struct Tag {
    std::string name;
    double value = 0;
};
/// Parse "NAME=VALUE" (VALUE a finite number); throws UsageError.
Tag parse_tag(const std::string& text);

/// The mean of several scale tables (columns level, L, optional W and ncells,
/// every other column a value column).
struct EnsembleMean {
    bool has_W = false;
    std::vector<std::string> value_names;   ///< in the first table's order
    std::vector<double> level, W, L;        ///< per level, ascending level
    std::vector<std::vector<double>> mean;  ///< [value][level]
    std::vector<std::vector<double>> err;   ///< standard error of the mean, [value][level]
    std::size_t n = 0;                      ///< number of samples
};

/// Columns that are not value columns in a scale table.
bool is_structure_column(const std::string& name);

/// Mean and standard error over tables (one or more; with one table the errors are 0). Every table must have the same
/// value columns and the same set of levels; throws InputError naming the first table
/// that disagrees (and the level or column), or a repeated level.
EnsembleMean ensemble_mean(const std::vector<io::Table>& tables);

/// Write "level [W] L X X_err ... n TAG..." rows.
void write_ensemble_mean(std::ostream& out, const EnsembleMean& m, const std::vector<Tag>& tags);

/// Write the samples themselves as one long table "sample level [W] L X ... TAG...",
/// sample = 1, 2, ... in the order of the tables (the input of gran-collapse --samples).
void write_per_sample(std::ostream& out, const std::vector<io::Table>& tables, const EnsembleMean& m,
                      const std::vector<Tag>& tags);

/// Successive windows of each sample (gran-mean --windows K): the tables come as K
/// consecutive tables per sample (sample 1's windows 1..K, then sample 2's, ...). Each
/// sample's windows are averaged level by level into one table (the sample's value), and
/// the window-to-window spread is measured per level and value column X:
///   X_wsd: the pooled within-sample standard deviation between windows,
///          sqrt(mean over samples of each sample's variance over its K windows (n - 1));
///   X_wrel: X_wsd / the ensemble mean of X (the intermittency in time, relative);
///   X_wlag1: the correlation of successive windows, sum over samples and window pairs of
///          (x_k - m_s)(x_k+1 - m_s) over sum of (x_k - m_s)^2 (m_s the sample's mean; 0
///          when every window is the same).
/// Throws UsageError when the number of tables is not a multiple of K, K < 2.
struct WindowSpread {
    std::vector<io::Table> per_sample;           ///< one table per sample: the means of its windows
    std::vector<std::string> value_names;
    std::vector<double> level, W, L;
    bool has_W = false;
    std::vector<std::vector<double>> wsd, wrel, wlag1;  ///< [value][level]
    std::size_t windows = 0, samples = 0;
};
WindowSpread window_spread(const std::vector<io::Table>& tables, std::size_t windows);

/// Write "level [W] L X_wsd X_wrel X_wlag1 ... windows samples TAG..." rows.
void write_window_spread(std::ostream& out, const WindowSpread& w, const std::vector<Tag>& tags);

} // namespace gran::scaling
