// Tests of lib/strain/vtk: the .vtu export carries every triangle once, and the
// binary and ASCII encodings hold the same values.
#include <catch2/catch.hpp>

#include <cstring>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "strain/vtk.hpp"

using namespace gran;

namespace {

strain::TriangleField two_triangles()
{
    strain::TriangleField f;
    f.box = {0, 2, 0, 1};
    f.box2 = f.box;
    f.has_vertices = true;
    f.i = {1, 1};
    f.j = {2, 3};
    f.k = {3, 4};
    f.cx = {0.5, 1.5};
    f.cy = {0.3, 0.6};
    f.area = {1, 1};
    f.grad = {{0.4, 0.1, 0.2, 0.0}, {-1, 0, 0, 1}};
    f.vertices = {0, 0, 2, 0, 0, 1, /**/ 2, 0, 2, 1, 0, 1};
    return f;
}

/// The values of the DataArray named name in an ASCII .vtu.
std::string ascii_array(const std::string& vtu, const std::string& name)
{
    auto p = vtu.find("Name=\"" + name + "\"");
    REQUIRE(p != std::string::npos);
    p = vtu.find('>', p) + 1;
    return vtu.substr(p, vtu.find("</DataArray>", p) - p);
}

} // namespace

TEST_CASE("the VTK export lists each triangle with its field values", "[strain][vtk]")
{
    std::ostringstream out;
    strain::write_vtu(out, two_triangles());
    const std::string vtu = out.str();
    REQUIRE(vtu.find("NumberOfPoints=\"6\" NumberOfCells=\"2\"") != std::string::npos);
    REQUIRE(ascii_array(vtu, "types") == "\n5 5\n");
    REQUIRE(ascii_array(vtu, "offsets") == "\n3 6\n");
    // div = dudx + dvdy; shear = hypot(dudx − dvdy, dudy + dvdx); rot = dvdx − dudy.
    REQUIRE(ascii_array(vtu, "div") == "\n0.4 0\n");
    REQUIRE(ascii_array(vtu, "shear") == "\n0.5 2\n");
    REQUIRE(ascii_array(vtu, "rot") == "\n0.1 0\n");
}

TEST_CASE("the binary VTK export holds the same values as the ASCII one", "[strain][vtk]")
{
    std::ostringstream out;
    strain::write_vtu(out, two_triangles(), true);
    const std::string vtu = out.str();
    const auto data = vtu.find("<AppendedData encoding=\"raw\">\n_") + 31;
    // The div array: find its offset, then an 8-byte size header and two doubles.
    auto p = vtu.find("Name=\"div\"");
    p = vtu.find("offset=\"", p) + 8;
    const std::size_t offset = std::stoul(vtu.substr(p));
    std::uint64_t bytes;
    double v[2];
    std::memcpy(&bytes, vtu.data() + data + offset, 8);
    std::memcpy(v, vtu.data() + data + offset + 8, 16);
    REQUIRE(bytes == 16);
    REQUIRE(v[0] == 0.4);
    REQUIRE(v[1] == 0);
}

TEST_CASE("the VTK export needs vertex positions", "[strain][vtk]")
{
    auto f = two_triangles();
    f.has_vertices = false;
    std::ostringstream out;
    REQUIRE_THROWS_AS(strain::write_vtu(out, f), Failure);
}
