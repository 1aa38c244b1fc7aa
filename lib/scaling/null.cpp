#include "scaling/null.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"

namespace gran::scaling {

using cli::format_number;

namespace {

/// level -> row, ascending; throws InputError for a repeated level.
std::map<double, std::size_t> rows_by_level(const io::Table& t)
{
    const std::size_t c = t.column("level");
    std::map<double, std::size_t> rows;
    for (std::size_t r = 0; r < t.rows(); ++r)
        if (!rows.emplace(t.at(r, c), r).second)
            throw InputError(t.source, t.row_line[r], "level " + format_number(t.at(r, c)) + " appears twice");
    if (rows.empty()) throw InputError(t.source, 0, "no rows");
    return rows;
}

} // namespace

NullRatio null_ratio(const std::vector<io::Table>& measured, const std::vector<io::Table>& reshuffled,
                     int replicates, std::uint64_t seed)
{
    if (measured.empty()) throw Failure("no samples");
    if (measured.size() != reshuffled.size())
        throw UsageError("as many reshuffled tables as measured ones are needed (" + std::to_string(measured.size()) +
                         " against " + std::to_string(reshuffled.size()) + ")");
    const io::Table& first = measured.front();
    NullRatio out;
    out.n = measured.size();
    out.replicates = out.n > 1 ? replicates : 0;
    out.has_W = first.find_column("W").has_value();
    for (const auto& c : first.columns) {
        if (is_structure_column(c)) continue;
        bool everywhere = true;
        for (const auto* set : {&measured, &reshuffled})
            for (const auto& t : *set) everywhere = everywhere && t.find_column(c).has_value();
        if (everywhere) out.fields.push_back(c);
    }
    if (out.fields.empty())
        throw InputError(first.source, first.header_line, "no value column common to every table (e.g. div or shear)");
    const auto levels = rows_by_level(first);
    const std::size_t nl = levels.size(), nf = out.fields.size(), ns = out.n;
    // m[f][s][l], z[f][s][l]: the measured and reshuffled values.
    std::vector<std::vector<std::vector<double>>> m(nf, std::vector<std::vector<double>>(ns, std::vector<double>(nl)));
    auto z = m;
    out.L.assign(nl, 0.0);
    out.W.assign(nl, 0.0);
    for (std::size_t s = 0; s < ns; ++s) {
        const io::Table& a = measured[s];
        const io::Table& b = reshuffled[s];
        const auto ra = rows_by_level(a), rb = rows_by_level(b);
        for (const auto* t : {&a, &b}) {
            const auto& r = t == &a ? ra : rb;
            bool same = r.size() == nl;
            for (const auto& [level, row] : levels) same = same && r.count(level);
            if (!same) throw InputError(t->source, 0, "levels differ from those of " + display_name(first.source));
        }
        const std::size_t la = a.column("L"), lb = b.column("L");
        std::size_t l = 0;
        for (const auto& [level, row0] : levels) {
            const std::size_t i = ra.at(level), k = rb.at(level);
            if (std::abs(a.at(i, la) - b.at(k, lb)) > 1e-9 * std::abs(a.at(i, la)))
                throw InputError(b.source, b.row_line[k],
                                 "L differs from " + display_name(a.source) + " at level " + format_number(level) +
                                     ": not a reshuffle of the same triangles");
            out.L[l] += a.at(i, la) / double(ns);
            if (out.has_W) out.W[l] += a.at(i, a.column("W")) / double(ns);
            for (std::size_t f = 0; f < nf; ++f) {
                m[f][s][l] = a.at(i, a.column(out.fields[f]));
                z[f][s][l] = b.at(k, b.column(out.fields[f]));
            }
            ++l;
        }
    }
    for (const auto& [level, row] : levels) out.level.push_back(level);

    // R over a draw of samples (indices with repetitions).
    auto ratio = [&](std::size_t f, std::size_t l, const std::vector<std::size_t>& draw) {
        double num = 0, den = 0;
        for (std::size_t s : draw) {
            num += m[f][s][l];
            den += z[f][s][l];
        }
        return num / den;
    };
    std::vector<std::size_t> all(ns);
    for (std::size_t s = 0; s < ns; ++s) all[s] = s;
    out.ratio.assign(nf, std::vector<double>(nl));
    out.err.assign(nf, std::vector<double>(nl, 0.0));
    for (std::size_t f = 0; f < nf; ++f)
        for (std::size_t l = 0; l < nl; ++l) {
            double den = 0;
            for (std::size_t s = 0; s < ns; ++s) den += z[f][s][l];
            if (!(den > 0))
                throw Failure("the reshuffled " + out.fields[f] + " at level " + format_number(out.level[l]) +
                              " is not positive: no ratio");
            out.ratio[f][l] = ratio(f, l, all);
        }
    if (out.replicates > 0) {
        // The same draw for every field and level, so that levels stay correlated as they are.
        Random rng(seed);
        std::vector<std::vector<std::vector<double>>> rep(nf, std::vector<std::vector<double>>(nl));
        std::vector<std::size_t> draw(ns);
        for (int b = 0; b < out.replicates; ++b) {
            for (auto& s : draw) s = rng.below(ns);
            for (std::size_t f = 0; f < nf; ++f)
                for (std::size_t l = 0; l < nl; ++l) {
                    const double r = ratio(f, l, draw);
                    if (std::isfinite(r)) rep[f][l].push_back(r);  // a draw of zero-valued samples only
                }
        }
        for (std::size_t f = 0; f < nf; ++f)
            for (std::size_t l = 0; l < nl; ++l) {
                const auto& v = rep[f][l];
                if (v.size() < 2) continue;
                double mu = 0, s2 = 0;
                for (double x : v) mu += x;
                mu /= double(v.size());
                for (double x : v) s2 += (x - mu) * (x - mu);
                out.err[f][l] = std::sqrt(s2 / double(v.size() - 1));
            }
    }
    return out;
}

void write_null_ratio(std::ostream& out, const NullRatio& r, const std::vector<Tag>& tags)
{
    std::vector<std::string> cols{"level"};
    if (r.has_W) cols.emplace_back("W");
    cols.emplace_back("L");
    for (const auto& f : r.fields) {
        cols.push_back(f + "_ratio");
        cols.push_back(f + "_ratio_err");
    }
    cols.emplace_back("n");
    for (const auto& t : tags) cols.push_back(t.name);
    io::TableWriter w(out, cols);
    w.meta("bootstrap", std::vector<double>{double(r.replicates)});
    std::vector<double> row;
    for (std::size_t l = 0; l < r.level.size(); ++l) {
        row = {r.level[l]};
        if (r.has_W) row.push_back(r.W[l]);
        row.push_back(r.L[l]);
        for (std::size_t f = 0; f < r.fields.size(); ++f) {
            row.push_back(r.ratio[f][l]);
            row.push_back(r.err[f][l]);
        }
        row.push_back(double(r.n));
        for (const auto& t : tags) row.push_back(t.value);
        w.row(row);
    }
    w.finish();
}

NullSummary summarise(const NullRatio& r, std::size_t field)
{
    // The coarse-grained levels, by ascending L (from the finest cells up).
    std::vector<std::size_t> order;
    for (std::size_t l = 0; l < r.level.size(); ++l)
        if (r.level[l] >= 0) order.push_back(l);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return r.L[a] < r.L[b]; });
    NullSummary s;
    bool any = false;
    for (std::size_t k = 0; k < order.size(); ++k) {
        const std::size_t l = order[k];
        const double R = r.ratio[field][l], e = r.err[field][l];
        if (!any || R > s.max_ratio) {
            s.max_ratio = R;
            s.max_ratio_err = e;
            s.max_ratio_L = r.L[l];
            any = true;
        }
        if (!s.onset_L && r.n > 1 && R - 1 > 2 * e) {
            s.onset_L = r.L[l];
            // The level below: the next finer cells, or the mesh scale.
            double below = 0;
            if (k > 0) below = r.L[order[k - 1]];
            else
                for (std::size_t m = 0; m < r.level.size(); ++m)
                    if (r.level[m] < 0) below = r.L[m];
            s.onset_L_err = r.L[l] - below;
        }
    }
    return s;
}

void write_null_summary(std::ostream& out, const NullRatio& r, double length_unit)
{
    auto num = [](double v) { return io::to_text(v); };
    out << "# key value err\n";
    for (std::size_t f = 0; f < r.fields.size(); ++f) {
        const NullSummary s = summarise(r, f);
        const std::string& k = r.fields[f];
        out << k << "_max_ratio " << num(s.max_ratio) << " " << num(s.max_ratio_err) << "\n";
        out << k << "_max_ratio_L " << num(s.max_ratio_L / length_unit) << " 0\n";
        if (s.onset_L)
            out << k << "_onset_L " << num(*s.onset_L / length_unit) << " " << num(s.onset_L_err / length_unit) << "\n";
        else
            out << k << "_onset_L none none\n";
    }
}

} // namespace gran::scaling
