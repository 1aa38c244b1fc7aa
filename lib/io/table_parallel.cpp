#include "io/table_parallel.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <future>
#include <cmath>
#include <exception>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "io/input.hpp"
#include "io/numbers.hpp"

namespace gran::io {

namespace {

/// Chunks below this size are not worth a thread.
constexpr std::size_t min_chunk_bytes = 1 << 18;

bool blank(std::string_view line) { return line.find_first_not_of(" \t\r") == std::string_view::npos; }
bool comment(std::string_view line)
{
    auto p = line.find_first_not_of(" \t\r");
    return p != std::string_view::npos && line[p] == '#';
}

/// The line starting at pos (without its '\n') and the position after it.
std::string_view line_at(std::string_view text, std::size_t pos, std::size_t& next)
{
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    next = end + 1;
    return text.substr(pos, end - pos);
}

int thread_count(int threads)
{
    if (threads > 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? static_cast<int>(std::min(hw, 8u)) : 1;
}

/// Run body(0) .. body(n - 1), each on its own thread (the last on the caller's).
/// Plain threads rather than OpenMP: nothing spins after the work is done, which
/// matters when the tools of a pipe share the cores.
template <class F> void run_parallel(std::size_t n, F body)
{
    std::vector<std::thread> pool;
    pool.reserve(n);
    for (std::size_t k = 0; k + 1 < n; ++k) pool.emplace_back(body, k);
    if (n) body(n - 1);
    for (auto& t : pool) t.join();
}

} // namespace

Table parse_table_parallel(std::string_view text, const std::string& source, int threads)
{
    const int nt = std::min<int>(thread_count(threads), 64);
    if (nt <= 1 || text.size() < 2 * min_chunk_bytes) return parse_table(text, source);
    // The prefix: every line before the first data line (metadata and header).
    std::size_t pos = 0, next = 0, prefix_lines = 0;
    while (pos < text.size()) {
        std::string_view line = line_at(text, pos, next);
        if (!blank(line) && !comment(line)) break;
        pos = next;
        ++prefix_lines;
    }
    const std::size_t data_begin = pos;
    if (data_begin >= text.size() || prefix_lines == 0) return parse_table(text, source);
    // Split points: at a data line whose preceding line is a data line too, so that no
    // block of comment lines (a repeated header) is cut from the rows it belongs to.
    const int chunks = static_cast<int>(std::min<std::size_t>(nt, (text.size() - data_begin) / min_chunk_bytes));
    if (chunks <= 1) return parse_table(text, source);
    auto is_data = [](std::string_view line) { return !blank(line) && !comment(line); };
    std::vector<std::size_t> cut{data_begin};
    for (int c = 1; c < chunks; ++c) {
        const std::size_t target = data_begin + (text.size() - data_begin) * static_cast<std::size_t>(c) /
                                                    static_cast<std::size_t>(chunks);
        std::size_t s = text.find('\n', std::max(target, cut.back()));
        if (s == std::string_view::npos) break;
        ++s; // the start of a line; the line before it ends at s - 1
        const std::size_t b = s >= 2 ? text.rfind('\n', s - 2) : std::string_view::npos;
        const std::size_t prev_start = b == std::string_view::npos ? 0 : b + 1;
        bool prev_data = is_data(text.substr(prev_start, s - 1 - prev_start));
        std::size_t found = 0;
        while (s < text.size()) {
            std::size_t after;
            const bool data = is_data(line_at(text, s, after));
            if (data && prev_data) {
                found = s;
                break;
            }
            prev_data = data;
            s = after;
        }
        if (!found) break;
        cut.push_back(found);
    }
    cut.push_back(text.size());
    const std::size_t nchunks = cut.size() - 1;
    if (nchunks <= 1) return parse_table(text, source);
    // Line numbers: the first line of chunk c is line first_line[c] (1-based).
    std::vector<std::size_t> first_line(nchunks);
    first_line[0] = prefix_lines + 1;
    for (std::size_t c = 1; c < nchunks; ++c)
        first_line[c] = first_line[c - 1] +
                        static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(cut[c - 1]),
                                                            text.begin() + static_cast<std::ptrdiff_t>(cut[c]), '\n'));
    const std::string_view prefix = text.substr(0, data_begin);
    std::vector<Table> parts(nchunks);
    std::vector<std::exception_ptr> errors(nchunks);
    run_parallel(nchunks, [&](std::size_t c) {
        try {
            if (c == 0) {
                parts[c] = parse_table(text.substr(0, cut[1]), source);
            } else {
                std::string chunk;
                chunk.reserve(prefix.size() + (cut[c + 1] - cut[c]));
                chunk.append(prefix);
                chunk.append(text.substr(cut[c], cut[c + 1] - cut[c]));
                parts[c] = parse_table(chunk, source);
                // Prefix lines are numbered as in the original; chunk lines follow them.
                const std::size_t shift = first_line[c] - (prefix_lines + 1);
                for (auto& l : parts[c].row_line) l += shift;
            }
        } catch (const InputError& e) {
            const std::size_t shift = first_line[c] - (prefix_lines + 1);
            const std::size_t line = (c > 0 && e.line > prefix_lines) ? e.line + shift : e.line;
            errors[c] = std::make_exception_ptr(InputError(e.file, line, e.what()));
        } catch (...) {
            errors[c] = std::current_exception();
        }
    });
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
    Table t = std::move(parts[0]);
    std::size_t total = t.values.size(), rows = t.row_line.size();
    for (std::size_t c = 1; c < nchunks; ++c) {
        total += parts[c].values.size();
        rows += parts[c].row_line.size();
    }
    t.values.reserve(total);
    t.row_line.reserve(rows);
    for (std::size_t c = 1; c < nchunks; ++c) {
        t.values.insert(t.values.end(), parts[c].values.begin(), parts[c].values.end());
        t.row_line.insert(t.row_line.end(), parts[c].row_line.begin(), parts[c].row_line.end());
    }
    return t;
}

Table read_table_parallel(const std::string& path, int threads)
{
    const int nt = std::min(thread_count(threads), 64);
    if (nt <= 1) return read_table(path);
    // Streamed: chunks of rows are handed to parsing threads while the rest is still
    // being read, so parsing overlaps with the program writing into the pipe. Every byte
    // is looked at once, as it arrives (lines, NUL bytes, the line and size limits, the
    // places a chunk may be cut), so the reading is linear in the input.
    const bool is_stdin = path == "-";
    std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
    struct Task {
        std::future<Table> result;
        std::size_t first_line; ///< line number (1-based) of the chunk's first line
        bool with_prefix;       ///< parsed as prefix + chunk (every chunk but the first)
    };
    std::vector<Task> tasks;
    std::string pending, prefix;
    bool have_prefix = false, prefix_done = false;
    std::size_t prefix_lines = 0, next_line = 1;
    // Offsets are into the whole input; pending holds [consumed, consumed + pending.size()).
    std::size_t consumed = 0, scanned = 0, line_start = 0, line_no = 1, read_bytes = 0;
    std::size_t cut_candidate = 0; ///< start of the latest complete data line after a data line
    bool line_is_data = false, prev_data = false, line_marked = false;
    std::optional<InputError> stream_error; ///< a NUL byte, an overlong line, too large an input
    auto launch = [&](std::string chunk) {
        const bool with_prefix = !tasks.empty();
        const std::size_t lines = static_cast<std::size_t>(std::count(chunk.begin(), chunk.end(), '\n'));
        std::string text = with_prefix ? prefix + chunk : std::move(chunk);
        if (tasks.size() >= static_cast<std::size_t>(nt)) tasks[tasks.size() - static_cast<std::size_t>(nt)].result.wait();
        tasks.push_back({std::async(std::launch::async, [text = std::move(text), &path] { return parse_table(text, path); }),
                         next_line, with_prefix});
        next_line += lines;
    };
    std::vector<char> buf(1 << 16);
    std::size_t got;
    bool stop = false;
    while (!stop && (got = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
        read_bytes += got;
        if (read_bytes > max_input_bytes) {
            stream_error.emplace(path, 0, input_too_large_message);
            break;
        }
        pending.append(buf.data(), got);
        const std::size_t end = consumed + pending.size();
        for (std::size_t k = scanned; k < end; ++k) {
            const char c = pending[k - consumed];
            if (c == '\0') {
                stream_error.emplace(path, line_no, nul_byte_message);
                break;
            }
            if (!line_marked && c != ' ' && c != '\t' && c != '\r' && c != '\n') {
                line_marked = true;
                line_is_data = c != '#';
            }
            if (c != '\n') continue;
            if (k - line_start > max_line_bytes) {
                stream_error.emplace(path, line_no, line_too_long_message);
                break;
            }
            // The complete line [line_start, k), number line_no.
            if (!prefix_done) {
                if (line_is_data) {
                    // The prefix ends where the first data line starts.
                    prefix = pending.substr(0, line_start - consumed);
                    prefix_lines = line_no - 1;
                    have_prefix = prefix_lines > 0;
                    prefix_done = true;
                    if (!have_prefix) stop = true; // data before any header: let parse_table say so
                }
            } else if (line_is_data && prev_data) {
                cut_candidate = line_start;
            }
            prev_data = line_is_data;
            line_is_data = line_marked = false;
            line_start = k + 1;
            ++line_no;
            if (stop) break;
        }
        if (stream_error || stop) break;
        scanned = end;
        if (end - line_start > max_line_bytes) {
            stream_error.emplace(path, line_no, line_too_long_message);
            break;
        }
        // A cut starts a data line preceded by a data line (no block of comment lines is
        // separated from its rows), after the prefix for the first chunk.
        if (have_prefix && pending.size() >= min_chunk_bytes && cut_candidate > consumed &&
            (!tasks.empty() || cut_candidate - consumed > prefix.size())) {
            const std::size_t cut = cut_candidate - consumed;
            launch(pending.substr(0, cut));
            pending.erase(0, cut);
            consumed += cut;
        }
    }
    const bool failed = !stream_error && !stop && std::ferror(f);
    const int err = errno;
    if (!is_stdin) std::fclose(f);
    if (failed) throw InputError(path, 0, std::string("read error: ") + std::strerror(err));
    if (stop) {
        // The complete lines read so far hold the data line before any header.
        pending.resize(line_start - consumed);
        return parse_table(pending, path);
    }
    if (stream_error) {
        // Errors on the lines before it come first, as parse_table would report them: the
        // complete lines before the bad one are parsed (an error at line 0, such as an empty
        // table, is not one of them).
        pending.resize(std::min(pending.size(), line_start - consumed));
        if (!tasks.empty() || !pending.empty()) {
            if (!pending.empty()) launch(std::move(pending));
            for (auto& t : tasks) {
                const std::size_t shift = t.first_line - (prefix_lines + 1);
                try {
                    t.result.get();
                } catch (const InputError& e) {
                    if (e.line == 0) continue;
                    const std::size_t line = (t.with_prefix && e.line > prefix_lines) ? e.line + shift : e.line;
                    throw InputError(e.file, line, e.what());
                }
            }
        }
        throw *stream_error;
    }
    if (tasks.empty()) return parse_table(pending, path);
    if (!pending.empty()) launch(std::move(pending));

    std::vector<Table> parts;
    parts.reserve(tasks.size());
    for (auto& t : tasks) {
        const std::size_t shift = t.first_line - (prefix_lines + 1);
        try {
            parts.push_back(t.result.get());
        } catch (const InputError& e) {
            const std::size_t line = (t.with_prefix && e.line > prefix_lines) ? e.line + shift : e.line;
            throw InputError(e.file, line, e.what());
        }
        if (t.with_prefix)
            for (auto& l : parts.back().row_line) l += shift;
    }
    Table out = std::move(parts[0]);
    std::size_t total = out.values.size(), rows = out.row_line.size();
    for (std::size_t c = 1; c < parts.size(); ++c) {
        total += parts[c].values.size();
        rows += parts[c].row_line.size();
    }
    out.values.reserve(total);
    out.row_line.reserve(rows);
    for (std::size_t c = 1; c < parts.size(); ++c) {
        out.values.insert(out.values.end(), parts[c].values.begin(), parts[c].values.end());
        out.row_line.insert(out.row_line.end(), parts[c].row_line.begin(), parts[c].row_line.end());
    }
    return out;
}

void write_rows_parallel(std::ostream& out, const std::vector<std::string>& columns, std::size_t rows,
                         const std::function<void(std::size_t, double*)>& fill, int threads)
{
    const std::size_t nc = columns.size();
    const std::size_t per_chunk = 1024;
    const std::size_t nchunks = (rows + per_chunk - 1) / per_chunk;
    const int nt = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(thread_count(threads)), std::max<std::size_t>(nchunks, 1)));
    // Chunks are formatted in parallel a batch at a time and written in order, so memory
    // stays bounded; the first non-finite value (in row order) is reported.
    const std::size_t batch = static_cast<std::size_t>(nt);
    std::vector<std::string> text(batch);
    std::vector<std::size_t> bad_row(batch), bad_col(batch);
    for (std::size_t b0 = 0; b0 < nchunks; b0 += batch) {
        const std::size_t b1 = std::min(nchunks, b0 + batch);
        // Thread w formats chunks b0 + w, b0 + w + nt, ...
        run_parallel(static_cast<std::size_t>(nt), [&](std::size_t w) {
            std::vector<double> v(nc);
            for (std::size_t c = b0 + w; c < b1; c += static_cast<std::size_t>(nt)) {
                std::string& s = text[c - b0];
                s.clear();
                bad_row[c - b0] = rows;
                const std::size_t r1 = std::min(rows, (c + 1) * per_chunk);
                for (std::size_t r = c * per_chunk; r < r1; ++r) {
                    fill(r, v.data());
                    for (std::size_t k = 0; k < nc; ++k) {
                        if (!std::isfinite(v[k])) {
                            bad_row[c - b0] = r;
                            bad_col[c - b0] = k;
                            r = r1;
                            break;
                        }
                        if (k) s += ' ';
                        append_number(s, v[k]);
                    }
                    s += '\n';
                }
            }
        });
        for (std::size_t c = b0; c < b1; ++c)
            if (bad_row[c - b0] < rows)
                throw Failure("row " + std::to_string(bad_row[c - b0] + 1) + ", column '" + columns[bad_col[c - b0]] +
                              "': value is not finite");
        for (std::size_t c = b0; c < b1; ++c) out << text[c - b0];
    }
}

} // namespace gran::io
