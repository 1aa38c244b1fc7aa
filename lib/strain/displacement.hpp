// Grain displacements between two configurations: matching by id, unwrapping
// across the periodic boundary, and the displacement table `id x y u v r`.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "io/config.hpp"
#include "io/table.hpp"

namespace gran::strain {

/// Displacements of the grains from t1 to t2, sorted by id. Positions x, y are
/// the t1 positions wrapped into box (t1's box); u, v is the displacement of
/// the copy at (x, y), so the copy at (x, y) + h1·n moves by (u, v) + (h2 − h1)·n.
struct DisplacementField {
    Box box;   ///< the cell at t1 (`# cell`, `# origin`)
    Box box2;  ///< the cell at t2 (`# cell2`, `# origin2`)
    std::vector<std::int64_t> id;
    std::vector<double> x, y, u, v, r;
    bool has_radius = true;  ///< false when a table without the r column was read (r = 0)

    std::size_t size() const { return id.size(); }
    void resize(std::size_t n);
};

/// How the t2 copy of each grain was chosen.
enum class Unwrap {
    images,          ///< both configurations carry image counters
    minimum_image,   ///< nearest image of the non-affine part of the motion
};

/// Displacements from a (t1) to b (t2). Grains are matched by id, in any order.
/// With image counters in both, u = x2 − x1 + L2·(i2 − i1) (per axis, after
/// wrapping x1 into its box); otherwise the image of x2 nearest to the affine
/// image of x1 is taken, and a non-affine motion over a quarter of the cell is
/// refused (the minimum image could not tell it from its neighbour).
/// Throws InputError naming name_a or name_b when the grain sets differ.
DisplacementField displacements(const io::Configuration& a, const io::Configuration& b,
                                const std::string& name_a, const std::string& name_b,
                                Unwrap* used = nullptr);

/// Write the table: `# cell`, `# cell2`, `# origin`, `# origin2`, then `id x y u v r`.
/// threads: for formatting the rows (0: one per core); the text does not depend on it.
void write_displacements(std::ostream& out, const DisplacementField& d, int threads = 0);

/// Read a displacement table (columns id x y u v, r optional; `# cell` and
/// `# origin` required, `# cell2`/`# origin2` default to the t1 cell).
/// Positions outside the cell are wrapped in (and u, v adjusted for the cell's
/// deformation). Throws InputError.
DisplacementField displacements_from_table(const io::Table& t);
DisplacementField read_displacements(const std::string& path, int threads = 0);

} // namespace gran::strain
