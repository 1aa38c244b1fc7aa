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

} // namespace gran::scaling
