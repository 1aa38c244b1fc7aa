// Tests of lib/io/table_parallel (added for the strain tools' large tables): the
// threaded reader and writer agree exactly with parse_table and TableWriter.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"
#include "io/table_parallel.hpp"

using namespace gran;

namespace {

std::string big_table(std::size_t rows, std::uint64_t seed, bool with_breaks)
{
    Random rng(seed);
    std::string s = "# cell 3 4\n# origin 0.5 -1\n# a b c\n";
    for (std::size_t r = 0; r < rows; ++r) {
        if (with_breaks && r % 9973 == 5000) s += "\n# cell 3 4\n# a b c\n"; // tables joined with cat
        if (with_breaks && r % 7919 == 17) s += "   \n";
        s += std::to_string(r) + " " + io::to_text(rng.uniform(-1, 1)) + "\t" + io::to_text(rng.uniform() * 1e-7) + "\n";
    }
    return s;
}

void require_same(const io::Table& a, const io::Table& b)
{
    REQUIRE(a.columns == b.columns);
    REQUIRE(a.header_line == b.header_line);
    REQUIRE(a.meta == b.meta);
    REQUIRE(a.values == b.values);
    REQUIRE(a.row_line == b.row_line);
}

std::size_t error_line(const std::function<void()>& f)
{
    try {
        f();
    } catch (const InputError& e) {
        return e.line;
    }
    return 0;
}

} // namespace

TEST_CASE("the threaded table reader gives exactly parse_table's result", "[strain][io]")
{
    for (bool breaks : {false, true}) {
        const std::string text = big_table(60000, 3, breaks);
        auto serial = io::parse_table(text, "t");
        for (int threads : {1, 2, 3, 7}) require_same(io::parse_table_parallel(text, "t", threads), serial);
    }
    const std::string small = big_table(10, 4, false);
    require_same(io::parse_table_parallel(small, "t", 4), io::parse_table(small, "t"));
}

TEST_CASE("the threaded table reader reports errors at the same line", "[strain][io]")
{
    std::string text = big_table(60000, 5, true);
    // A ragged row near the end, and a bad number in the middle.
    std::string ragged = text;
    ragged.insert(ragged.rfind('\n', ragged.size() - 2000) + 1, "1 2\n");
    const std::size_t want = error_line([&] { io::parse_table(ragged, "t"); });
    REQUIRE(want > 50000);
    REQUIRE(error_line([&] { io::parse_table_parallel(ragged, "t", 3); }) == want);
    std::string bad = text;
    bad.insert(bad.find('\n', bad.size() / 2) + 1, "1 nan 2\n");
    const std::size_t want2 = error_line([&] { io::parse_table(bad, "t"); });
    REQUIRE(want2 > 1000);
    REQUIRE(error_line([&] { io::parse_table_parallel(bad, "t", 2); }) == want2);
}

TEST_CASE("the threaded row writer writes exactly what TableWriter writes", "[strain][io]")
{
    Random rng(6);
    std::vector<double> v(3 * 20000);
    for (auto& x : v) x = rng.uniform(-1, 1) * 1e-5;
    const std::vector<std::string> cols{"a", "b", "c"};
    std::ostringstream serial, threaded;
    {
        io::TableWriter w(serial, cols);
        w.meta("cell", std::vector<double>{1, 2});
        for (std::size_t r = 0; r < 20000; ++r) w.row(&v[3 * r]);
    }
    {
        io::TableWriter w(threaded, cols);
        w.meta("cell", std::vector<double>{1, 2});
        w.finish();
        io::write_rows_parallel(threaded, cols, 20000, [&](std::size_t r, double* out) {
            for (int k = 0; k < 3; ++k) out[k] = v[3 * r + k];
        }, 3);
    }
    REQUIRE(threaded.str() == serial.str());
    v[3 * 15000 + 2] = std::nan("");
    std::ostringstream sink;
    REQUIRE_THROWS_WITH(io::write_rows_parallel(sink, cols, 20000, [&](std::size_t r, double* out) {
        for (int k = 0; k < 3; ++k) out[k] = v[3 * r + k];
    }, 2), "row 15001, column 'c': value is not finite");
}

TEST_CASE("the streamed table reader gives exactly read_table's result and errors", "[strain][io]")
{
    const auto dir = std::filesystem::temp_directory_path() / ("gran-test-stream-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto write = [&](const std::string& name, const std::string& text) {
        const auto p = (dir / name).string();
        std::ofstream(p, std::ios::binary) << text;
        return p;
    };
    for (bool breaks : {false, true}) {
        const auto p = write("t.txt", big_table(80000, 7, breaks));
        auto serial = io::read_table(p);
        for (int threads : {1, 2, 5}) require_same(io::read_table_parallel(p, threads), serial);
    }
    std::string text = big_table(80000, 8, true);
    text.insert(text.rfind('\n', text.size() - 5000) + 1, "1 2 3 4\n");
    const auto bad = write("bad.txt", text);
    const std::size_t want = error_line([&] { io::read_table(bad); });
    REQUIRE(want > 70000);
    REQUIRE(error_line([&] { io::read_table_parallel(bad, 2); }) == want);
    const auto small = write("small.txt", big_table(5, 9, false));
    require_same(io::read_table_parallel(small, 4), io::read_table(small));
    const auto headless = write("headless.txt", "1 2 3\n" + big_table(80000, 9, false));
    REQUIRE(error_line([&] { io::read_table_parallel(headless, 2); }) == 1);
    std::filesystem::remove_all(dir);
}

TEST_CASE("both table readers refuse NUL bytes and overlong lines at their line, after earlier errors",
          "[strain][io]")
{
    const auto dir = std::filesystem::temp_directory_path() / ("gran-test-hostile-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto write = [&](const std::string& name, const std::string& text) {
        const auto p = (dir / name).string();
        std::ofstream(p, std::ios::binary) << text;
        return p;
    };
    auto message = [](const std::function<void()>& f) -> std::string {
        try {
            f();
        } catch (const InputError& e) {
            return e.located();
        }
        return "";
    };
    const std::string text = big_table(80000, 10, true);
    // The line numbers of positions in text (1-based), counted independently of the readers.
    auto line_of = [&](std::size_t pos) { return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'); };
    const std::size_t late = text.rfind('\n', text.size() - 4000) + 1, early = text.find('\n', text.size() / 5) + 1;
    struct Case { std::string name, text; std::size_t line; const char* what; };
    std::string nul = text, ragged_then_nul = text, long_line = text, zeros(3 << 20, '\0');
    nul.insert(late + 3, 1, '\0');
    ragged_then_nul.insert(late + 3, 1, '\0');
    ragged_then_nul.insert(early, "1 2 3 4\n");
    long_line.insert(late, std::string(std::size_t{1} << 21, '7'));
    const std::vector<Case> cases{
        {"nul.txt", nul, static_cast<std::size_t>(line_of(late)), "NUL byte"},
        {"ragged-then-nul.txt", ragged_then_nul, static_cast<std::size_t>(line_of(early)), "expected 3 columns"},
        {"long.txt", long_line, static_cast<std::size_t>(line_of(late)), "line longer than 1 MiB"},
        {"zeros.txt", zeros, 1, "NUL byte"},
        {"header-zeros.txt", "# a b c\n1 2 3\n" + zeros, 3, "NUL byte"},
        {"no-newline.txt", "# a b c\n" + std::string(3 << 20, '1'), 2, "line longer than 1 MiB"},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        const auto p = write(c.name, c.text);
        const std::string want = p + ":" + std::to_string(c.line) + ": ";
        const std::string serial = message([&] { io::read_table(p); });
        REQUIRE(serial.compare(0, want.size(), want) == 0);
        REQUIRE(serial.find(c.what) != std::string::npos);
        for (int threads : {2, 5}) REQUIRE(message([&] { io::read_table_parallel(p, threads); }) == serial);
    }
    // An endless source ends at its first NUL byte.
    REQUIRE(message([] { io::read_table_parallel("/dev/zero", 2); }) == "/dev/zero:1: NUL byte (binary data, not a text table)");
    // Many comment lines before the data (the prefix was rescanned on every read): same table.
    std::string comments;
    for (int k = 0; k < 200000; ++k) comments += "# note " + std::to_string(k) + "\n";
    const auto p = write("comments.txt", comments + big_table(40000, 11, false));
    require_same(io::read_table_parallel(p, 2), io::read_table(p));
    std::filesystem::remove_all(dir);
}
