#include "scaling/curves.hpp"

#include <algorithm>
#include <cmath>

#include "core/cli.hpp"
#include "core/error.hpp"

namespace gran::scaling {

using cli::format_number;

std::size_t CurveSet::point_count() const
{
    std::size_t n = 0;
    for (const auto& c : curves) n += c.points.size();
    return n;
}

std::vector<std::string> value_columns(const io::Table& t)
{
    std::vector<std::string> out;
    for (const auto& c : t.columns)
        if (c.size() > 4 && c.compare(c.size() - 4, 4, "_err") == 0) continue;
        else if (t.find_column(c + "_err")) out.push_back(c);
    return out;
}

std::string default_value_column(const io::Table& t)
{
    auto v = value_columns(t);
    if (v.size() == 1) return v[0];
    if (v.empty())
        throw InputError(t.source, t.header_line,
                         "no value column with a matching _err column (expected e.g. 'shear shear_err')");
    std::string list;
    for (const auto& c : v) list += (list.empty() ? "" : ", ") + c;
    throw UsageError("the table has several value columns (" + list + "): choose one with --y");
}

CurveSet read_curves(const io::Table& t, const std::string& column)
{
    CurveSet set;
    set.source = t.source;
    set.column = column;
    const std::size_t c_eps = t.column("eps1"), c_L = t.column("L"), c_y = t.column(column),
                      c_e = t.column(column + "_err");
    const auto c_W = t.find_column("W");
    const auto c_level = t.find_column("level");
    set.has_level = c_level.has_value();
    struct Row { double eps1; Point p; };
    std::vector<Row> rows;
    rows.reserve(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
        Point p;
        p.L = t.at(r, c_L);
        p.y = t.at(r, c_y);
        p.yerr = t.at(r, c_e);
        p.level = c_level ? t.at(r, *c_level) : 0;
        p.mesh = c_W && t.at(r, *c_W) == 0;
        p.line = t.row_line[r];
        if (!(p.L > 0)) throw InputError(t.source, p.line, "L must be positive (got " + format_number(p.L) + ")");
        if (p.yerr < 0)
            throw InputError(t.source, p.line, "'" + column + "_err' is negative (" + format_number(p.yerr) + ")");
        rows.push_back({t.at(r, c_eps), p});
    }
    // Sort by (eps1, L) so that everything downstream is independent of the row order.
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
        return a.eps1 != b.eps1 ? a.eps1 < b.eps1 : a.p.L < b.p.L;
    });
    for (std::size_t r = 0; r < rows.size(); ++r) {
        if (set.curves.empty() || set.curves.back().eps1 != rows[r].eps1) set.curves.push_back({rows[r].eps1, {}});
        auto& pts = set.curves.back().points;
        if (!pts.empty() && pts.back().L == rows[r].p.L)
            throw InputError(t.source, std::max(pts.back().line, rows[r].p.line),
                             "two rows with eps1 " + format_number(rows[r].eps1) + " and L " +
                                 format_number(rows[r].p.L) + " (the other on line " +
                                 std::to_string(std::min(pts.back().line, rows[r].p.line)) + ")");
        pts.push_back(rows[r].p);
    }
    for (auto& c : set.curves) {
        if (c_W) {
            std::size_t meshes = 0;
            for (const auto& p : c.points) meshes += p.mesh;
            if (meshes != 1)
                throw InputError(t.source, c.points.front().line,
                                 "the curve at eps1 " + format_number(c.eps1) + " has " +
                                     std::to_string(meshes) + " mesh rows (W = 0); expected one");
        } else {
            c.points.front().mesh = true;
        }
    }
    return set;
}

void normalize_by_mesh(CurveSet& set)
{
    for (auto& c : set.curves) {
        auto mesh = std::find_if(c.points.begin(), c.points.end(), [](const Point& p) { return p.mesh; });
        if (mesh == c.points.end())
            throw InputError(set.source, c.points.front().line,
                             "the curve at eps1 " + format_number(c.eps1) + " has no mesh row");
        const double y0 = mesh->y;
        if (!(y0 > 0))
            throw InputError(set.source, mesh->line,
                             "cannot normalise by a mesh value that is not positive (" + set.column + " = " +
                                 format_number(y0) + ")");
        c.norm_err = mesh->yerr / y0;
        for (auto& p : c.points) {
            p.y /= y0;
            p.yerr /= y0;
        }
    }
}

std::vector<Curve> exclude_curves(CurveSet& set, const std::vector<double>& exclude, double max_eps)
{
    std::vector<Curve> kept, dropped;
    for (auto& c : set.curves) {
        bool out = c.eps1 > max_eps;
        for (double e : exclude) out = out || std::abs(c.eps1 - e) <= 1e-9 * std::max(std::abs(e), 1e-300);
        (out ? dropped : kept).push_back(std::move(c));
    }
    set.curves = std::move(kept);
    return dropped;
}

void require_positive_values(const CurveSet& set, bool need_errors)
{
    for (const auto& c : set.curves)
        for (const auto& p : c.points) {
            if (!(p.y > 0))
                throw InputError(set.source, p.line,
                                 "'" + set.column + "' must be positive on a log axis (got " +
                                     format_number(p.y) + ")");
            if (need_errors && !(p.yerr > 0))
                throw InputError(set.source, p.line,
                                 "'" + set.column + "_err' must be positive to weight the fit (got " +
                                     format_number(p.yerr) + ")");
        }
}

} // namespace gran::scaling

namespace gran::scaling {

Prepared prepare_curves(CurveSet raw, const Preparation& how)
{
    Prepared out;
    if (how.normalize) normalize_by_mesh(raw);
    // The small scales are left out after the normalisation, which still divides by
    // the mesh-scale value (a fit "from 2 D_max on" keeps the mesh as its reference).
    if (how.l_min > 0)
        for (auto& c : raw.curves)
            std::erase_if(c.points, [&](const auto& p) { return p.L < how.l_min; });
    out.excluded = exclude_curves(raw, how.exclude, how.max_eps);
    require_positive_values(raw);
    out.fit = std::move(raw);
    return out;
}

} // namespace gran::scaling
