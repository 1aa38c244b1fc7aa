#include "scaling/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/numbers.hpp"

namespace gran::scaling {

using cli::format_number;

Tag parse_tag(const std::string& text)
{
    auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw UsageError("--tag needs NAME=VALUE (got '" + text + "')");
    Tag t;
    t.name = text.substr(0, eq);
    if (t.name.find_first_of(" \t#") != std::string::npos)
        throw UsageError("--tag: invalid column name '" + t.name + "'");
    if (!io::parse_double(text.substr(eq + 1), t.value))
        throw UsageError("--tag " + t.name + ": '" + text.substr(eq + 1) + "' is not a finite number");
    return t;
}

bool is_structure_column(const std::string& name)
{
    return name == "level" || name == "W" || name == "L" || name == "ncells";
}

namespace {

/// Row index of each level of t, ascending by level.
std::map<double, std::size_t> level_rows(const io::Table& t)
{
    const std::size_t c = t.column("level");
    std::map<double, std::size_t> rows;
    for (std::size_t r = 0; r < t.rows(); ++r) {
        auto [it, fresh] = rows.emplace(t.at(r, c), r);
        if (!fresh)
            throw InputError(t.source, t.row_line[r],
                             "level " + format_number(t.at(r, c)) + " appears twice (first on line " +
                                 std::to_string(t.row_line[it->second]) + ")");
    }
    if (rows.empty()) throw InputError(t.source, 0, "no rows");
    return rows;
}

std::vector<std::string> value_names_of(const io::Table& t)
{
    std::vector<std::string> v;
    for (const auto& c : t.columns)
        if (!is_structure_column(c)) v.push_back(c);
    return v;
}

} // namespace

namespace {

/// The tables' values side by side, level by level: the one accumulation behind the
/// ensemble mean and the window spread.
struct Aligned {
    bool has_W = false;
    std::vector<std::string> value_names;             ///< in the first table's order
    std::vector<double> level;                        ///< ascending
    std::vector<std::vector<double>> L, W;            ///< [level][table]
    std::vector<std::vector<std::vector<double>>> x;  ///< [value][level][table]
};

/// Check every table against the first (the same value columns, W or not, the same
/// levels; throws InputError naming the first table that disagrees) and align them.
Aligned align_tables(const std::vector<io::Table>& tables)
{
    if (tables.empty()) throw Failure("no table given");
    const io::Table& first = tables.front();
    Aligned a;
    a.has_W = first.find_column("W").has_value();
    a.value_names = value_names_of(first);
    first.column("L");
    if (a.value_names.empty())
        throw InputError(first.source, first.header_line, "no value column (expected e.g. div or shear)");
    const auto levels0 = level_rows(first);

    // Column indices and level rows of every table, checked against the first.
    std::vector<std::vector<std::size_t>> cols(tables.size());
    std::vector<std::vector<std::size_t>> rows(tables.size());
    for (std::size_t s = 0; s < tables.size(); ++s) {
        const io::Table& t = tables[s];
        auto names = value_names_of(t);
        auto sorted = names, sorted0 = a.value_names;
        std::sort(sorted.begin(), sorted.end());
        std::sort(sorted0.begin(), sorted0.end());
        if (sorted != sorted0 || t.find_column("W").has_value() != a.has_W) {
            std::string x, y;
            for (const auto& c : first.columns) x += " " + c;
            for (const auto& c : t.columns) y += " " + c;
            throw InputError(t.source, t.header_line,
                             "columns differ from those of " + display_name(first.source) + " (" + y.substr(1) +
                                 " against " + x.substr(1) + ")");
        }
        for (const auto& v : a.value_names) cols[s].push_back(t.column(v));
        auto lv = level_rows(t);
        for (const auto& [level, r] : levels0)
            if (!lv.count(level))
                throw InputError(t.source, 0,
                                 "levels differ from those of " + display_name(first.source) + ": no level " +
                                     format_number(level));
        for (const auto& [level, r] : lv) {
            if (!levels0.count(level))
                throw InputError(t.source, t.row_line[r],
                                 "levels differ from those of " + display_name(first.source) + ": level " +
                                     format_number(level) + " is not in it");
            rows[s].push_back(r);
        }
    }

    const std::size_t nl = levels0.size(), nv = a.value_names.size(), nt = tables.size();
    a.L.assign(nl, std::vector<double>(nt));
    if (a.has_W) a.W.assign(nl, std::vector<double>(nt));
    a.x.assign(nv, std::vector<std::vector<double>>(nl, std::vector<double>(nt)));
    std::size_t k = 0;
    for (const auto& [level, r0] : levels0) {
        a.level.push_back(level);
        for (std::size_t s = 0; s < nt; ++s) {
            const io::Table& t = tables[s];
            a.L[k][s] = t.at(rows[s][k], t.column("L"));
            if (a.has_W) a.W[k][s] = t.at(rows[s][k], t.column("W"));
            for (std::size_t v = 0; v < nv; ++v) a.x[v][k][s] = t.at(rows[s][k], cols[s][v]);
        }
        ++k;
    }
    return a;
}

/// The mean of x[first, last) (their sum over their number) and the sum of the squared
/// deviations from it (two passes: the mean first, then the deviations; no cancellation).
struct Moments {
    double mean = 0, ss = 0;
};
Moments moments(const std::vector<double>& x, std::size_t first, std::size_t last)
{
    Moments m;
    double sum = 0;
    for (std::size_t s = first; s < last; ++s) sum += x[s];
    m.mean = sum / static_cast<double>(last - first);
    for (std::size_t s = first; s < last; ++s) m.ss += (x[s] - m.mean) * (x[s] - m.mean);
    return m;
}

/// The ensemble mean of the aligned tables first .. last - 1.
EnsembleMean mean_of(const Aligned& a, std::size_t first, std::size_t last)
{
    EnsembleMean m;
    m.n = last - first;
    m.has_W = a.has_W;
    m.value_names = a.value_names;
    m.level = a.level;
    const double n = static_cast<double>(m.n);
    m.mean.assign(m.value_names.size(), {});
    m.err.assign(m.value_names.size(), {});
    for (std::size_t k = 0; k < a.level.size(); ++k) {
        m.L.push_back(moments(a.L[k], first, last).mean);
        if (m.has_W) m.W.push_back(moments(a.W[k], first, last).mean);
        for (std::size_t v = 0; v < m.value_names.size(); ++v) {
            const Moments x = moments(a.x[v][k], first, last);
            m.mean[v].push_back(x.mean);
            // One sample has no ensemble error: 0, which the collapse fits refuse as a weight.
            m.err[v].push_back(m.n > 1 ? std::sqrt(x.ss / (n - 1) / n) : 0.0);
        }
    }
    return m;
}

} // namespace

EnsembleMean ensemble_mean(const std::vector<io::Table>& tables)
{
    return mean_of(align_tables(tables), 0, tables.size());
}

namespace {

void check_tag_names(const std::vector<std::string>& columns, const std::vector<Tag>& tags)
{
    for (std::size_t a = 0; a < tags.size(); ++a) {
        if (std::find(columns.begin(), columns.end(), tags[a].name) != columns.end())
            throw UsageError("--tag " + tags[a].name + ": the table already has a column of that name");
        for (std::size_t b = 0; b < a; ++b)
            if (tags[a].name == tags[b].name) throw UsageError("--tag " + tags[a].name + " given twice");
    }
}

} // namespace

void write_ensemble_mean(std::ostream& out, const EnsembleMean& m, const std::vector<Tag>& tags)
{
    std::vector<std::string> columns{"level"};
    if (m.has_W) columns.push_back("W");
    columns.push_back("L");
    for (const auto& v : m.value_names) {
        columns.push_back(v);
        columns.push_back(v + "_err");
    }
    columns.push_back("n");
    check_tag_names(columns, tags);
    for (const auto& t : tags) columns.push_back(t.name);
    io::TableWriter w(out, columns);
    std::vector<double> row;
    for (std::size_t k = 0; k < m.level.size(); ++k) {
        row.clear();
        row.push_back(m.level[k]);
        if (m.has_W) row.push_back(m.W[k]);
        row.push_back(m.L[k]);
        for (std::size_t v = 0; v < m.value_names.size(); ++v) {
            row.push_back(m.mean[v][k]);
            row.push_back(m.err[v][k]);
        }
        row.push_back(static_cast<double>(m.n));
        for (const auto& t : tags) row.push_back(t.value);
        w.row(row);
    }
    w.finish();
}

void write_per_sample(std::ostream& out, const std::vector<io::Table>& tables, const EnsembleMean& m,
                      const std::vector<Tag>& tags)
{
    std::vector<std::string> columns{"sample", "level"};
    if (m.has_W) columns.push_back("W");
    columns.push_back("L");
    for (const auto& v : m.value_names) columns.push_back(v);
    check_tag_names(columns, tags);
    for (const auto& t : tags) columns.push_back(t.name);
    io::TableWriter w(out, columns);
    std::vector<double> row;
    for (std::size_t s = 0; s < tables.size(); ++s) {
        const io::Table& t = tables[s];
        auto rows = level_rows(t);
        for (const auto& [level, r] : rows) {
            row.clear();
            row.push_back(static_cast<double>(s + 1));
            row.push_back(level);
            if (m.has_W) row.push_back(t.at(r, t.column("W")));
            row.push_back(t.at(r, t.column("L")));
            for (const auto& v : m.value_names) row.push_back(t.at(r, t.column(v)));
            for (const auto& tg : tags) row.push_back(tg.value);
            w.row(row);
        }
    }
    w.finish();
}

WindowSpread window_spread(const std::vector<io::Table>& tables, std::size_t windows)
{
    if (windows < 2) throw UsageError("--windows must be at least 2");
    if (tables.empty() || tables.size() % windows != 0)
        throw UsageError("--windows " + std::to_string(windows) + ": " + std::to_string(tables.size()) +
                         " tables are not a whole number of samples of that many windows");
    WindowSpread w;
    w.windows = windows;
    w.samples = tables.size() / windows;
    // The same checks as the ensemble mean (same columns and levels), over every table.
    const Aligned a = align_tables(tables);
    const EnsembleMean all = mean_of(a, 0, tables.size());
    w.value_names = all.value_names;
    w.level = all.level;
    w.L = all.L;
    w.W = all.W;
    w.has_W = all.has_W;
    const std::size_t nv = w.value_names.size(), nl = w.level.size();
    std::vector<std::vector<double>> ss(nv, std::vector<double>(nl, 0.0)), lag(nv, std::vector<double>(nl, 0.0)),
        dev2(nv, std::vector<double>(nl, 0.0));
    const double K = static_cast<double>(windows);
    for (std::size_t s = 0; s < w.samples; ++s) {
        const std::size_t first = s * windows, last = (s + 1) * windows;
        const EnsembleMean m = mean_of(a, first, last);
        // The sample's table: level [W] L X..., the means over its windows.
        io::Table t;
        t.source = tables[first].source;
        t.columns = {"level"};
        if (m.has_W) t.columns.push_back("W");
        t.columns.push_back("L");
        for (const auto& v : w.value_names) t.columns.push_back(v);
        for (std::size_t k = 0; k < nl; ++k) {
            t.values.push_back(m.level[k]);
            if (m.has_W) t.values.push_back(m.W[k]);
            t.values.push_back(m.L[k]);
            for (std::size_t v = 0; v < nv; ++v) t.values.push_back(m.mean[v][k]);
            t.row_line.push_back(k + 1);
        }
        t.header_line = 0;
        w.per_sample.push_back(std::move(t));
        // Each window's values, in the order given: their spread about the sample's mean.
        for (std::size_t v = 0; v < nv; ++v)
            for (std::size_t k = 0; k < nl; ++k) {
                const std::vector<double>& x = a.x[v][k];
                const Moments mo = moments(x, first, last);
                double lg = 0;
                for (std::size_t i = first; i + 1 < last; ++i) lg += (x[i] - mo.mean) * (x[i + 1] - mo.mean);
                ss[v][k] += mo.ss / (K - 1);
                dev2[v][k] += mo.ss;
                lag[v][k] += lg;
            }
    }
    // The value columns of the per-sample tables are in the first table's order.
    w.wsd.assign(nv, std::vector<double>(nl));
    w.wrel.assign(nv, std::vector<double>(nl));
    w.wlag1.assign(nv, std::vector<double>(nl));
    for (std::size_t v = 0; v < nv; ++v)
        for (std::size_t k = 0; k < nl; ++k) {
            w.wsd[v][k] = std::sqrt(ss[v][k] / static_cast<double>(w.samples));
            const double mean = all.mean[v][k];
            w.wrel[v][k] = mean != 0 ? w.wsd[v][k] / std::abs(mean) : 0.0;
            w.wlag1[v][k] = dev2[v][k] > 0 ? lag[v][k] / dev2[v][k] : 0.0;
        }
    return w;
}

void write_window_spread(std::ostream& out, const WindowSpread& w, const std::vector<Tag>& tags)
{
    std::vector<std::string> columns{"level"};
    if (w.has_W) columns.push_back("W");
    columns.push_back("L");
    for (const auto& v : w.value_names) {
        columns.push_back(v + "_wsd");
        columns.push_back(v + "_wrel");
        columns.push_back(v + "_wlag1");
    }
    columns.push_back("windows");
    columns.push_back("samples");
    check_tag_names(columns, tags);
    for (const auto& t : tags) columns.push_back(t.name);
    io::TableWriter out_w(out, columns);
    std::vector<double> row;
    for (std::size_t k = 0; k < w.level.size(); ++k) {
        row.clear();
        row.push_back(w.level[k]);
        if (w.has_W) row.push_back(w.W[k]);
        row.push_back(w.L[k]);
        for (std::size_t v = 0; v < w.value_names.size(); ++v) {
            row.push_back(w.wsd[v][k]);
            row.push_back(w.wrel[v][k]);
            row.push_back(w.wlag1[v][k]);
        }
        row.push_back(static_cast<double>(w.windows));
        row.push_back(static_cast<double>(w.samples));
        for (const auto& t : tags) row.push_back(t.value);
        out_w.row(row);
    }
    out_w.finish();
}

} // namespace gran::scaling
