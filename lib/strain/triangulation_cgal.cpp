// Periodic Delaunay triangulation with CGAL (exact predicates, inexact
// constructions): primary points plus ghost copies in a margin around the cell.
#include "strain/triangulation.hpp"

// CGAL's internal assertions cost about 15 % of the insertion time; the release
// build leaves them out (the debug and sanitizer builds keep them). The result is
// checked here anyway: 2N triangles, each with its circumdisk in the covered region.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__) && !defined(CGAL_NDEBUG)
#define CGAL_NDEBUG
#endif

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>

#include "core/error.hpp"

namespace gran::strain {

namespace {

struct Copy {
    std::uint32_t index;
    std::int32_t nx, ny;
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<Copy, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;

bool key_less(const Copy& a, const Copy& b)
{
    return std::tie(a.index, a.nx, a.ny) < std::tie(b.index, b.nx, b.ny);
}

std::string name_of(std::size_t i, const std::vector<std::int64_t>* ids)
{
    return ids ? "grains " + std::to_string((*ids)[i]) : "points " + std::to_string(i);
}

[[noreturn]] void report_duplicate(const std::vector<double>& X, const std::vector<double>& Y,
                                   const std::vector<std::int64_t>* ids)
{
    std::vector<std::size_t> order(X.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return std::tie(X[a], Y[a], a) < std::tie(X[b], Y[b], b); });
    for (std::size_t k = 1; k < order.size(); ++k) {
        const std::size_t a = order[k - 1], b = order[k];
        if (X[a] == X[b] && Y[a] == Y[b]) {
            std::string second = ids ? std::to_string((*ids)[b]) : std::to_string(b);
            throw Failure(name_of(a, ids) + " and " + second +
                          " are at the same position (closer than 2^-42 of the cell): cannot triangulate");
        }
    }
    throw Failure("coincident points: cannot triangulate");
}

} // namespace

std::vector<PeriodicTriangle> periodic_delaunay(const std::vector<double>& x, const std::vector<double>& y,
                                                const Box& box, const std::vector<std::int64_t>* ids,
                                                TriangulationInfo* info)
{
    const std::size_t n = x.size();
    if (n == 0) throw Failure("no points to triangulate");
    if (n > 0x7fffffffu) throw Failure("too many points to triangulate");
    const double lx = box.lx(), ly = box.ly();
    // Snap to a grid of q (a power of two, 2^-42 of the longer side): shifting a snapped
    // point by the snapped cell vector is then exact, so every copy is an exact translate.
    const double q = std::ldexp(1.0, std::ilogb(std::max(lx, ly)) + 1 - 42);
    const double LX = std::nearbyint(lx / q), LY = std::nearbyint(ly / q);
    if (!(LX >= 1 && LY >= 1)) throw Failure("the cell is too elongated to triangulate");
    std::vector<double> X(n), Y(n);
    for (std::size_t i = 0; i < n; ++i) {
        double a = std::nearbyint((x[i] - box.xlo) / q), b = std::nearbyint((y[i] - box.ylo) / q);
        if (a >= LX) a -= LX;
        if (a < 0) a += LX;
        if (b >= LY) b -= LY;
        if (b < 0) b += LY;
        if (!(a >= 0 && a < LX && b >= 0 && b < LY)) throw Failure("a point lies outside the cell");
        X[i] = a;
        Y[i] = b;
    }

    // A triangle of the tiling with a vertex in the cell lies, with its circumdisk, within
    // 2R of the cell; no empty disk is wider than the cell's diagonal, so that margin
    // always suffices. Start much smaller (the largest holes of a packing are a few
    // spacings wide) and double until every kept triangle's circumdisk is in the
    // triangulated region, which makes it a triangle of the infinite tiling.
    const double diagonal = std::hypot(LX, LY);
    double margin = std::min(3.0 * std::sqrt(LX * LY / static_cast<double>(n)), diagonal);
    std::vector<PeriodicTriangle> out;
    std::vector<std::pair<Point, Copy>> points;
    for (int attempt = 1;; ++attempt) {
        const bool final_margin = margin >= diagonal;
        const double copies = (2 * std::ceil(margin / LX) + 1) * (2 * std::ceil(margin / LY) + 1);
        // Only a cell elongated far beyond any use (aspect ratio ~10^4 with few points) gets here.
        if (copies > 1e5) throw Failure("the cell is too elongated for so few points: cannot triangulate");
        const int kx = static_cast<int>(std::ceil(margin / LX)), ky = static_cast<int>(std::ceil(margin / LY));
        points.clear();
        points.reserve(n + n / 4 + 64);
        for (std::size_t i = 0; i < n; ++i)
            points.push_back({Point(X[i], Y[i]), Copy{static_cast<std::uint32_t>(i), 0, 0}});
        for (int sy = -ky; sy <= ky; ++sy)
            for (int sx = -kx; sx <= kx; ++sx) {
                if (sx == 0 && sy == 0) continue;
                const double ox = sx * LX, oy = sy * LY;
                for (std::size_t i = 0; i < n; ++i) {
                    const double a = X[i] + ox, b = Y[i] + oy;
                    if (a >= -margin && a <= LX + margin && b >= -margin && b <= LY + margin)
                        points.push_back({Point(a, b), Copy{static_cast<std::uint32_t>(i), sx, sy}});
                }
            }
        Delaunay dt;
        dt.insert(points.begin(), points.end());
        if (dt.number_of_vertices() != points.size()) report_duplicate(X, Y, ids);

        out.clear();
        out.reserve(2 * n);
        bool complete = true;
        // Rounding slack of the circumcircle test (conservative: a failure only widens the margin).
        const double lo = -margin * (1 - 1e-9), hix = LX + margin * (1 - 1e-9), hiy = LY + margin * (1 - 1e-9);
        for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
            const Copy c[3] = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
            int m = 0;
            if (key_less(c[1], c[m])) m = 1;
            if (key_less(c[2], c[m])) m = 2;
            if (c[m].nx != 0 || c[m].ny != 0) continue;
            if (!final_margin) {
                const Point& p0 = f->vertex(0)->point();
                const Point& p1 = f->vertex(1)->point();
                const Point& p2 = f->vertex(2)->point();
                const double ax = p1.x() - p0.x(), ay = p1.y() - p0.y();
                const double bx = p2.x() - p0.x(), by = p2.y() - p0.y();
                const double d = 2 * (ax * by - ay * bx);
                const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
                const double ux = (by * a2 - ay * b2) / d, uy = (ax * b2 - bx * a2) / d;
                const double R = std::sqrt(ux * ux + uy * uy);
                const double cx = p0.x() + ux, cy = p0.y() + uy;
                if (!(d > 0) || !(cx - R > lo && cx + R < hix && cy - R > lo && cy + R < hiy)) {
                    complete = false;
                    break;
                }
            }
            PeriodicTriangle t;
            for (int k = 0; k < 3; ++k) {
                t.v[k] = c[k].index;
                t.nx[k] = c[k].nx;
                t.ny[k] = c[k].ny;
            }
            out.push_back(t);
        }
        if (complete && out.size() == 2 * n) {
            if (info) *info = {margin * q, points.size() - n, attempt};
            return out;
        }
        if (final_margin)
            throw Failure("periodic triangulation failed: " + std::to_string(out.size()) + " triangles for " +
                          std::to_string(n) + " points (expected " + std::to_string(2 * n) + ")");
        margin = std::min(2 * margin, diagonal);
    }
}

} // namespace gran::strain
