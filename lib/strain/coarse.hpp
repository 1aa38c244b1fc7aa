// Coarse-graining of a triangle gradient field over nested square cells
// (DESIGN section 4), the null-test shuffle, and the per-cell map of one level.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "strain/gradient.hpp"

namespace gran::strain {

/// Which invariants to compute.
struct FieldSet {
    bool div = true, shear = true;
};

/// Parse "div", "shear", "div,shear" (any order); throws UsageError naming --fields.
FieldSet parse_fields(const std::string& list);

/// One row of the scale table. level −1 is the mesh row (every triangle its own
/// cell, W = 0); level k tiles the cell with 2^k × 2^k cells of width W = Lx/2^k.
/// L is the mean over the non-empty cells of sqrt(their triangles' area), div the
/// mean |δεv| and shear the mean δγ of the cells' area-weighted mean gradients.
struct ScaleRow {
    int level = 0;
    double W = 0, L = 0;
    std::size_t ncells = 0;
    double div = 0, shear = 0;
};

/// The deepest level with at least one triangle per cell on average (4^k <= n).
int default_max_level(std::size_t triangles);
/// Deepest level accepted (4^11 cells).
inline constexpr int max_level_limit = 11;

/// The scale table: the mesh row, then levels 0 .. max_level. Cells are aligned with
/// the box's lower corner; a triangle belongs to the cell holding its centroid
/// (wrapped periodically). Cells without triangles, or whose triangles all have zero
/// area, are skipped; zero-area triangles are left out of the mesh row too.
std::vector<ScaleRow> coarse_grain(const TriangleField& f, const FieldSet& fields, int max_level);

/// One cell of a map: its centre, L = sqrt(area of its triangles), the signed
/// divergence, its modulus, and the shear of its mean gradient.
struct CellValue {
    double cx, cy, L, div, absdiv, shear;
};
/// The non-empty cells of one level, row by row from the lower corner (x fastest).
std::vector<CellValue> cell_map(const TriangleField& f, const FieldSet& fields, int level);

/// Null test: permute the gradients randomly among the triangles (same geometry).
void shuffle_gradients(TriangleField& f, std::uint64_t seed);

/// The area-weighted mean gradient of all triangles, Σ a G / Σ a: the homogeneous
/// (affine) part of the field over the window. For a full periodic tiling it equals the
/// cell's own strain (h2 − h1) h1⁻¹ up to rounding (gran-grad's boundary triangles carry
/// the cell's deformation); with triangles left out (rattlers) it is the mean of what is
/// left, which is what a fluctuation of that field must subtract. Zero for no area.
Gradient mean_gradient(const TriangleField& f);

/// The fluctuation field: subtract the area-weighted mean gradient from every triangle's
/// gradient (the whole-cell mean of the result is then zero up to rounding). Returns the
/// gradient subtracted.
Gradient subtract_mean_gradient(TriangleField& f);

/// Remove the level-0 row (the whole cell) from a scale table: for the fluctuation field
/// it is the mean that was subtracted, zero up to rounding, and carries no information.
void drop_whole_cell(std::vector<ScaleRow>& rows);

/// The cell's homogeneous strain over the window from the two boxes, (h2 − h1) h1⁻¹ =
/// diag(Lx2/Lx − 1, Ly2/Ly − 1) (a rectangular cell neither shears nor rotates).
Gradient cell_gradient(const TriangleField& f);

/// The null test with several shuffles: the scale table of each of count shuffles
/// (seeds seed, seed + 1, ..., each from f's own order), div and shear averaged over
/// them (the geometry, hence W, L and ncells, is the same). count 1 is exactly
/// coarse_grain after shuffle_gradients(seed). With subtract_mean, each shuffled field's
/// own mean gradient is subtracted after the shuffle (its fluctuation field: the
/// permutation moves gradients to triangles of other areas, so the mean changes).
std::vector<ScaleRow> coarse_grain_shuffled(const TriangleField& f, const FieldSet& fields, int max_level,
                                            std::uint64_t seed, int count, bool subtract_mean = false);

/// Options of the scale table's metadata.
struct ScaleTableNotes {
    const std::uint64_t* shuffle_seed = nullptr;  ///< `# shuffle SEED`
    int shuffles = 1;                             ///< `# shuffles N` when N > 1
    const Gradient* subtracted = nullptr;         ///< `# subtracted dudx dudy dvdx dvdy` (fluctuation field)
    const Gradient* cell_strain = nullptr;        ///< `# cell_strain dudx dudy dvdx dvdy`
};

/// `level W L ncells div shear` (a column only for each requested field), with
/// `# cell`, `# origin` and, for the null test, `# shuffle SEED` (and `# shuffles N`
/// when N > 1).
void write_scale_table(std::ostream& out, const std::vector<ScaleRow>& rows, const FieldSet& fields,
                       const Box& box, const std::uint64_t* shuffle_seed = nullptr, int shuffles = 1);
/// The same with the fluctuation field's notes (`# subtract mean`, `# subtracted ...`,
/// `# cell_strain ...`).
void write_scale_table(std::ostream& out, const std::vector<ScaleRow>& rows, const FieldSet& fields,
                       const Box& box, const ScaleTableNotes& notes);
/// `cx cy L div absdiv shear` (div and absdiv only with div, shear only with shear),
/// with `# level K` and `# cellsize Wx Wy`.
void write_cell_map(std::ostream& out, const std::vector<CellValue>& cells, const FieldSet& fields,
                    const Box& box, int level);

} // namespace gran::strain
