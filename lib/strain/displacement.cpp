#include "strain/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "io/numbers.hpp"
#include "io/table_parallel.hpp"

namespace gran::strain {

void DisplacementField::resize(std::size_t n)
{
    id.resize(n);
    x.resize(n);
    y.resize(n);
    u.resize(n);
    v.resize(n);
    r.resize(n);
}

namespace {

std::vector<std::size_t> order_by_id(const std::vector<std::int64_t>& id)
{
    std::vector<std::size_t> order(id.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    return order;
}

/// The displacement along one axis of the copy at x1 (already wrapped into [lo1, lo1+l1)).
struct AxisMotion {
    double lo1, l1, lo2, l2;
    bool images;
    /// x1 wrapped, with its image counter i1; x2, i2 at t2. Returns the displacement and
    /// sets fluct to the non-affine part (the motion relative to the box's affine map).
    double operator()(double x1, std::int32_t i1, double x2, std::int32_t i2, double& fluct) const
    {
        // Affine image of x1: the same reduced coordinate in the t2 box.
        const double affine = lo2 + (x1 - lo1) / l1 * l2;
        double u;
        if (images) {
            u = (x2 - x1) + l2 * static_cast<double>(static_cast<std::int64_t>(i2) - i1);
        } else {
            const double k = std::nearbyint((affine - x2) / l2);
            u = (x2 - x1) + k * l2;
        }
        fluct = x1 + u - affine;
        return u;
    }
};

} // namespace

DisplacementField displacements(const io::Configuration& a, const io::Configuration& b,
                                const std::string& name_a, const std::string& name_b, Unwrap* used)
{
    const std::string da = display_name(name_a), db = display_name(name_b);
    auto oa = order_by_id(a.id), ob = order_by_id(b.id);
    // Walk both id lists in order: the first id found in one and not the other is reported.
    std::size_t p = 0, q = 0;
    while (p < oa.size() || q < ob.size()) {
        const bool a_left = p < oa.size(), b_left = q < ob.size();
        if (a_left && b_left && a.id[oa[p]] == b.id[ob[q]]) {
            ++p;
            ++q;
            continue;
        }
        const std::string counts = a.size() != b.size()
            ? da + " has " + std::to_string(a.size()) + " grains, " + db + " has " + std::to_string(b.size()) + "; "
            : std::string();
        if (a_left && (!b_left || a.id[oa[p]] < b.id[ob[q]]))
            throw InputError(name_b, 0, counts + "no grain " + std::to_string(a.id[oa[p]]) + " (present in " + da + ")");
        throw InputError(name_a, 0, counts + "no grain " + std::to_string(b.id[ob[q]]) + " (present in " + db + ")");
    }
    if (a.size() == 0) throw InputError(name_a, 0, "no grains");

    const bool images = a.has_images && b.has_images;
    if (used) *used = images ? Unwrap::images : Unwrap::minimum_image;
    const AxisMotion mx{a.box.xlo, a.box.lx(), b.box.xlo, b.box.lx(), images};
    const AxisMotion my{a.box.ylo, a.box.ly(), b.box.ylo, b.box.ly(), images};

    DisplacementField d;
    d.box = a.box;
    d.box2 = b.box;
    d.resize(a.size());
    for (std::size_t k = 0; k < oa.size(); ++k) {
        const std::size_t i = oa[k], j = ob[k];
        double x1 = a.x[i], y1 = a.y[i];
        std::int32_t ix1 = a.has_images ? a.ix[i] : 0, iy1 = a.has_images ? a.iy[i] : 0;
        wrap_coordinate(x1, ix1, a.box.xlo, a.box.lx());
        wrap_coordinate(y1, iy1, a.box.ylo, a.box.ly());
        double fx, fy;
        const double u = mx(x1, ix1, b.x[j], b.has_images ? b.ix[j] : 0, fx);
        const double v = my(y1, iy1, b.y[j], b.has_images ? b.iy[j] : 0, fy);
        if (!images && (std::abs(fx) > 0.25 * b.box.lx() || std::abs(fy) > 0.25 * b.box.ly()))
            throw InputError(name_b, 0,
                             "grain " + std::to_string(a.id[i]) + " moved (" + io::to_text(fx) + ", " +
                                 io::to_text(fy) +
                                 ") beyond the affine motion, over a quarter of the cell: the minimum "
                                 "image cannot resolve it (give image counters ix iy in both files)");
        if (!std::isfinite(u) || !std::isfinite(v))
            throw InputError(name_b, 0, "grain " + std::to_string(a.id[i]) + ": displacement is not finite");
        d.id[k] = a.id[i];
        d.x[k] = x1;
        d.y[k] = y1;
        d.u[k] = u;
        d.v[k] = v;
        d.r[k] = a.radius[i];
    }
    return d;
}

void write_displacements(std::ostream& out, const DisplacementField& d, int threads)
{
    io::TableWriter w(out, {"id", "x", "y", "u", "v", "r"});
    w.meta("cell", std::vector<double>{d.box.lx(), d.box.ly()});
    w.meta("cell2", std::vector<double>{d.box2.lx(), d.box2.ly()});
    w.meta("origin", std::vector<double>{d.box.xlo, d.box.ylo});
    w.meta("origin2", std::vector<double>{d.box2.xlo, d.box2.ylo});
    w.finish();
    constexpr double exact_limit = 9007199254740992.0; // 2^53: ids beyond it do not survive a double
    for (std::size_t i = 0; i < d.size(); ++i)
        if (std::abs(static_cast<double>(d.id[i])) >= exact_limit)
            throw Failure("grain id " + std::to_string(d.id[i]) + " is too large for a table");
    io::write_rows_parallel(out, {"id", "x", "y", "u", "v", "r"}, d.size(), [&](std::size_t i, double* row) {
        row[0] = static_cast<double>(d.id[i]);
        row[1] = d.x[i];
        row[2] = d.y[i];
        row[3] = d.u[i];
        row[4] = d.v[i];
        row[5] = d.r[i];
    }, threads);
}

namespace {

Box box_from_meta(const io::Table& t, const char* cell_key, const char* origin_key)
{
    auto cell = t.meta_numbers(cell_key, 2);
    auto origin = t.meta_numbers(origin_key, 2);
    if (!(cell[0] > 0) || !(cell[1] > 0))
        throw InputError(t.source, 0, std::string("'# ") + cell_key + "' must hold two positive lengths");
    return {origin[0], origin[0] + cell[0], origin[1], origin[1] + cell[1]};
}

} // namespace

DisplacementField displacements_from_table(const io::Table& t)
{
    DisplacementField d;
    d.box = box_from_meta(t, "cell", "origin");
    d.box2 = d.box;
    if (t.find_meta("cell2")) {
        d.box2 = d.box;
        auto cell2 = t.meta_numbers("cell2", 2);
        if (!(cell2[0] > 0) || !(cell2[1] > 0))
            throw InputError(t.source, 0, "'# cell2' must hold two positive lengths");
        Box b2 = d.box;
        if (t.find_meta("origin2")) {
            auto o2 = t.meta_numbers("origin2", 2);
            b2.xlo = o2[0];
            b2.ylo = o2[1];
        }
        b2.xhi = b2.xlo + cell2[0];
        b2.yhi = b2.ylo + cell2[1];
        d.box2 = b2;
    }
    const std::size_t ci = t.column("id"), cx = t.column("x"), cy = t.column("y"), cu = t.column("u"),
                      cv = t.column("v");
    const auto cr = t.find_column("r");
    const std::size_t n = t.rows();
    if (n == 0) throw InputError(t.source, 0, "no grains");
    d.resize(n);
    d.has_radius = cr.has_value();
    const double lx = d.box.lx(), ly = d.box.ly();
    const double dlx = d.box2.lx() - lx, dly = d.box2.ly() - ly;
    for (std::size_t k = 0; k < n; ++k) {
        const double id = t.at(k, ci);
        if (id != std::floor(id) || std::abs(id) > 9007199254740992.0)
            throw InputError(t.source, t.row_line[k], "id is not an integer");
        // From 2^53 on, the text was rounded when read (9007199254740993 reads as ...992).
        if (std::abs(id) >= 9007199254740992.0)
            throw InputError(t.source, t.row_line[k], "id is too large to be read exactly (at most 2^53 - 1)");
        d.id[k] = static_cast<std::int64_t>(id);
        double x = t.at(k, cx), y = t.at(k, cy);
        std::int32_t nx = 0, ny = 0;
        wrap_coordinate(x, nx, d.box.xlo, lx);
        wrap_coordinate(y, ny, d.box.ylo, ly);
        d.x[k] = x;
        d.y[k] = y;
        // The copy moved into the cell by −h1·n moves by u − (h2 − h1)·n.
        d.u[k] = t.at(k, cu) - nx * dlx;
        d.v[k] = t.at(k, cv) - ny * dly;
        d.r[k] = cr ? t.at(k, *cr) : 0.0;
    }
    auto order = order_by_id(d.id);
    for (std::size_t k = 1; k < n; ++k)
        if (d.id[order[k]] == d.id[order[k - 1]])
            throw InputError(t.source, t.row_line[std::max(order[k], order[k - 1])],
                             "duplicate grain id " + std::to_string(d.id[order[k]]));
    return d;
}

DisplacementField read_displacements(const std::string& path, int threads)
{
    return displacements_from_table(io::read_table_parallel(path, threads));
}

} // namespace gran::strain
