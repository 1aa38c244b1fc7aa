// Tests of the configuration formats as data that travels: every field survives
// text <-> binary exactly, image counters are never invented, LAMMPS data files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/config.hpp"
#include "strain/displacement.hpp"

using namespace gran;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string write(const io::Configuration& c, io::ConfigFormat f)
{
    std::ostringstream s;
    io::write_configuration(s, c, f);
    return s.str();
}

/// A configuration with every field set to values a lossy path would change:
/// full 53-bit mantissas, a time and a reference box that are not round decimals,
/// ids beyond 2^32 and negative, several types.
io::Configuration every_field(std::uint64_t seed, bool images, bool velocities, bool reference)
{
    Random rng(seed);
    io::Configuration c;
    c.box = {-3.7, 41.3 + 1e-13, 0.125, 52.9};
    c.timestep = 9876543210LL;
    c.time = 59.3 + 1e-14;
    c.has_images = images;
    c.has_velocities = velocities;
    c.has_reference = reference;
    if (reference) c.reference = {-3.5, 40.0000000001, 0.1, 53.0 / 3};
    else c.reference = c.box;
    c.resize(64);
    for (std::size_t i = 0; i < c.size(); ++i) {
        c.id[i] = (i % 3 == 0 ? -1 : 1) * (static_cast<std::int64_t>(i) * 1000003 + 5000000000LL);
        c.type[i] = 1 + static_cast<std::int32_t>(rng.below(4));
        c.x[i] = rng.uniform(c.box.xlo, c.box.xhi);
        c.y[i] = rng.uniform(c.box.ylo, c.box.yhi);
        c.radius[i] = rng.uniform(0.5, 1.5);
        if (images) {
            c.ix[i] = static_cast<std::int32_t>(rng.below(2001)) - 1000;
            c.iy[i] = static_cast<std::int32_t>(rng.below(7)) - 3;
        }
        if (velocities) {
            c.vx[i] = rng.uniform(-1, 1) * 1e-9;
            c.vy[i] = rng.uniform(-1, 1) * 1e5;
            c.omega[i] = -rng.uniform(0, 1);
        }
    }
    return c;
}

void require_every_field(const io::Configuration& a, const io::Configuration& b)
{
    REQUIRE(a.size() == b.size());
    REQUIRE(a.timestep == b.timestep);
    REQUIRE(same_bits(a.time, b.time));
    for (auto [p, q] : {std::pair{a.box, b.box}, std::pair{a.reference, b.reference}}) {
        REQUIRE(same_bits(p.xlo, q.xlo));
        REQUIRE(same_bits(p.xhi, q.xhi));
        REQUIRE(same_bits(p.ylo, q.ylo));
        REQUIRE(same_bits(p.yhi, q.yhi));
    }
    REQUIRE(a.has_images == b.has_images);
    REQUIRE(a.has_velocities == b.has_velocities);
    REQUIRE(a.has_reference == b.has_reference);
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

} // namespace

TEST_CASE("binary -> text -> binary keeps every field of a configuration, byte for byte", "[io][config][interop]")
{
    for (int mask = 0; mask < 8; ++mask) {
        const bool images = mask & 1, velocities = mask & 2, reference = mask & 4;
        auto c = every_field(100 + static_cast<std::uint64_t>(mask), images, velocities, reference);
        const std::string bin = write(c, io::ConfigFormat::binary);
        const std::string text = write(io::parse_configuration(bin, "b"), io::ConfigFormat::text);
        auto from_text = io::parse_configuration(text, "t");
        require_every_field(c, from_text);
        REQUIRE(write(from_text, io::ConfigFormat::binary) == bin);
        // And text -> binary -> text gives the same text.
        REQUIRE(write(io::parse_configuration(write(from_text, io::ConfigFormat::binary), "b"), io::ConfigFormat::text) == text);
    }
}

TEST_CASE("a mid-run time and strain origin survive the text dump", "[io][config][interop]")
{
    // The case of the report: a snapshot at t = 59.3 whose reference box is taller than the
    // box (eps1 = 0.003 in compression) must restart at the same strain after binary -> text.
    io::Configuration c = every_field(7, true, true, false);
    c.time = 59.3;
    c.has_reference = true;
    c.reference = c.box;
    c.box.yhi = c.box.ylo + (1 - 0.003) * c.reference.ly();
    auto back = io::parse_configuration(write(c, io::ConfigFormat::text), "t");
    REQUIRE(back.time == 59.3);
    REQUIRE(back.has_reference);
    REQUIRE(1 - back.box.ly() / back.reference.ly() == Approx(0.003).epsilon(1e-12));
}

TEST_CASE("the text dump writes image counters only when the configuration has them", "[io][config][interop]")
{
    auto without = every_field(3, false, false, false);
    const std::string text = write(without, io::ConfigFormat::text);
    REQUIRE(text.find("ITEM: ATOMS id type x y z radius\n") != std::string::npos);
    REQUIRE(text.find(" ix") == std::string::npos);
    REQUIRE(text.find("ITEM: TIME\n") == 0);
    REQUIRE(text.find("REFERENCE") == std::string::npos);
    auto with = every_field(3, true, false, true);
    const std::string text2 = write(with, io::ConfigFormat::text);
    REQUIRE(text2.find("ITEM: ATOMS id type x y z radius ix iy\n") != std::string::npos);
    REQUIRE(text2.find("ITEM: REFERENCE BOX\n") != std::string::npos);
    // Zero time writes no TIME item (absent means 0).
    with.time = 0;
    REQUIRE(write(with, io::ConfigFormat::text).rfind("ITEM: TIMESTEP\n", 0) == 0);
}

TEST_CASE("a grain that crossed the boundary is not unwrapped by a cell after conversions", "[io][config][interop]")
{
    // Two dumps without image counters; grain 2 moves from just inside the right edge to just
    // inside the left one (a small motion across the boundary). After dump -> .gran -> dump,
    // gran-diff must still take the minimum image, not invented zero counters.
    const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n"
                             "0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type x y radius\n";
    auto a = io::parse_configuration(head + "1 1 5 5 0.5\n2 1 9.95 3 0.5\n", "a");
    auto b = io::parse_configuration(head + "1 1 5 5 0.5\n2 1 0.05 3 0.5\n", "b");
    auto chain = [](const io::Configuration& c) {
        auto bin = io::parse_configuration(write(c, io::ConfigFormat::binary), "b");
        return io::parse_configuration(write(bin, io::ConfigFormat::text), "t");
    };
    auto a2 = chain(a), b2 = chain(b);
    REQUIRE_FALSE(a2.has_images);
    REQUIRE_FALSE(b2.has_images);
    strain::Unwrap used;
    auto d = strain::displacements(a2, b2, "a", "b", &used);
    REQUIRE(used == strain::Unwrap::minimum_image);
    REQUIRE(d.u[1] == Approx(0.1).margin(1e-12));
}

TEST_CASE("the text reader checks the reference box item", "[io][config][interop]")
{
    const std::string frame = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
                              "0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type x y radius\n1 1 5 5 0.5\n";
    auto ok = io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n0 10.5\n", "t");
    REQUIRE(ok.has_reference);
    REQUIRE(ok.reference.yhi == 10.5);
    REQUIRE_THROWS_AS(io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n", "t"), InputError);
    REQUIRE_THROWS_AS(io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n5 1\n", "t"), InputError);
    REQUIRE_THROWS_AS(io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n0 nan\n", "t"), InputError);
    REQUIRE_THROWS_AS(io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n0 10\n1 1 5 5 0.5\n", "t"), InputError);
    // Another frame may follow.
    REQUIRE(io::parse_configuration(frame + "ITEM: REFERENCE BOX\n0 10\n0 11\n" + frame, "t").reference.yhi == 11);
}

TEST_CASE("LAMMPS data files: sphere atoms at full precision, images and velocities when present", "[io][config][interop]")
{
    auto c = every_field(9, true, true, true);
    for (std::size_t i = 0; i < c.size(); ++i) c.id[i] = static_cast<std::int64_t>(i) + 1;
    const std::string s = write(c, io::ConfigFormat::lammps_data);
    std::istringstream in(s);
    std::string line;
    std::getline(in, line); // title
    REQUIRE(s.find("\n64 atoms\n4 atom types\n") != std::string::npos);
    REQUIRE(s.find("\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n") != std::string::npos);
    const auto atoms = s.find("Atoms # sphere\n\n") + 16;
    std::istringstream rows(s.substr(atoms));
    for (std::size_t i = 0; i < c.size(); ++i) {
        std::int64_t id, type, ix, iy, iz;
        double d, rho, x, y, z;
        REQUIRE(rows >> id >> type >> d >> rho >> x >> y >> z >> ix >> iy >> iz);
        REQUIRE(id == c.id[i]);
        REQUIRE(type == c.type[i]);
        REQUIRE(same_bits(d, 2 * c.radius[i]));
        REQUIRE(rho == 1);
        REQUIRE(same_bits(x, c.x[i]));
        REQUIRE(same_bits(y, c.y[i]));
        REQUIRE(z == 0);
        REQUIRE(ix == c.ix[i]);
        REQUIRE(iy == c.iy[i]);
        REQUIRE(iz == 0);
    }
    REQUIRE(s.find("\nVelocities\n\n") != std::string::npos);
    c.has_velocities = false;
    c.has_images = false;
    const std::string plain = write(c, io::ConfigFormat::lammps_data);
    REQUIRE(plain.find("Velocities") == std::string::npos);
    // Seven words a row without image flags.
    std::istringstream first(plain.substr(plain.find("Atoms # sphere\n\n") + 16));
    std::getline(first, line);
    std::istringstream words(line);
    int count = 0;
    for (std::string w; words >> w;) ++count;
    REQUIRE(count == 7);
    c.id[3] = 0;
    REQUIRE_THROWS_AS(write(c, io::ConfigFormat::lammps_data), Failure);
}

TEST_CASE("output formats come from known extensions only", "[io][config][interop]")
{
    REQUIRE(io::output_format_of("a.gran") == io::ConfigFormat::binary);
    REQUIRE(io::output_format_of("dir.x/a.dump") == io::ConfigFormat::text);
    REQUIRE(io::output_format_of("a.lammpstrj") == io::ConfigFormat::text);
    REQUIRE(io::output_format_of("a.data") == io::ConfigFormat::lammps_data);
    REQUIRE_FALSE(io::output_format_of("a.txt"));
    REQUIRE_FALSE(io::output_format_of("a.gran.bak"));
    REQUIRE(io::format_named("lammps-data") == io::ConfigFormat::lammps_data);
    REQUIRE_FALSE(io::format_named("xyz"));
}
