#include "strain/vtk.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "io/numbers.hpp"

namespace gran::strain {

namespace {

struct Array {
    std::string name, type; // VTK type name: Float64, Int64, UInt8
    int components = 1;
    std::vector<double> f64;
    std::vector<std::int64_t> i64;
    std::vector<std::uint8_t> u8;

    std::size_t bytes() const { return f64.size() * 8 + i64.size() * 8 + u8.size(); }
};

void ascii_values(std::string& s, const Array& a)
{
    // Twelve values a line, separated by single spaces.
    std::size_t n = 0;
    auto sep = [&] {
        if (n) s += n % 12 == 0 ? '\n' : ' ';
        ++n;
    };
    for (double v : a.f64) { sep(); io::append_number(s, v); }
    for (std::int64_t v : a.i64) { sep(); io::append_number(s, v); }
    for (std::uint8_t v : a.u8) { sep(); io::append_number(s, static_cast<std::int64_t>(v)); }
    s += '\n';
}

} // namespace

void write_vtu(std::ostream& out, const TriangleField& f, bool binary, const VtuExtras& extras)
{
    if (!f.has_vertices) throw Failure("the triangle table has no vertex columns (x1 y1 x2 y2 x3 y3): use gran-grad --vertices");
    const std::size_t n = f.size();
    Array points{"Points", "Float64", 3, {}, {}, {}};
    points.f64.reserve(9 * n);
    for (std::size_t t = 0; t < n; ++t)
        for (int v = 0; v < 3; ++v) {
            points.f64.push_back(f.vertices[6 * t + 2 * v]);
            points.f64.push_back(f.vertices[6 * t + 2 * v + 1]);
            points.f64.push_back(0.0);
        }
    Array connectivity{"connectivity", "Int64", 1, {}, {}, {}}, offsets{"offsets", "Int64", 1, {}, {}, {}};
    Array types{"types", "UInt8", 1, {}, {}, {}};
    for (std::size_t t = 0; t < n; ++t) {
        for (int v = 0; v < 3; ++v) connectivity.i64.push_back(static_cast<std::int64_t>(3 * t + v));
        offsets.i64.push_back(static_cast<std::int64_t>(3 * t + 3));
        types.u8.push_back(5); // VTK_TRIANGLE
    }
    std::vector<Array> cell_data;
    auto field = [&](const char* name, auto value) {
        Array a{name, "Float64", 1, {}, {}, {}};
        a.f64.reserve(n);
        for (std::size_t t = 0; t < n; ++t) {
            const double v = value(t);
            if (!std::isfinite(v)) throw Failure(std::string("triangle ") + std::to_string(t + 1) + ": " + name + " is not finite");
            a.f64.push_back(v);
        }
        cell_data.push_back(std::move(a));
    };
    field("div", [&](std::size_t t) { return divergence(f.grad[t]); });
    field("shear", [&](std::size_t t) { return shear(f.grad[t]); });
    field("rot", [&](std::size_t t) { return f.grad[t].dvdx - f.grad[t].dudy; });
    field("area", [&](std::size_t t) { return f.area[t]; });
    field("dudx", [&](std::size_t t) { return f.grad[t].dudx; });
    field("dudy", [&](std::size_t t) { return f.grad[t].dudy; });
    field("dvdx", [&](std::size_t t) { return f.grad[t].dvdx; });
    field("dvdy", [&](std::size_t t) { return f.grad[t].dvdy; });
    for (std::size_t t = 0; t < 9 * n; ++t)
        if (!std::isfinite(points.f64[t])) throw Failure("triangle " + std::to_string(t / 9 + 1) + ": vertex position is not finite");
    if (f.i.size() == n) {
        Array ids{"ids", "Int64", 3, {}, {}, {}};
        for (std::size_t t = 0; t < n; ++t) {
            ids.i64.push_back(f.i[t]);
            ids.i64.push_back(f.j[t]);
            ids.i64.push_back(f.k[t]);
        }
        cell_data.push_back(std::move(ids));
    }

    std::vector<Array> point_data;
    if (!extras.displacement.empty()) {
        if (extras.displacement.size() != 6 * n) throw Failure("vertex displacements do not match the triangles");
        Array a{"displacement", "Float64", 3, {}, {}, {}};
        a.f64.reserve(9 * n);
        for (std::size_t p = 0; p < 3 * n; ++p) {
            const double u = extras.displacement[2 * p], v = extras.displacement[2 * p + 1];
            if (!std::isfinite(u) || !std::isfinite(v))
                throw Failure("triangle " + std::to_string(p / 3 + 1) + ": vertex displacement is not finite");
            a.f64.push_back(u);
            a.f64.push_back(v);
            a.f64.push_back(0.0);
        }
        point_data.push_back(std::move(a));
    }
    for (const auto& [name, value] : extras.field)
        if (!std::isfinite(value)) throw Failure("field data '" + name + "' is not finite");

    std::string s;
    s.reserve(binary ? 4096 : n * 400);
    s += "<?xml version=\"1.0\"?>\n";
    s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
    s += "<UnstructuredGrid>\n";
    if (!extras.field.empty()) {
        s += "<FieldData>\n";
        for (const auto& [name, value] : extras.field) {
            s += "<DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfTuples=\"1\" format=\"ascii\">";
            io::append_number(s, value);
            s += "</DataArray>\n";
        }
        s += "</FieldData>\n";
    }
    s += "<Piece NumberOfPoints=\"" + std::to_string(3 * n) + "\" NumberOfCells=\"" + std::to_string(n) + "\">\n";
    std::uint64_t offset = 0;
    std::vector<const Array*> appended;
    auto array = [&](const Array& a) {
        s += "<DataArray type=\"" + a.type + "\" Name=\"" + a.name + "\"";
        if (a.components > 1) s += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
        if (binary) {
            s += " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
            offset += 8 + a.bytes();
            appended.push_back(&a);
        } else {
            s += " format=\"ascii\">\n";
            ascii_values(s, a);
            s += "</DataArray>\n";
        }
    };
    if (!point_data.empty()) {
        s += "<PointData Vectors=\"displacement\">\n";
        for (const auto& a : point_data) array(a);
        s += "</PointData>\n";
    }
    s += "<Points>\n";
    array(points);
    s += "</Points>\n<Cells>\n";
    array(connectivity);
    array(offsets);
    array(types);
    s += "</Cells>\n<CellData Scalars=\"shear\">\n";
    for (const auto& a : cell_data) array(a);
    s += "</CellData>\n</Piece>\n</UnstructuredGrid>\n";
    if (binary) {
        s += "<AppendedData encoding=\"raw\">\n_";
        out << s;
        for (const Array* a : appended) {
            const std::uint64_t bytes = a->bytes();
            out.write(reinterpret_cast<const char*>(&bytes), 8);
            if (!a->f64.empty()) out.write(reinterpret_cast<const char*>(a->f64.data()), static_cast<std::streamsize>(a->f64.size() * 8));
            if (!a->i64.empty()) out.write(reinterpret_cast<const char*>(a->i64.data()), static_cast<std::streamsize>(a->i64.size() * 8));
            if (!a->u8.empty()) out.write(reinterpret_cast<const char*>(a->u8.data()), static_cast<std::streamsize>(a->u8.size()));
        }
        out << "\n</AppendedData>\n</VTKFile>\n";
    } else {
        s += "</VTKFile>\n";
        out << s;
    }
}

std::vector<double> vertex_displacements(const TriangleField& f, const DisplacementField& d)
{
    if (!f.has_vertices) throw Failure("the triangles carry no vertex positions");
    std::unordered_map<std::int64_t, std::size_t> at;
    at.reserve(2 * d.size());
    for (std::size_t k = 0; k < d.size(); ++k) at.emplace(d.id[k], k);
    const double lx = d.box.lx(), ly = d.box.ly();
    const double dlx = d.box2.lx() - lx, dly = d.box2.ly() - ly;
    std::vector<double> out(6 * f.size());
    for (std::size_t t = 0; t < f.size(); ++t) {
        const std::int64_t ids[3] = {f.i[t], f.j[t], f.k[t]};
        for (int v = 0; v < 3; ++v) {
            auto it = at.find(ids[v]);
            if (it == at.end()) throw Failure("triangle " + std::to_string(t + 1) + ": no displacement for grain " + std::to_string(ids[v]));
            const std::size_t g = it->second;
            // The copy at x + h1 n moves by u + (h2 - h1) n.
            const double nx = std::nearbyint((f.vertices[6 * t + 2 * v] - d.x[g]) / lx);
            const double ny = std::nearbyint((f.vertices[6 * t + 2 * v + 1] - d.y[g]) / ly);
            out[6 * t + 2 * v] = d.u[g] + nx * dlx;
            out[6 * t + 2 * v + 1] = d.v[g] + ny * dly;
        }
    }
    return out;
}

std::vector<std::pair<std::string, double>> window_field_data(const io::Configuration& a, const io::Configuration& b)
{
    std::vector<std::pair<std::string, double>> f;
    if (a.has_reference && b.has_reference) {
        const double e1 = 1 - a.box.ly() / a.reference.ly(), e2 = 1 - b.box.ly() / b.reference.ly();
        f.emplace_back("eps1", e1);
        f.emplace_back("width", e2 - e1);
    }
    f.emplace_back("time", a.time);
    f.emplace_back("time2", b.time);
    return f;
}

void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries)
{
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto& e : entries) {
        if (!std::isfinite(e.timestep)) throw Failure("collection entry '" + e.file + "': time step is not finite");
        for (char c : e.file)
            if (c == '"' || c == '<' || c == '&') throw Failure("file name '" + e.file + "' cannot be written in XML as it is");
        s += "<DataSet timestep=\"";
        io::append_number(s, e.timestep);
        s += "\" group=\"\" part=\"0\" file=\"" + e.file + "\"/>\n";
    }
    s += "</Collection>\n</VTKFile>\n";
    out << s;
}

} // namespace gran::strain
