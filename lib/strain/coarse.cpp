#include "strain/coarse.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/random.hpp"

namespace gran::strain {

FieldSet parse_fields(const std::string& list)
{
    FieldSet f{false, false};
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t end = list.find(',', start);
        if (end == std::string::npos) end = list.size();
        const std::string name = list.substr(start, end - start);
        if (name == "div") f.div = true;
        else if (name == "shear") f.shear = true;
        else throw UsageError("--fields: unknown field '" + name + "' (known: div, shear)");
        start = end + 1;
    }
    return f;
}

int default_max_level(std::size_t triangles)
{
    int k = 0;
    while (k < max_level_limit && (std::size_t{1} << (2 * (k + 1))) <= triangles) ++k;
    return k;
}

namespace {

/// Area-weighted sums per cell of the finest level: A = Σa, and the sums of a times
/// the linear combinations the invariants need (tr G; the two shear components).
struct CellSums {
    int level = 0;
    std::size_t side = 1;
    std::vector<double> area, div, s1, s2;
    std::vector<std::uint32_t> count;

    void resize(int k, const FieldSet& fields)
    {
        level = k;
        side = std::size_t{1} << k;
        const std::size_t n = side * side;
        area.assign(n, 0.0);
        count.assign(n, 0);
        div.assign(fields.div ? n : 0, 0.0);
        s1.assign(fields.shear ? n : 0, 0.0);
        s2.assign(fields.shear ? n : 0, 0.0);
    }
    /// The level above: each cell the sum of its four children.
    CellSums parent(const FieldSet& fields) const
    {
        CellSums p;
        p.resize(level - 1, fields);
        for (std::size_t y = 0; y < side; ++y)
            for (std::size_t x = 0; x < side; ++x) {
                const std::size_t c = y * side + x, q = (y / 2) * p.side + x / 2;
                p.area[q] += area[c];
                p.count[q] += count[c];
                if (fields.div) p.div[q] += div[c];
                if (fields.shear) {
                    p.s1[q] += s1[c];
                    p.s2[q] += s2[c];
                }
            }
        return p;
    }
};

std::size_t cell_of(double c, double lo, double length, std::size_t side)
{
    double s = (c - lo) / length;
    s -= std::floor(s); // periodic: a centroid outside the cell belongs to its image's cell
    auto k = static_cast<std::size_t>(s * static_cast<double>(side));
    return k < side ? k : side - 1;
}

CellSums accumulate(const TriangleField& f, const FieldSet& fields, int level)
{
    CellSums s;
    s.resize(level, fields);
    const double lx = f.box.lx(), ly = f.box.ly();
    for (std::size_t t = 0; t < f.size(); ++t) {
        const std::size_t c = cell_of(f.cy[t], f.box.ylo, ly, s.side) * s.side + cell_of(f.cx[t], f.box.xlo, lx, s.side);
        const double a = f.area[t];
        const Gradient& g = f.grad[t];
        s.area[c] += a;
        s.count[c] += 1;
        if (fields.div) s.div[c] += a * (g.dudx + g.dvdy);
        if (fields.shear) {
            s.s1[c] += a * (g.dudx - g.dvdy);
            s.s2[c] += a * (g.dudy + g.dvdx);
        }
    }
    return s;
}

ScaleRow summarize(const CellSums& s, const FieldSet& fields, double lx)
{
    ScaleRow row;
    row.level = s.level;
    row.W = lx / static_cast<double>(s.side);
    double sum_l = 0, sum_div = 0, sum_shear = 0;
    std::size_t n = 0;
    for (std::size_t c = 0; c < s.area.size(); ++c) {
        const double a = s.area[c];
        if (s.count[c] == 0 || !(a > 0)) continue;
        ++n;
        sum_l += std::sqrt(a);
        if (fields.div) sum_div += std::abs(s.div[c] / a);
        if (fields.shear) sum_shear += std::hypot(s.s1[c] / a, s.s2[c] / a);
    }
    row.ncells = n;
    if (n) {
        row.L = sum_l / static_cast<double>(n);
        row.div = sum_div / static_cast<double>(n);
        row.shear = sum_shear / static_cast<double>(n);
    }
    return row;
}

} // namespace

std::vector<ScaleRow> coarse_grain(const TriangleField& f, const FieldSet& fields, int max_level)
{
    if (max_level < 0 || max_level > max_level_limit)
        throw UsageError("the deepest level must be between 0 and " + std::to_string(max_level_limit));
    std::vector<ScaleRow> rows(static_cast<std::size_t>(max_level) + 2);
    // Mesh row: every triangle its own cell.
    ScaleRow& mesh = rows[0];
    mesh.level = -1;
    double sum_l = 0, sum_div = 0, sum_shear = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
        if (!(f.area[t] > 0)) continue;
        ++mesh.ncells;
        sum_l += std::sqrt(f.area[t]);
        if (fields.div) sum_div += std::abs(divergence(f.grad[t]));
        if (fields.shear) sum_shear += shear(f.grad[t]);
    }
    if (mesh.ncells) {
        const double n = static_cast<double>(mesh.ncells);
        mesh.L = sum_l / n;
        mesh.div = sum_div / n;
        mesh.shear = sum_shear / n;
    }
    CellSums s = accumulate(f, fields, max_level);
    for (int k = max_level;; --k) {
        rows[static_cast<std::size_t>(k) + 1] = summarize(s, fields, f.box.lx());
        if (k == 0) break;
        s = s.parent(fields);
    }
    return rows;
}

std::vector<CellValue> cell_map(const TriangleField& f, const FieldSet& fields, int level)
{
    if (level < 0 || level > max_level_limit)
        throw UsageError("--map-level must be between 0 and " + std::to_string(max_level_limit));
    const CellSums s = accumulate(f, fields, level);
    const double wx = f.box.lx() / static_cast<double>(s.side), wy = f.box.ly() / static_cast<double>(s.side);
    std::vector<CellValue> out;
    for (std::size_t y = 0; y < s.side; ++y)
        for (std::size_t x = 0; x < s.side; ++x) {
            const std::size_t c = y * s.side + x;
            const double a = s.area[c];
            if (s.count[c] == 0 || !(a > 0)) continue;
            CellValue v{};
            v.cx = f.box.xlo + (static_cast<double>(x) + 0.5) * wx;
            v.cy = f.box.ylo + (static_cast<double>(y) + 0.5) * wy;
            v.L = std::sqrt(a);
            if (fields.div) {
                v.div = s.div[c] / a;
                v.absdiv = std::abs(v.div);
            }
            if (fields.shear) v.shear = std::hypot(s.s1[c] / a, s.s2[c] / a);
            out.push_back(v);
        }
    return out;
}

void shuffle_gradients(TriangleField& f, std::uint64_t seed)
{
    Random rng(seed);
    rng.shuffle(f.grad);
}

Gradient mean_gradient(const TriangleField& f)
{
    // Long double sums: the fluctuation of an affine field must come out at rounding level.
    long double a = 0, xx = 0, xy = 0, yx = 0, yy = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
        const long double w = f.area[t];
        const Gradient& g = f.grad[t];
        a += w;
        xx += w * g.dudx;
        xy += w * g.dudy;
        yx += w * g.dvdx;
        yy += w * g.dvdy;
    }
    if (!(a > 0)) return {};
    return {static_cast<double>(xx / a), static_cast<double>(xy / a), static_cast<double>(yx / a),
            static_cast<double>(yy / a)};
}

Gradient subtract_mean_gradient(TriangleField& f)
{
    const Gradient m = mean_gradient(f);
    for (auto& g : f.grad) {
        g.dudx -= m.dudx;
        g.dudy -= m.dudy;
        g.dvdx -= m.dvdx;
        g.dvdy -= m.dvdy;
    }
    return m;
}

void drop_whole_cell(std::vector<ScaleRow>& rows)
{
    std::erase_if(rows, [](const ScaleRow& r) { return r.level == 0; });
}

Gradient cell_gradient(const TriangleField& f)
{
    return {f.box2.lx() / f.box.lx() - 1, 0, 0, f.box2.ly() / f.box.ly() - 1};
}

std::vector<ScaleRow> coarse_grain_shuffled(const TriangleField& f, const FieldSet& fields, int max_level,
                                            std::uint64_t seed, int count, bool subtract_mean)
{
    if (count < 1) throw UsageError("the number of shuffles must be at least 1");
    std::vector<ScaleRow> mean;
    TriangleField g = f;
    for (int k = 0; k < count; ++k) {
        g.grad = f.grad;
        shuffle_gradients(g, seed + static_cast<std::uint64_t>(k));
        if (subtract_mean) subtract_mean_gradient(g);
        auto rows = coarse_grain(g, fields, max_level);
        if (k == 0) {
            mean = rows;
            continue;
        }
        for (std::size_t r = 0; r < rows.size(); ++r) {
            mean[r].div += rows[r].div;
            mean[r].shear += rows[r].shear;
        }
    }
    for (auto& r : mean) {
        r.div /= count;
        r.shear /= count;
    }
    return mean;
}

void write_scale_table(std::ostream& out, const std::vector<ScaleRow>& rows, const FieldSet& fields,
                       const Box& box, const std::uint64_t* shuffle_seed, int shuffles)
{
    ScaleTableNotes notes;
    notes.shuffle_seed = shuffle_seed;
    notes.shuffles = shuffles;
    write_scale_table(out, rows, fields, box, notes);
}

void write_scale_table(std::ostream& out, const std::vector<ScaleRow>& rows, const FieldSet& fields,
                       const Box& box, const ScaleTableNotes& notes)
{
    const std::uint64_t* shuffle_seed = notes.shuffle_seed;
    const int shuffles = notes.shuffles;
    std::vector<std::string> cols{"level", "W", "L", "ncells"};
    if (fields.div) cols.emplace_back("div");
    if (fields.shear) cols.emplace_back("shear");
    io::TableWriter w(out, cols);
    w.meta("cell", std::vector<double>{box.lx(), box.ly()});
    w.meta("origin", std::vector<double>{box.xlo, box.ylo});
    if (shuffle_seed) w.meta("shuffle", std::to_string(*shuffle_seed));
    if (shuffle_seed && shuffles > 1) w.meta("shuffles", std::to_string(shuffles));
    auto gradient_meta = [&](const char* key, const Gradient& g) {
        w.meta(key, std::vector<double>{g.dudx, g.dudy, g.dvdx, g.dvdy});
    };
    if (notes.subtracted) {
        w.meta("subtract", "mean");
        gradient_meta("subtracted", *notes.subtracted);
    }
    if (notes.cell_strain) gradient_meta("cell_strain", *notes.cell_strain);
    for (const auto& r : rows) {
        std::vector<double> v{static_cast<double>(r.level), r.W, r.L, static_cast<double>(r.ncells)};
        if (fields.div) v.push_back(r.div);
        if (fields.shear) v.push_back(r.shear);
        w.row(v);
    }
    w.finish();
}

void write_cell_map(std::ostream& out, const std::vector<CellValue>& cells, const FieldSet& fields,
                    const Box& box, int level)
{
    std::vector<std::string> cols{"cx", "cy", "L"};
    if (fields.div) {
        cols.emplace_back("div");
        cols.emplace_back("absdiv");
    }
    if (fields.shear) cols.emplace_back("shear");
    io::TableWriter w(out, cols);
    const double side = std::ldexp(1.0, level);
    w.meta("cell", std::vector<double>{box.lx(), box.ly()});
    w.meta("origin", std::vector<double>{box.xlo, box.ylo});
    w.meta("level", std::vector<double>{static_cast<double>(level)});
    w.meta("cellsize", std::vector<double>{box.lx() / side, box.ly() / side});
    std::vector<double> v;
    for (const auto& c : cells) {
        v = {c.cx, c.cy, c.L};
        if (fields.div) {
            v.push_back(c.div);
            v.push_back(c.absdiv);
        }
        if (fields.shear) v.push_back(c.shear);
        w.row(v);
    }
    w.finish();
}

} // namespace gran::strain
