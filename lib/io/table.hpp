// Whitespace-separated text tables: "# key value ..." metadata lines, one
// "# col1 col2 ..." header right above the data, columns looked up by name.
#pragma once
#include <cstddef>
#include <memory>
#include <streambuf>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gran::io {

struct Table {
    std::string source;                 ///< file name, for messages
    std::vector<std::string> columns;   ///< names from the header line
    std::size_t header_line = 0;        ///< line number of the header (1-based)
    /// Metadata lines before the header, in order: key and the remaining words.
    std::vector<std::pair<std::string, std::vector<std::string>>> meta;
    std::vector<double> values;         ///< row-major, rows() × columns.size()
    std::vector<std::size_t> row_line;  ///< the source line of each row

    std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
    double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }

    std::optional<std::size_t> find_column(std::string_view name) const;
    /// Index of a required column; throws InputError naming the header line.
    std::size_t column(std::string_view name) const;
    /// A copy of one column's values.
    std::vector<double> column_values(std::string_view name) const;

    /// Words of a metadata line "# key ...", or nullptr.
    const std::vector<std::string>* find_meta(std::string_view key) const;
    /// A metadata line with exactly count numbers; throws InputError if missing or malformed.
    std::vector<double> meta_numbers(std::string_view key, std::size_t count) const;
};

/// Parse a table from text. Repeated identical header lines (tables joined with cat)
/// are accepted; a different header after data, ragged rows, non-numbers, NaN or
/// Inf are rejected with InputError(source, line, ...).
Table parse_table(std::string_view text, const std::string& source);
/// Read and parse path ("-" = standard input).
Table read_table(const std::string& path);

/// A stream buffer that turns the text table written through it into CSV: metadata
/// lines dropped, the header (the last '#' line before the first row, or at the end of
/// a table without rows) written as one comma-separated row, spaces in rows turned into
/// commas, repeated headers (after rows) dropped. finish() writes a pending header.
class CsvBuffer : public std::streambuf {
public:
    explicit CsvBuffer(std::streambuf* dest) : m_dest(dest) {}
    void finish();

protected:
    int overflow(int c) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override;

private:
    void line(std::string_view l);
    void put(std::string_view s);
    std::streambuf* m_dest;
    std::string m_line, m_header, m_out;
    bool m_rows = false, m_header_done = false;
};

/// Streams a table: metadata first, then the header, then rows. Numbers are
/// written as the shortest text that reads back exactly; a non-finite value
/// throws Failure naming the row and column (nothing is printed as nan/inf).
/// With cli::table_format() csv, everything written to out while the writer lives
/// (rows from write_rows_parallel included) passes through a CsvBuffer.
class TableWriter {
public:
    TableWriter(std::ostream& out, std::vector<std::string> columns);
    ~TableWriter();
    /// A "# key v1 v2 ..." line; only before the first row.
    void meta(const std::string& key, const std::vector<double>& values);
    void meta(const std::string& key, const std::string& text);
    void row(const double* v);
    void row(std::initializer_list<double> v) { row(v.begin()); }
    void row(const std::vector<double>& v) { row(v.data()); }
    /// Write out what is buffered (also done by the destructor).
    void finish();
    std::size_t rows_written() const { return m_rows; }

private:
    void header();
    void flush_if_large();
    std::ostream& m_out;
    std::unique_ptr<CsvBuffer> m_csv;
    std::streambuf* m_dest = nullptr;  ///< out's own buffer while m_csv is installed
    std::vector<std::string> m_columns;
    std::string m_buffer;
    bool m_header_done = false;
    std::size_t m_rows = 0;
};

} // namespace gran::io
