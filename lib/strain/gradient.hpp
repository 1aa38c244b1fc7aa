// Displacement gradients of the triangles of a periodic triangulation, their
// invariants, and the triangle table `i j k cx cy area dudx dudy dvdx dvdy`.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "io/table.hpp"
#include "strain/displacement.hpp"
#include "strain/triangulation.hpp"

namespace gran::strain {

/// A triangle is degenerate when |2A| <= degenerate_ratio · (longest edge)²; its
/// gradient is then the least-squares fit along its longest edge (see gradient()).
inline constexpr double degenerate_ratio = 1e-12;

/// Displacement gradient G_ab = ∂u_a/∂x_b of one triangle.
struct Gradient {
    double dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
};

/// δεv = ∂u/∂x + ∂v/∂y (positive in dilation).
inline double divergence(const Gradient& g) { return g.dudx + g.dvdy; }
/// δγ = sqrt((∂u/∂x − ∂v/∂y)² + (∂u/∂y + ∂v/∂x)²): the shear invariant of the
/// symmetric part (with a minus sign in the second square it would measure rotation).
inline double shear(const Gradient& g) { return std::hypot(g.dudx - g.dvdy, g.dudy + g.dvdx); }

/// The constant gradient of the linear interpolant over the triangle with edges
/// e1 = p1 − p0, e2 = p2 − p0 and displacement differences du1 = u1 − u0, du2 = u2 − u0:
/// G = [du1 du2]·[e1 e2]⁻¹ (equal to (1/A)∮ u ⊗ n ds). For a degenerate triangle
/// (see degenerate_ratio) the minimum-norm least-squares gradient along the longest
/// edge t is returned instead, G = (Δu/|t|) ⊗ t/|t|, and zero when all three points
/// coincide: finite in every case, and its weight (the area) is negligible.
Gradient gradient(Vec2 e1, Vec2 e2, Vec2 du1, Vec2 du2);

/// The triangle table. Vertices i, j, k are grain ids, counter-clockwise, the
/// smallest id first; cx, cy the centroid wrapped into the cell; area > 0 (a
/// degenerate triangle gets |2A|/2). Optional vertex columns x1 y1 x2 y2 x3 y3:
/// the t1 positions of the vertices of the copy whose centroid is (cx, cy).
struct TriangleField {
    Box box;   ///< t1 cell: `# cell`, `# origin`
    Box box2;  ///< t2 cell: `# cell2`, `# origin2`
    std::vector<std::int64_t> i, j, k;
    std::vector<double> cx, cy, area;
    std::vector<Gradient> grad;
    bool has_vertices = false;
    std::vector<double> vertices;  ///< 6 per triangle when has_vertices
    /// Set when rattlers were found (gran-grad --rattlers drop-*), written as the
    /// metadata '# rattlers FRACTION COUNT GRAINS', '# rattler_choice NAME' and
    /// '# rattler_min_contacts K'. Not read back.
    struct RattlerNote {
        std::string choice;
        int min_contacts = 0;
        std::size_t count = 0, grains = 0;
    };
    std::optional<RattlerNote> rattlers;

    std::size_t size() const { return area.size(); }
};

/// Gradients of every triangle of t (a periodic triangulation of d's positions),
/// with periodic images displaced by u + (h2 − h1)·n. Rows in canonical order:
/// sorted by (i, j, k), then by centroid.
TriangleField triangle_gradients(const DisplacementField& d, const std::vector<PeriodicTriangle>& t,
                                 bool with_vertices = false);

/// Triangulate d and compute the gradients (periodic_delaunay + triangle_gradients).
TriangleField triangulate_gradients(const DisplacementField& d, bool with_vertices = false,
                                    TriangulationInfo* info = nullptr);

/// threads: for formatting the rows (0: one per core); the text does not depend on it.
void write_triangles(std::ostream& out, const TriangleField& f, int threads = 0);

/// Read a triangle table: `# cell`, `# origin` (`# cell2`, `# origin2` optional)
/// and the columns cx cy area dudx dudy dvdx dvdy (i j k and the vertex columns
/// when present). Throws InputError for a negative area.
TriangleField triangles_from_table(const io::Table& t);
TriangleField read_triangles(const std::string& path, int threads = 0);

} // namespace gran::strain
