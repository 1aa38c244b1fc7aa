// Curves of one coarse-grained quantity against the scale L, one per axial strain
// eps1, read from a long table (gran-mean outputs at several eps1 joined with cat).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "io/table.hpp"

namespace gran::scaling {

/// One point of a curve: the scale L, the value y > 0 and its standard error.
struct Point {
    double L = 0, y = 0, yerr = 0;
    double level = 0;        ///< the level column when present (CurveSet::has_level)
    bool mesh = false;       ///< the mesh-scale row (W = 0, or the smallest L without a W column)
    std::size_t line = 0;    ///< source line, for messages
};

/// One curve: every row of the long table with the same eps1, sorted by L.
struct Curve {
    double eps1 = 0;
    std::vector<Point> points;
    /// Relative error of the value the curve was divided by (normalize_by_mesh; 0 when
    /// not normalised): every other point of the curve shares this error, the mesh point
    /// itself is then exactly 1.
    double norm_err = 0;
};

/// Curves sorted by eps1; the order of the input rows does not matter.
struct CurveSet {
    std::string source;   ///< file name, for messages
    std::string column;   ///< the value column
    bool has_level = false; ///< the points carry the table's level column
    std::vector<Curve> curves;
    std::size_t size() const { return curves.size(); }
    std::size_t point_count() const;
};

/// The value columns of a table: every column X that has a partner X_err.
std::vector<std::string> value_columns(const io::Table& t);
/// The column to use when --y was not given: the only value column; throws
/// UsageError when there are none or several.
std::string default_value_column(const io::Table& t);

/// Group the rows of t (columns eps1, L, column, column_err; W and level optional)
/// into curves. Throws InputError for a missing column, L <= 0, a negative error,
/// two rows with the same eps1 and L, or (with a W column) a curve without its W = 0 row.
CurveSet read_curves(const io::Table& t, const std::string& column);

/// Divide each curve and its errors by the curve's own mesh-scale value, and record
/// that value's relative error in Curve::norm_err. Throws InputError when a mesh value is not positive.
void normalize_by_mesh(CurveSet& set);

/// Selection of curves by strain: drop those listed (relative tolerance 1e-9) and
/// those above max_eps. Returns the dropped curves (the caller may still show them).
std::vector<Curve> exclude_curves(CurveSet& set, const std::vector<double>& exclude, double max_eps);

/// Throws InputError naming the row when a point has y <= 0 or yerr <= 0
/// (the collapse works in log space, weighted by the errors).
void require_positive_values(const CurveSet& set, bool need_errors = true);

} // namespace gran::scaling

namespace gran::scaling {

/// The steps that turn the curves of a long table into the curves of a fit, applied
/// alike to the data and to every bootstrap replicate.
struct Preparation {
    bool normalize = false;          ///< divide each curve by its mesh-scale value (gran-collapse --normalize mesh)
    std::vector<double> exclude;     ///< eps1 values left out
    double max_eps = 1e300;          ///< curves above are left out
    double l_min = 0;                ///< points with L < l_min are left out, after the normalisation
};
struct Prepared {
    CurveSet fit;                    ///< the curves of the fit
    std::vector<Curve> excluded;     ///< the curves left out (shown apart)
};
/// Normalise (when asked), split off the excluded curves, check for positive values
/// and errors in the fit curves. Throws InputError.
Prepared prepare_curves(CurveSet raw, const Preparation& how);

} // namespace gran::scaling
