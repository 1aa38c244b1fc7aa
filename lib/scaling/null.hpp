// The null test as a number: per level, the ratio of the measured coarse-grained
// means to the reshuffled ones over an ensemble, with a bootstrap error over samples.
#pragma once
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/table.hpp"
#include "scaling/ensemble.hpp"

namespace gran::scaling {

/// Per level (ascending level: the mesh row −1 first), for each field present in
/// every table: R = Σ_s measured_s / Σ_s reshuffled_s over the samples s, and the
/// standard deviation of R over bootstrap replicates that draw the samples with
/// replacement (a sample's reshuffled value is the mean of its shuffles, so their
/// scatter is part of the error). One sample: err 0.
struct NullRatio {
    bool has_W = false;
    std::vector<std::string> fields;
    std::vector<double> level, W, L;         ///< L: mean over the samples' measured tables
    std::vector<std::vector<double>> ratio;  ///< [field][level]
    std::vector<std::vector<double>> err;    ///< [field][level]
    std::size_t n = 0;                       ///< samples
    int replicates = 0;
};

/// measured[s] and reshuffled[s] are the scale tables of sample s (gran-cg, and
/// gran-cg --shuffle on the same triangles). Fields: the value columns (not level,
/// W, L, ncells) common to all tables, in the first table's order. Throws
/// InputError naming a table whose levels differ from the first, or a reshuffled
/// table whose L differs from its measured one (not the same triangles), and
/// Failure when a reshuffled sum is not positive.
NullRatio null_ratio(const std::vector<io::Table>& measured, const std::vector<io::Table>& reshuffled,
                     int replicates, std::uint64_t seed);

/// Write "level [W] L FIELD_ratio FIELD_ratio_err ... n TAG..." rows.
void write_null_ratio(std::ostream& out, const NullRatio& r, const std::vector<Tag>& tags);

/// The numbers a summary quotes for one field, over the coarse-grained levels (not
/// the mesh row, where R = 1 by construction): the largest R and its error, and the
/// onset of correlations: going up in L from the mesh, the first level whose R
/// exceeds 1 by more than two errors (R below 1, the anticorrelation of triangles
/// that share vertices, is not an onset); its L, and as its error the distance to
/// the level below (the onset lies between them). No such level, or a single
/// sample (no error): nullopt.
struct NullSummary {
    double max_ratio = 0, max_ratio_err = 0, max_ratio_L = 0;
    std::optional<double> onset_L;
    double onset_L_err = 0;
};
NullSummary summarise(const NullRatio& r, std::size_t field);

/// "key value err" lines per field: FIELD_max_ratio, FIELD_max_ratio_L, FIELD_onset_L
/// ('none none' when R never exceeds 1 by two errors); lengths divided by length_unit.
void write_null_summary(std::ostream& out, const NullRatio& r, double length_unit);

} // namespace gran::scaling
