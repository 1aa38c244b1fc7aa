// Multi-threaded reading and writing of large text tables, with results identical
// to parse_table and TableWriter (same values, same text, same error messages).
#pragma once
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "io/table.hpp"

namespace gran::io {

/// parse_table, with the data rows split at line boundaries into chunks parsed by
/// threads (threads <= 0: one per core, at most 8). Same result and same errors
/// (with the same line numbers) as parse_table.
Table parse_table_parallel(std::string_view text, const std::string& source, int threads = 0);
/// read_all + parse_table_parallel.
Table read_table_parallel(const std::string& path, int threads = 0);

/// Write the rows of a table whose metadata and header were already written (for
/// example by a TableWriter with no rows, then finish()). fill(row, values) stores
/// the columns.size() values of one row. Rows are formatted by threads into
/// chunks written in order: the text is exactly what TableWriter::row would write,
/// and a non-finite value throws the same Failure (rows before it may have been
/// written, as with TableWriter). fill runs on several threads and must not throw.
void write_rows_parallel(std::ostream& out, const std::vector<std::string>& columns, std::size_t rows,
                         const std::function<void(std::size_t, double*)>& fill, int threads = 0);

} // namespace gran::io
