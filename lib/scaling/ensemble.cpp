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

EnsembleMean ensemble_mean(const std::vector<io::Table>& tables)
{
    if (tables.empty()) throw Failure("no table given");
    const io::Table& first = tables.front();
    EnsembleMean m;
    m.n = tables.size();
    m.has_W = first.find_column("W").has_value();
    m.value_names = value_names_of(first);
    first.column("L");
    if (m.value_names.empty())
        throw InputError(first.source, first.header_line, "no value column (expected e.g. div or shear)");
    const auto levels0 = level_rows(first);

    // Column indices and level rows of every table, checked against the first.
    std::vector<std::vector<std::size_t>> cols(tables.size());
    std::vector<std::vector<std::size_t>> rows(tables.size());
    for (std::size_t s = 0; s < tables.size(); ++s) {
        const io::Table& t = tables[s];
        auto names = value_names_of(t);
        auto sorted = names, sorted0 = m.value_names;
        std::sort(sorted.begin(), sorted.end());
        std::sort(sorted0.begin(), sorted0.end());
        if (sorted != sorted0 || t.find_column("W").has_value() != m.has_W) {
            std::string a, b;
            for (const auto& c : first.columns) a += " " + c;
            for (const auto& c : t.columns) b += " " + c;
            throw InputError(t.source, t.header_line,
                             "columns differ from those of " + display_name(first.source) + " (" + b.substr(1) +
                                 " against " + a.substr(1) + ")");
        }
        for (const auto& v : m.value_names) cols[s].push_back(t.column(v));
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

    const double n = static_cast<double>(m.n);
    auto mean_of = [&](auto value) {
        double sum = 0;
        for (std::size_t s = 0; s < tables.size(); ++s) sum += value(s);
        return sum / n;
    };
    std::size_t k = 0;
    m.mean.assign(m.value_names.size(), {});
    m.err.assign(m.value_names.size(), {});
    for (const auto& [level, r0] : levels0) {
        m.level.push_back(level);
        m.L.push_back(mean_of([&](std::size_t s) { return tables[s].at(rows[s][k], tables[s].column("L")); }));
        if (m.has_W)
            m.W.push_back(mean_of([&](std::size_t s) { return tables[s].at(rows[s][k], tables[s].column("W")); }));
        for (std::size_t v = 0; v < m.value_names.size(); ++v) {
            auto x = [&](std::size_t s) { return tables[s].at(rows[s][k], cols[s][v]); };
            const double mu = mean_of(x);
            // Two passes: the mean first, then the squared deviations (no cancellation).
            double ss = 0;
            for (std::size_t s = 0; s < tables.size(); ++s) ss += (x(s) - mu) * (x(s) - mu);
            m.mean[v].push_back(mu);
            // One sample has no ensemble error: 0, which the collapse fits refuse as a weight.
            m.err[v].push_back(m.n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0);
        }
        ++k;
    }
    return m;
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
    const EnsembleMean all = ensemble_mean(tables);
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
        const std::vector<io::Table> mine(tables.begin() + static_cast<std::ptrdiff_t>(s * windows),
                                          tables.begin() + static_cast<std::ptrdiff_t>((s + 1) * windows));
        const EnsembleMean m = ensemble_mean(mine);
        // m's value columns in w's order (a table may order its columns differently).
        std::vector<std::size_t> at(nv);
        for (std::size_t v = 0; v < nv; ++v)
            at[v] = static_cast<std::size_t>(
                std::find(m.value_names.begin(), m.value_names.end(), w.value_names[v]) - m.value_names.begin());
        // The sample's table: level [W] L X..., the means over its windows.
        io::Table t;
        t.source = mine.front().source;
        t.columns = {"level"};
        if (m.has_W) t.columns.push_back("W");
        t.columns.push_back("L");
        for (const auto& v : w.value_names) t.columns.push_back(v);
        for (std::size_t k = 0; k < nl; ++k) {
            t.values.push_back(m.level[k]);
            if (m.has_W) t.values.push_back(m.W[k]);
            t.values.push_back(m.L[k]);
            for (std::size_t v = 0; v < nv; ++v) t.values.push_back(m.mean[at[v]][k]);
            t.row_line.push_back(k + 1);
        }
        t.header_line = 0;
        w.per_sample.push_back(std::move(t));
        // Each window's values, in the order given.
        for (std::size_t v = 0; v < nv; ++v)
            for (std::size_t k = 0; k < nl; ++k) {
                const double level = m.level[k];
                std::vector<double> x;
                for (const auto& tab : mine) {
                    const std::size_t cl = tab.column("level"), cv = tab.column(w.value_names[v]);
                    for (std::size_t r = 0; r < tab.rows(); ++r)
                        if (tab.at(r, cl) == level) x.push_back(tab.at(r, cv));
                }
                const double mu = m.mean[at[v]][k];
                double sq = 0, lg = 0;
                for (std::size_t i = 0; i < x.size(); ++i) {
                    sq += (x[i] - mu) * (x[i] - mu);
                    if (i + 1 < x.size()) lg += (x[i] - mu) * (x[i + 1] - mu);
                }
                ss[v][k] += sq / (K - 1);
                dev2[v][k] += sq;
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
