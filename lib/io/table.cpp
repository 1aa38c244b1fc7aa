#include "io/table.hpp"

#include <cmath>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/input.hpp"
#include "io/numbers.hpp"

namespace gran::io {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// Split a line into words (spaces and tabs).
void split_words(std::string_view line, std::vector<std::string_view>& words)
{
    words.clear();
    std::size_t i = 0, n = line.size();
    while (i < n) {
        while (i < n && is_space(line[i])) ++i;
        std::size_t b = i;
        while (i < n && !is_space(line[i])) ++i;
        if (i > b) words.push_back(line.substr(b, i - b));
    }
}

std::string_view strip_comment_mark(std::string_view line)
{
    std::size_t i = 0;
    while (i < line.size() && is_space(line[i])) ++i;
    return line.substr(i + 1); // past '#'
}

} // namespace

std::optional<std::size_t> Table::find_column(std::string_view name) const
{
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c] == name) return c;
    return std::nullopt;
}

std::size_t Table::column(std::string_view name) const
{
    if (auto c = find_column(name)) return *c;
    throw InputError(source, header_line, "missing column '" + std::string(name) + "'");
}

std::vector<double> Table::column_values(std::string_view name) const
{
    std::size_t c = column(name), nc = columns.size(), nr = rows();
    std::vector<double> out(nr);
    for (std::size_t r = 0; r < nr; ++r) out[r] = values[r * nc + c];
    return out;
}

const std::vector<std::string>* Table::find_meta(std::string_view key) const
{
    for (const auto& m : meta)
        if (m.first == key) return &m.second;
    return nullptr;
}

std::vector<double> Table::meta_numbers(std::string_view key, std::size_t count) const
{
    const auto* words = find_meta(key);
    if (!words) throw InputError(source, 0, "missing metadata line '# " + std::string(key) + " ...'");
    std::vector<double> out(count);
    bool ok = words->size() == count;
    for (std::size_t i = 0; ok && i < count; ++i) ok = parse_double((*words)[i], out[i]);
    if (!ok)
        throw InputError(source, 0,
                         "metadata line '# " + std::string(key) + "' needs " + std::to_string(count) +
                             " finite number" + (count > 1 ? "s" : ""));
    return out;
}

Table parse_table(std::string_view text, const std::string& source)
{
    Table t;
    t.source = source;
    std::vector<std::string_view> words;
    // Comment lines seen since the last data row: the last of them is the header candidate.
    std::vector<std::pair<std::size_t, std::string_view>> pending;
    bool data_started = false;
    std::size_t line_no = 0, pos = 0;
    std::string_view header_text;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        ++line_no;
        if (line.size() > max_line_bytes) throw InputError(source, line_no, line_too_long_message);
        if (line.find('\0') != std::string_view::npos) throw InputError(source, line_no, nul_byte_message);
        split_words(line, words);
        if (words.empty()) continue;
        if (words[0][0] == '#') {
            pending.emplace_back(line_no, line);
            continue;
        }
        if (!pending.empty()) {
            auto [hline, htext] = pending.back();
            std::vector<std::string_view> hw;
            split_words(strip_comment_mark(htext), hw);
            if (!data_started) {
                for (std::size_t k = 0; k + 1 < pending.size(); ++k) {
                    std::vector<std::string_view> mw;
                    split_words(strip_comment_mark(pending[k].second), mw);
                    if (mw.empty()) continue;
                    std::vector<std::string> vals(mw.begin() + 1, mw.end());
                    t.meta.emplace_back(std::string(mw[0]), std::move(vals));
                }
                if (hw.empty()) throw InputError(source, hline, "empty column header line");
                for (auto w : hw) t.columns.emplace_back(w);
                for (std::size_t a = 0; a < t.columns.size(); ++a)
                    for (std::size_t b = a + 1; b < t.columns.size(); ++b)
                        if (t.columns[a] == t.columns[b])
                            throw InputError(source, hline, "column '" + t.columns[a] + "' named twice");
                t.header_line = hline;
                header_text = htext;
            } else {
                // A repeated header joins tables with cat; metadata lines above it must repeat
                // the first table's, or two different tables (two windows' triangles) would
                // pass for one.
                for (std::size_t k = 0; k + 1 < pending.size(); ++k) {
                    std::vector<std::string_view> mw;
                    split_words(strip_comment_mark(pending[k].second), mw);
                    if (mw.empty()) continue;
                    const auto* first = t.find_meta(mw[0]);
                    bool same = first && first->size() == mw.size() - 1;
                    for (std::size_t w = 1; same && w < mw.size(); ++w) same = (*first)[w - 1] == mw[w];
                    if (!same)
                        throw InputError(source, pending[k].first,
                                         "metadata '# " + std::string(mw[0]) +
                                             "' differs from the first table's: two different tables joined");
                }
                bool same = hw.size() == t.columns.size();
                for (std::size_t c = 0; same && c < hw.size(); ++c) same = hw[c] == t.columns[c];
                if (!same)
                    throw InputError(source, hline,
                                     "column header differs from the one on line " +
                                         std::to_string(t.header_line));
            }
            pending.clear();
        }
        if (t.columns.empty()) throw InputError(source, line_no, "data before any '# column ...' header line");
        data_started = true;
        if (words.size() != t.columns.size())
            throw InputError(source, line_no,
                             "expected " + std::to_string(t.columns.size()) + " columns, found " +
                                 std::to_string(words.size()));
        for (std::size_t c = 0; c < words.size(); ++c) {
            double v;
            if (!parse_double(words[c], v))
                throw InputError(source, line_no,
                                 "column '" + t.columns[c] + "': '" + std::string(words[c]) +
                                     "' is not a finite number");
            t.values.push_back(v);
        }
        t.row_line.push_back(line_no);
    }
    if (!data_started) {
        // A table with no rows: the last comment line is still its header.
        if (pending.empty()) throw InputError(source, 0, "empty input: no column header line");
        for (std::size_t k = 0; k + 1 < pending.size(); ++k) {
            std::vector<std::string_view> mw;
            split_words(strip_comment_mark(pending[k].second), mw);
            if (mw.empty()) continue;
            t.meta.emplace_back(std::string(mw[0]), std::vector<std::string>(mw.begin() + 1, mw.end()));
        }
        std::vector<std::string_view> hw;
        split_words(strip_comment_mark(pending.back().second), hw);
        for (auto w : hw) t.columns.emplace_back(w);
        t.header_line = pending.back().first;
    }
    return t;
}

Table read_table(const std::string& path) { return parse_table(read_all(path), path); }

void CsvBuffer::put(std::string_view s) { m_out.append(s); }

void CsvBuffer::line(std::string_view l)
{
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const std::size_t b = l.find_first_not_of(" \t");
    if (b == std::string_view::npos) return;
    l.remove_prefix(b);
    if (l[0] == '#') {
        if (!m_rows) m_header = std::string(l.substr(1)); // the last comment line before the rows
        return;                                           // metadata, or a repeated header
    }
    if (!m_header_done) finish();
    m_rows = true;
    std::string row(l);
    for (char& c : row)
        if (c == ' ' || c == '\t') c = ',';
    put(row);
    put("\n");
}

void CsvBuffer::finish()
{
    if (m_header_done) return;
    m_header_done = true;
    std::vector<std::string_view> words;
    split_words(m_header, words);
    for (std::size_t k = 0; k < words.size(); ++k) {
        if (k) put(",");
        put(words[k]);
    }
    put("\n");
    sync();
}

int CsvBuffer::overflow(int c)
{
    if (c == traits_type::eof()) return 0;
    const char ch = static_cast<char>(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
}

std::streamsize CsvBuffer::xsputn(const char* s, std::streamsize n)
{
    std::string_view in(s, static_cast<std::size_t>(n));
    while (!in.empty()) {
        const std::size_t nl = in.find('\n');
        if (nl == std::string_view::npos) {
            m_line.append(in);
            break;
        }
        m_line.append(in.substr(0, nl));
        line(m_line);
        m_line.clear();
        in.remove_prefix(nl + 1);
    }
    if (m_out.size() > (1u << 20)) sync();
    return n;
}

int CsvBuffer::sync()
{
    if (!m_out.empty()) {
        if (m_dest->sputn(m_out.data(), static_cast<std::streamsize>(m_out.size())) != static_cast<std::streamsize>(m_out.size()))
            return -1;
        m_out.clear();
    }
    return m_dest->pubsync();
}

TableWriter::TableWriter(std::ostream& out, std::vector<std::string> columns)
    : m_out(out), m_columns(std::move(columns))
{
    if (cli::table_format() == cli::TableFormat::csv) {
        m_csv = std::make_unique<CsvBuffer>(out.rdbuf());
        m_dest = out.rdbuf(m_csv.get());
    }
}

TableWriter::~TableWriter()
{
    // Never throw from a destructor; an unfinished writer simply drops its buffer
    // when unwinding, so an error never ends in a plausible-looking partial table.
    if (std::uncaught_exceptions() == 0) {
        header();
        m_out << m_buffer;
        if (m_csv) {
            m_csv->finish();
            m_csv->pubsync();
        }
    }
    if (m_csv) m_out.rdbuf(m_dest);
}

void TableWriter::meta(const std::string& key, const std::vector<double>& values)
{
    std::string line = "# " + key;
    for (double v : values) {
        if (!std::isfinite(v)) throw Failure("metadata '" + key + "' is not finite");
        line += ' ';
        append_number(line, v);
    }
    m_buffer += line + "\n";
}

void TableWriter::meta(const std::string& key, const std::string& text)
{
    m_buffer += "# " + key + (text.empty() ? "" : " " + text) + "\n";
}

void TableWriter::header()
{
    if (m_header_done) return;
    m_buffer += "#";
    for (const auto& c : m_columns) m_buffer += " " + c;
    m_buffer += "\n";
    m_header_done = true;
}

void TableWriter::row(const double* v)
{
    header();
    for (std::size_t c = 0; c < m_columns.size(); ++c) {
        if (!std::isfinite(v[c]))
            throw Failure("row " + std::to_string(m_rows + 1) + ", column '" + m_columns[c] +
                          "': value is not finite");
        if (c) m_buffer += ' ';
        append_number(m_buffer, v[c]);
    }
    m_buffer += '\n';
    ++m_rows;
    flush_if_large();
}

void TableWriter::flush_if_large()
{
    if (m_buffer.size() > (1u << 20)) {
        m_out << m_buffer;
        m_buffer.clear();
    }
}

void TableWriter::finish()
{
    header();
    m_out << m_buffer;
    m_buffer.clear();
}

} // namespace gran::io
