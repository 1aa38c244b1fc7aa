// Tests of lib/io: configuration formats, tables, atomic output.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "io/table.hpp"

using namespace gran;
namespace fs = std::filesystem;

namespace {

io::Configuration random_configuration(std::size_t n, std::uint64_t seed, bool velocities)
{
    Random rng(seed);
    io::Configuration c;
    c.box = {-3.7, 41.3, 0.125, 52.9};
    c.timestep = 123456789;
    c.has_images = true;
    c.has_velocities = velocities;
    c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        c.id[i] = static_cast<std::int64_t>(n - i) * 7 + 3; // any ids, any order
        c.type[i] = 1 + static_cast<int>(rng.below(3));
        // Values with full 53-bit mantissas, so a lossy printer would be caught.
        c.x[i] = rng.uniform(c.box.xlo, c.box.xhi);
        c.y[i] = rng.uniform(c.box.ylo, c.box.yhi);
        c.radius[i] = rng.uniform(0.5, 1.5);
        c.ix[i] = static_cast<int>(rng.below(7)) - 3;
        c.iy[i] = static_cast<int>(rng.below(7)) - 3;
        if (velocities) {
            c.vx[i] = rng.uniform(-1, 1) * 1e-7;
            c.vy[i] = rng.uniform(-1, 1) * 1e3;
            c.omega[i] = rng.uniform(-1, 1);
        }
    }
    return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void require_identical(const io::Configuration& a, const io::Configuration& b)
{
    REQUIRE(a.size() == b.size());
    REQUIRE(a.timestep == b.timestep);
    REQUIRE(same_bits(a.box.xlo, b.box.xlo));
    REQUIRE(same_bits(a.box.xhi, b.box.xhi));
    REQUIRE(same_bits(a.box.ylo, b.box.ylo));
    REQUIRE(same_bits(a.box.yhi, b.box.yhi));
    REQUIRE(a.has_velocities == b.has_velocities);
    for (std::size_t i = 0; i < a.size(); ++i) {
        REQUIRE(a.id[i] == b.id[i]);
        REQUIRE(a.type[i] == b.type[i]);
        REQUIRE(same_bits(a.x[i], b.x[i]));
        REQUIRE(same_bits(a.y[i], b.y[i]));
        REQUIRE(same_bits(a.radius[i], b.radius[i]));
        REQUIRE(a.ix[i] == b.ix[i]);
        REQUIRE(a.iy[i] == b.iy[i]);
        if (a.has_velocities) {
            REQUIRE(same_bits(a.vx[i], b.vx[i]));
            REQUIRE(same_bits(a.vy[i], b.vy[i]));
            REQUIRE(same_bits(a.omega[i], b.omega[i]));
        }
    }
}

std::string to_text(const io::Configuration& c, io::ConfigFormat f)
{
    std::ostringstream s;
    io::write_configuration(s, c, f);
    return s.str();
}

struct TempDir {
    fs::path path;
    TempDir()
    {
        char tmpl[] = "/tmp/gran-test-XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~TempDir() { fs::remove_all(path); }
    std::size_t entries() const
    {
        return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), fs::directory_iterator()));
    }
};

} // namespace

TEST_CASE("text and binary configurations round-trip to the last bit", "[io][config]")
{
    for (bool vel : {false, true}) {
        auto c = random_configuration(500, 42 + vel, vel);
        auto text = to_text(c, io::ConfigFormat::text);
        auto from_text = io::parse_configuration(text, "t");
        require_identical(c, from_text);
        auto bin = to_text(from_text, io::ConfigFormat::binary);
        auto from_bin = io::parse_configuration(bin, "b");
        require_identical(c, from_bin);
        REQUIRE(to_text(from_bin, io::ConfigFormat::text) == text);
    }
}

TEST_CASE("binary configurations keep time and the reference box", "[io][config]")
{
    auto c = random_configuration(10, 1, true);
    c.time = 0.1 + 0.2;
    c.has_reference = true;
    c.reference = {0, 40.0000000001, 0, 50};
    auto back = io::parse_configuration(to_text(c, io::ConfigFormat::binary), "b");
    REQUIRE(same_bits(back.time, c.time));
    REQUIRE(back.has_reference);
    REQUIRE(same_bits(back.reference.xhi, c.reference.xhi));
}

TEST_CASE("a text configuration without image counters reads them as zero", "[io][config]")
{
    std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n"
                       "0 4\n0 4\n-0.5 0.5\nITEM: ATOMS id x y radius\n5 1 1 0.5\n2 3 3 0.5\n";
    auto c = io::parse_configuration(text, "t");
    REQUIRE_FALSE(c.has_images);
    REQUIRE(c.ix[0] == 0);
    REQUIRE(c.iy[1] == 0);
    REQUIRE(c.type[0] == 1);
}

TEST_CASE("scaled LAMMPS coordinates are mapped into the box", "[io][config]")
{
    std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
                       "2 6\n-1 1\n-0.5 0.5\nITEM: ATOMS id type xs ys radius\n1 1 0.25 1.25 0.5\n";
    auto c = io::parse_configuration(text, "t");
    REQUIRE(c.x[0] == Approx(3.0));
    REQUIRE(c.y[0] == Approx(-0.5));
    REQUIRE(c.iy[0] == 1);
}

TEST_CASE("a corrupt binary count is refused before any allocation", "[io][config]")
{
    auto bin = to_text(random_configuration(3, 2, false), io::ConfigFormat::binary);
    std::uint64_t huge = UINT64_MAX / 4;
    std::memcpy(bin.data() + 16, &huge, 8);
    REQUIRE_THROWS_AS(io::parse_configuration(bin, "b"), InputError);
}

TEST_CASE("every single-byte corruption of a binary file is detected", "[io][config]")
{
    auto bin = to_text(random_configuration(4, 3, true), io::ConfigFormat::binary);
    for (std::size_t k = 0; k < bin.size(); ++k) {
        std::string bad = bin;
        bad[k] ^= 0x5a;
        REQUIRE_THROWS_AS(io::parse_configuration(bad, "b"), InputError);
    }
}

TEST_CASE("tables are read by column name, with metadata and repeated headers", "[io][table]")
{
    std::string text = "# cell 10 20\n# seed 7\n# a b c\n1 2 3\n4 5 6\n# a b c\n7 8 9\n\n";
    auto t = io::parse_table(text, "t");
    REQUIRE(t.rows() == 3);
    REQUIRE(t.column("c") == 2);
    REQUIRE(t.at(2, t.column("b")) == 8);
    REQUIRE(t.meta_numbers("cell", 2) == std::vector<double>{10, 20});
    REQUIRE(t.row_line[2] == 7);
    REQUIRE(t.column_values("a") == std::vector<double>{1, 4, 7});
}

TEST_CASE("malformed tables are rejected with the line number", "[io][table]")
{
    auto line_of = [](const std::string& text) {
        try {
            io::parse_table(text, "t");
        } catch (const InputError& e) {
            return e.line;
        }
        return std::size_t(12345);
    };
    REQUIRE(line_of("# a b\n1 2\n3\n") == 3);          // ragged
    REQUIRE(line_of("# a b\n1 2\n3 x\n") == 3);        // not a number
    REQUIRE(line_of("# a b\n1 nan\n") == 2);           // NaN
    REQUIRE(line_of("# a b\n1 2\n# a c\n3 4\n") == 3); // different header
    REQUIRE(line_of("1 2\n") == 1);                    // no header
    REQUIRE(line_of("# a a\n1 2\n") == 1);             // column named twice
    REQUIRE_THROWS_AS(io::parse_table("", "t"), InputError);
    auto t = io::parse_table("# a b\n1 2\n", "t");
    REQUIRE_THROWS_AS(t.column("z"), InputError);
    REQUIRE_THROWS_AS(t.meta_numbers("cell", 2), InputError);
}

TEST_CASE("the table writer prints numbers that read back exactly", "[io][table]")
{
    std::ostringstream s;
    {
        io::TableWriter w(s, {"x", "y"});
        w.meta("cell", std::vector<double>{1.5, 2});
        w.row({0.1 + 0.2, 1e-300});
        w.row({-3, 12345678901234567.0});
    }
    auto t = io::parse_table(s.str(), "t");
    REQUIRE(t.at(0, 0) == 0.1 + 0.2);
    REQUIRE(t.at(0, 1) == 1e-300);
    REQUIRE(t.at(1, 1) == 12345678901234567.0);
    REQUIRE(s.str().rfind("# cell 1.5 2\n# x y\n", 0) == 0);
}

TEST_CASE("the table writer refuses non-finite values", "[io][table]")
{
    std::ostringstream s;
    io::TableWriter w(s, {"x"});
    REQUIRE_THROWS_AS(w.row({NAN}), Failure);
    REQUIRE_THROWS_AS(w.row({INFINITY}), Failure);
}

TEST_CASE("atomic output leaves nothing behind unless committed", "[io][output]")
{
    TempDir dir;
    auto target = (dir.path / "out.txt").string();
    {
        io::Output out(target);
        out.stream() << "partial";
        REQUIRE(dir.entries() == 1); // only the temporary
    }
    REQUIRE(dir.entries() == 0);
    {
        io::Output out(target);
        out.stream() << "done\n";
        out.commit();
    }
    REQUIRE(dir.entries() == 1);
    std::ifstream in(target);
    std::string line;
    std::getline(in, line);
    REQUIRE(line == "done");
}

TEST_CASE("atomic output replaces an existing file only on commit", "[io][output]")
{
    TempDir dir;
    auto target = (dir.path / "out.txt").string();
    io::write_atomically(target, [](std::ostream& o) { o << "old\n"; });
    try {
        io::Output out(target);
        out.stream() << "new\n";
        throw Failure("simulated crash before commit");
    } catch (const Failure&) {
    }
    std::ifstream in(target);
    std::string line;
    std::getline(in, line);
    REQUIRE(line == "old");
    REQUIRE(dir.entries() == 1);
}

TEST_CASE("a write error is reported, not silently dropped", "[io][output]")
{
    io::Output out("/dev/full");
    out.stream() << std::string(1 << 16, 'x');
    REQUIRE_THROWS_AS(out.commit(), Failure);
}

TEST_CASE("LAMMPS UNITS and TIME items before the timestep are accepted", "[io][config]")
{
    std::string text = "ITEM: UNITS\nlj\nITEM: TIME\n2.5\nITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\n"
                       "ITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n-0.5 0.5\nITEM: ATOMS id x y radius\n1 1 1 0.5\n"
                       "ITEM: TIME\n3.5\nITEM: TIMESTEP\n20\n";
    auto c = io::parse_configuration(text, "t");
    REQUIRE(c.time == 2.5);
    REQUIRE(c.timestep == 10);
    REQUIRE(c.size() == 1);
    REQUIRE_THROWS_AS(io::parse_configuration("ITEM: TIME\nsoon\nITEM: TIMESTEP\n0\n", "t"), InputError);
}
