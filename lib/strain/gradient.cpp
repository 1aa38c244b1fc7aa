#include "strain/gradient.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

#include "core/error.hpp"
#include "io/table_parallel.hpp"

namespace gran::strain {

Gradient gradient(Vec2 e1, Vec2 e2, Vec2 du1, Vec2 du2)
{
    const double det = cross(e1, e2); // 2A, positive for a counter-clockwise triangle
    const Vec2 e3 = e2 - e1;
    const double l1 = norm2(e1), l2 = norm2(e2), l3 = norm2(e3);
    const double lmax2 = std::max({l1, l2, l3});
    Gradient g;
    if (det > degenerate_ratio * lmax2) {
        // G = [du1 du2] · [e1 e2]⁻¹ with [e1 e2]⁻¹ = (1/det) [[e2.y, −e2.x], [−e1.y, e1.x]].
        g.dudx = (du1.x * e2.y - du2.x * e1.y) / det;
        g.dudy = (du2.x * e1.x - du1.x * e2.x) / det;
        g.dvdx = (du1.y * e2.y - du2.y * e1.y) / det;
        g.dvdy = (du2.y * e1.x - du1.y * e2.x) / det;
        return g;
    }
    if (!(lmax2 > 0)) return g; // three coincident points: no information, zero gradient
    // Degenerate (or inverted by rounding): fit along the longest edge t only.
    Vec2 t = e1, dt = du1;
    if (l2 >= l1 && l2 >= l3) { t = e2; dt = du2; }
    else if (l3 >= l1 && l3 >= l2) { t = e3; dt = du2 - du1; }
    const double s = 1 / lmax2;
    g.dudx = dt.x * t.x * s;
    g.dudy = dt.x * t.y * s;
    g.dvdx = dt.y * t.x * s;
    g.dvdy = dt.y * t.y * s;
    return g;
}

TriangleField triangle_gradients(const DisplacementField& d, const std::vector<PeriodicTriangle>& tris,
                                 bool with_vertices)
{
    const double lx = d.box.lx(), ly = d.box.ly();
    // The image at r + h1·n moves by u + (h2 − h1)·n: the cell's own deformation.
    const double dlx = d.box2.lx() - lx, dly = d.box2.ly() - ly;
    const std::size_t nt = tris.size();
    struct Row {
        std::int64_t i, j, k;
        double cx, cy, area;
        Gradient g;
        double vert[6];
    };
    std::vector<Row> rows(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const PeriodicTriangle& T = tris[t];
        // Rotate (keeping the counter-clockwise order) so the smallest (id, n) comes first.
        auto key = [&](int a) { return std::make_tuple(d.id[T.v[a]], T.nx[a], T.ny[a]); };
        int first = 0;
        if (key(1) < key(first)) first = 1;
        if (key(2) < key(first)) first = 2;
        const int a = first, b = (first + 1) % 3, c = (first + 2) % 3;
        const std::uint32_t va = T.v[a], vb = T.v[b], vc = T.v[c];
        // Edges from vertex a, with the cell vectors between the copies.
        const Vec2 e1{d.x[vb] - d.x[va] + (T.nx[b] - T.nx[a]) * lx, d.y[vb] - d.y[va] + (T.ny[b] - T.ny[a]) * ly};
        const Vec2 e2{d.x[vc] - d.x[va] + (T.nx[c] - T.nx[a]) * lx, d.y[vc] - d.y[va] + (T.ny[c] - T.ny[a]) * ly};
        const Vec2 du1{d.u[vb] - d.u[va] + (T.nx[b] - T.nx[a]) * dlx, d.v[vb] - d.v[va] + (T.ny[b] - T.ny[a]) * dly};
        const Vec2 du2{d.u[vc] - d.u[va] + (T.nx[c] - T.nx[a]) * dlx, d.v[vc] - d.v[va] + (T.ny[c] - T.ny[a]) * dly};
        Row& r = rows[t];
        r.i = d.id[va];
        r.j = d.id[vb];
        r.k = d.id[vc];
        r.g = gradient(e1, e2, du1, du2);
        r.area = 0.5 * std::abs(cross(e1, e2));
        // From vertex a's own position, so the result does not depend on which copy of
        // the triangle the triangulation reported.
        const Vec2 pa{d.x[va], d.y[va]};
        double cx = pa.x + (e1.x + e2.x) / 3, cy = pa.y + (e1.y + e2.y) / 3;
        std::int32_t mx = 0, my = 0;
        wrap_coordinate(cx, mx, d.box.xlo, lx);
        wrap_coordinate(cy, my, d.box.ylo, ly);
        r.cx = cx;
        r.cy = cy;
        if (with_vertices) {
            const double ox = pa.x - mx * lx, oy = pa.y - my * ly;
            r.vert[0] = ox;
            r.vert[1] = oy;
            r.vert[2] = ox + e1.x;
            r.vert[3] = oy + e1.y;
            r.vert[4] = ox + e2.x;
            r.vert[5] = oy + e2.y;
        }
    }
    // Sort small keys rather than the rows themselves, then gather. When the ids span
    // fewer than 2^21 values, (i, j, k) packs into one integer with the same order.
    std::vector<std::size_t> order(nt);
    std::int64_t id_min = 0, id_max = 0;
    if (d.size()) {
        const auto [lo, hi] = std::minmax_element(d.id.begin(), d.id.end());
        id_min = *lo;
        id_max = *hi;
    }
    if (static_cast<std::uint64_t>(id_max) - static_cast<std::uint64_t>(id_min) < (std::uint64_t{1} << 21)) {
        struct Key {
            std::uint64_t ijk;
            double cx, cy;
            std::size_t row;
        };
        std::vector<Key> keys(nt);
        auto rel = [&](std::int64_t id) { return static_cast<std::uint64_t>(id - id_min); };
        for (std::size_t t = 0; t < nt; ++t)
            keys[t] = {rel(rows[t].i) << 42 | rel(rows[t].j) << 21 | rel(rows[t].k), rows[t].cx, rows[t].cy, t};
        std::sort(keys.begin(), keys.end(), [](const Key& p, const Key& q) {
            return std::tie(p.ijk, p.cx, p.cy) < std::tie(q.ijk, q.cx, q.cy);
        });
        for (std::size_t t = 0; t < nt; ++t) order[t] = keys[t].row;
    } else {
        struct Key {
            std::int64_t i, j, k;
            double cx, cy;
            std::size_t row;
        };
        std::vector<Key> keys(nt);
        for (std::size_t t = 0; t < nt; ++t) keys[t] = {rows[t].i, rows[t].j, rows[t].k, rows[t].cx, rows[t].cy, t};
        std::sort(keys.begin(), keys.end(), [](const Key& p, const Key& q) {
            return std::tie(p.i, p.j, p.k, p.cx, p.cy) < std::tie(q.i, q.j, q.k, q.cx, q.cy);
        });
        for (std::size_t t = 0; t < nt; ++t) order[t] = keys[t].row;
    }
    TriangleField f;
    f.box = d.box;
    f.box2 = d.box2;
    f.has_vertices = with_vertices;
    f.i.resize(nt);
    f.j.resize(nt);
    f.k.resize(nt);
    f.cx.resize(nt);
    f.cy.resize(nt);
    f.area.resize(nt);
    f.grad.resize(nt);
    if (with_vertices) f.vertices.resize(6 * nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const Row& r = rows[order[t]];
        f.i[t] = r.i;
        f.j[t] = r.j;
        f.k[t] = r.k;
        f.cx[t] = r.cx;
        f.cy[t] = r.cy;
        f.area[t] = r.area;
        f.grad[t] = r.g;
        if (with_vertices) std::copy(r.vert, r.vert + 6, f.vertices.begin() + 6 * t);
    }
    return f;
}

TriangleField triangulate_gradients(const DisplacementField& d, bool with_vertices, TriangulationInfo* info)
{
    auto tris = periodic_delaunay(d.x, d.y, d.box, &d.id, info);
    return triangle_gradients(d, tris, with_vertices);
}

void write_triangles(std::ostream& out, const TriangleField& f, int threads)
{
    std::vector<std::string> cols{"i", "j", "k", "cx", "cy", "area", "dudx", "dudy", "dvdx", "dvdy"};
    if (f.has_vertices)
        for (const char* c : {"x1", "y1", "x2", "y2", "x3", "y3"}) cols.emplace_back(c);
    // 2^53: ids beyond it do not survive a double (9007199254740993 was written as ...992).
    for (const auto* ids : {&f.i, &f.j, &f.k})
        for (std::int64_t id : *ids)
            if (std::abs(static_cast<double>(id)) >= 9007199254740992.0)
                throw Failure("grain id " + std::to_string(id) + " is too large for a table (at most 2^53 - 1)");
    io::TableWriter w(out, cols);
    w.meta("cell", std::vector<double>{f.box.lx(), f.box.ly()});
    w.meta("cell2", std::vector<double>{f.box2.lx(), f.box2.ly()});
    w.meta("origin", std::vector<double>{f.box.xlo, f.box.ylo});
    w.meta("origin2", std::vector<double>{f.box2.xlo, f.box2.ylo});
    if (f.rattlers) {
        const auto& n = *f.rattlers;
        const double fraction = n.grains ? double(n.count) / double(n.grains) : 0.0;
        w.meta("rattlers", std::vector<double>{fraction, double(n.count), double(n.grains)});
        w.meta("rattler_choice", n.choice);
        w.meta("rattler_min_contacts", std::vector<double>{double(n.min_contacts)});
    }
    w.finish();
    const bool ids = f.i.size() == f.size();
    io::write_rows_parallel(out, cols, f.size(), [&](std::size_t t, double* row) {
        row[0] = ids ? static_cast<double>(f.i[t]) : 0;
        row[1] = ids ? static_cast<double>(f.j[t]) : 0;
        row[2] = ids ? static_cast<double>(f.k[t]) : 0;
        row[3] = f.cx[t];
        row[4] = f.cy[t];
        row[5] = f.area[t];
        row[6] = f.grad[t].dudx;
        row[7] = f.grad[t].dudy;
        row[8] = f.grad[t].dvdx;
        row[9] = f.grad[t].dvdy;
        if (f.has_vertices) std::copy(f.vertices.begin() + 6 * t, f.vertices.begin() + 6 * t + 6, row + 10);
    }, threads);
}

TriangleField triangles_from_table(const io::Table& t)
{
    TriangleField f;
    auto cell = t.meta_numbers("cell", 2);
    auto origin = t.meta_numbers("origin", 2);
    if (!(cell[0] > 0) || !(cell[1] > 0)) throw InputError(t.source, 0, "'# cell' must hold two positive lengths");
    f.box = {origin[0], origin[0] + cell[0], origin[1], origin[1] + cell[1]};
    f.box2 = f.box;
    if (t.find_meta("cell2")) {
        auto cell2 = t.meta_numbers("cell2", 2);
        auto origin2 = t.find_meta("origin2") ? t.meta_numbers("origin2", 2) : origin;
        f.box2 = {origin2[0], origin2[0] + cell2[0], origin2[1], origin2[1] + cell2[1]};
    }
    const std::size_t ccx = t.column("cx"), ccy = t.column("cy"), ca = t.column("area");
    const std::size_t g0 = t.column("dudx"), g1 = t.column("dudy"), g2 = t.column("dvdx"), g3 = t.column("dvdy");
    const auto ci = t.find_column("i"), cj = t.find_column("j"), ck = t.find_column("k");
    const bool ids = ci && cj && ck;
    std::size_t vc[6];
    f.has_vertices = true;
    const char* vnames[6] = {"x1", "y1", "x2", "y2", "x3", "y3"};
    for (int a = 0; a < 6; ++a) {
        auto c = t.find_column(vnames[a]);
        if (c) vc[a] = *c;
        else f.has_vertices = false;
    }
    const std::size_t n = t.rows();
    if (n == 0) throw InputError(t.source, 0, "no triangles");
    f.cx.resize(n);
    f.cy.resize(n);
    f.area.resize(n);
    f.grad.resize(n);
    if (ids) {
        f.i.resize(n);
        f.j.resize(n);
        f.k.resize(n);
    }
    if (f.has_vertices) f.vertices.resize(6 * n);
    const std::size_t nc = t.columns.size();
    for (std::size_t r = 0; r < n; ++r) {
        const double* row = t.values.data() + r * nc;
        if (!(row[ca] >= 0)) throw InputError(t.source, t.row_line[r], "area must not be negative");
        f.cx[r] = row[ccx];
        f.cy[r] = row[ccy];
        f.area[r] = row[ca];
        f.grad[r] = {row[g0], row[g1], row[g2], row[g3]};
        if (ids) {
            auto id = [&](std::size_t c) {
                const double v = row[c];
                if (v != std::floor(v) || std::abs(v) > 9007199254740992.0)
                    throw InputError(t.source, t.row_line[r], "vertex id '" + t.columns[c] + "' is not an integer");
                // From 2^53 on, the text was rounded when read: another grain's id, perhaps.
                if (std::abs(v) >= 9007199254740992.0)
                    throw InputError(t.source, t.row_line[r],
                                     "vertex id '" + t.columns[c] + "' is too large to be read exactly (at most 2^53 - 1)");
                return static_cast<std::int64_t>(v);
            };
            f.i[r] = id(*ci);
            f.j[r] = id(*cj);
            f.k[r] = id(*ck);
        }
        if (f.has_vertices)
            for (int a = 0; a < 6; ++a) f.vertices[6 * r + a] = row[vc[a]];
    }
    return f;
}

TriangleField read_triangles(const std::string& path, int threads)
{
    return triangles_from_table(io::read_table_parallel(path, threads));
}

} // namespace gran::strain
