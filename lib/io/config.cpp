#include "io/config.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_set>

#include "core/error.hpp"
#include "io/checksum.hpp"
#include "io/input.hpp"
#include "io/numbers.hpp"
#include "io/output.hpp"

namespace gran::io {

static_assert(std::endian::native == std::endian::little,
              "the binary format is little-endian; add byte swapping for this host");

void Configuration::resize(std::size_t n)
{
    id.resize(n);
    type.resize(n, 1);
    x.resize(n);
    y.resize(n);
    radius.resize(n);
    ix.resize(n);
    iy.resize(n);
    if (has_velocities) {
        vx.resize(n);
        vy.resize(n);
        omega.resize(n);
    }
}

namespace {
bool ends_with(const std::string& path, std::string_view e)
{
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
}
} // namespace

ConfigFormat format_from_extension(const std::string& path)
{
    return ends_with(path, ".gran") ? ConfigFormat::binary : ConfigFormat::text;
}

std::optional<ConfigFormat> output_format_of(const std::string& path)
{
    if (ends_with(path, ".gran")) return ConfigFormat::binary;
    if (ends_with(path, ".dump") || ends_with(path, ".lammpstrj")) return ConfigFormat::text;
    if (ends_with(path, ".data")) return ConfigFormat::lammps_data;
    return std::nullopt;
}

std::optional<ConfigFormat> format_named(std::string_view name)
{
    if (name == "binary" || name == "gran") return ConfigFormat::binary;
    if (name == "text" || name == "dump" || name == "lammps-dump") return ConfigFormat::text;
    if (name == "lammps-data" || name == "data") return ConfigFormat::lammps_data;
    return std::nullopt;
}

namespace {

/// A grain more than 1e9 cells from the box, or one whose image counter plus the wrap
/// into the box would leave the 32-bit range, is corrupt, not a grain.
bool coordinate_in_range(double x, std::int64_t image, double lo, double l)
{
    const double cells = std::floor((x - lo) / l);
    const double moved = static_cast<double>(image) + cells;
    return std::abs(cells) <= 1e9 && moved >= -2147483648.0 && moved <= 2147483647.0;
}

/// "" when the box can hold grains, else what is wrong with it.
std::string box_problem(const Box& b)
{
    if (!(std::isfinite(b.xlo) && std::isfinite(b.xhi) && std::isfinite(b.ylo) && std::isfinite(b.yhi)))
        return "box bounds are not finite";
    if (!(b.xhi > b.xlo) || !(b.yhi > b.ylo)) return "box bounds are inverted or empty";
    // Bounds near the largest doubles give an infinite length (cell inf).
    if (!std::isfinite(b.lx()) || !std::isfinite(b.ly())) return "box length is not finite";
    return "";
}

/// "" when grain i fits its box, else what is wrong with it.
std::string grain_extent_problem(const Configuration& c, std::size_t i)
{
    const Box& b = c.box;
    if (!coordinate_in_range(c.x[i], c.ix[i], b.xlo, b.lx()) || !coordinate_in_range(c.y[i], c.iy[i], b.ylo, b.ly()))
        return "grain " + std::to_string(c.id[i]) + ": position (" + to_text(c.x[i]) + ", " + to_text(c.y[i]) +
               ") with image (" + std::to_string(c.ix[i]) + ", " + std::to_string(c.iy[i]) +
               ") is absurdly far outside the box";
    if (!(2 * c.radius[i] < std::min(b.lx(), b.ly())))
        return "grain " + std::to_string(c.id[i]) + ": diameter " + to_text(2 * c.radius[i]) +
               " is not smaller than the box (" + to_text(b.lx()) + " x " + to_text(b.ly()) + ")";
    return "";
}

} // namespace

void validate(const Configuration& c, const std::string& source)
{
    const Box& b = c.box;
    if (auto why = box_problem(b); !why.empty()) throw InputError(source, 0, why);
    if (c.has_reference)
        if (auto why = box_problem(c.reference); !why.empty()) throw InputError(source, 0, "reference " + why);
    std::unordered_set<std::int64_t> seen;
    seen.reserve(c.size() * 2);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i]))
            throw InputError(source, 0, "grain " + std::to_string(c.id[i]) + ": position is not finite");
        if (!(c.radius[i] > 0) || !std::isfinite(c.radius[i]))
            throw InputError(source, 0, "grain " + std::to_string(c.id[i]) + ": radius must be positive");
        if (c.has_velocities && !(std::isfinite(c.vx[i]) && std::isfinite(c.vy[i]) && std::isfinite(c.omega[i])))
            throw InputError(source, 0, "grain " + std::to_string(c.id[i]) + ": velocity is not finite");
        if (!seen.insert(c.id[i]).second)
            throw InputError(source, 0, "duplicate grain id " + std::to_string(c.id[i]));
        if (auto why = grain_extent_problem(c, i); !why.empty()) throw InputError(source, 0, why);
    }
}

// ---------------------------------------------------------------- text dump

namespace {

class LineReader {
public:
    LineReader(std::string_view text, const std::string& source) : m_text(text), m_source(source) {}
    /// Next line (without '\n'); false at the end.
    bool next(std::string_view& line)
    {
        if (m_pos >= m_text.size()) return false;
        std::size_t end = m_text.find('\n', m_pos);
        if (end == std::string_view::npos) end = m_text.size();
        line = m_text.substr(m_pos, end - m_pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        m_pos = end + 1;
        ++m_line;
        return true;
    }
    std::string_view expect(const char* what)
    {
        std::string_view line;
        if (!next(line)) fail(std::string("unexpected end of file, expected ") + what);
        return line;
    }
    [[noreturn]] void fail(const std::string& what) const { throw InputError(m_source, m_line, what); }
    std::size_t line() const { return m_line; }
    bool at_end() const { return m_pos >= m_text.size(); }

private:
    std::string_view m_text;
    const std::string& m_source;
    std::size_t m_pos = 0, m_line = 0;
};

void words_of(std::string_view line, std::vector<std::string_view>& w)
{
    w.clear();
    std::size_t i = 0, n = line.size();
    while (i < n) {
        while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::size_t b = i;
        while (i < n && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > b) w.push_back(line.substr(b, i - b));
    }
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

/// The item after a frame's rows that carries the reference box (two lines: xlo xhi, ylo yhi).
/// Its name contains neither "BOX BOUNDS" nor "ATOMS", which ASE matches anywhere in a line.
constexpr std::string_view reference_item = "ITEM: REFERENCE BOX";

} // namespace

Configuration parse_text_dump(std::string_view text, const std::string& source)
{
    LineReader in(text, source);
    Configuration c;
    std::vector<std::string_view> w;
    std::string_view line;
    // Skip leading blank lines; an empty input gets its own message.
    do {
        if (!in.next(line)) throw InputError(source, 0, "empty input");
    } while (line.find_first_not_of(" \t") == std::string_view::npos);
    // LAMMPS writes optional UNITS and TIME items before the timestep (dump_modify units/time yes).
    while (starts_with(line, "ITEM: UNITS") || (starts_with(line, "ITEM: TIME") && !starts_with(line, "ITEM: TIMESTEP"))) {
        const bool is_time = starts_with(line, "ITEM: TIME");
        words_of(in.expect("a value"), w);
        if (is_time && (w.size() != 1 || !parse_double(w[0], c.time))) in.fail("time is not a finite number");
        line = in.expect("'ITEM: TIMESTEP'");
    }
    if (!starts_with(line, "ITEM: TIMESTEP")) in.fail("expected 'ITEM: TIMESTEP' (not a LAMMPS dump or .gran file)");
    words_of(in.expect("the timestep"), w);
    if (w.size() != 1 || !parse_int(w[0], c.timestep)) in.fail("timestep is not an integer");
    if (!starts_with(in.expect("'ITEM: NUMBER OF ATOMS'"), "ITEM: NUMBER OF ATOMS"))
        in.fail("expected 'ITEM: NUMBER OF ATOMS'");
    std::int64_t n = 0;
    words_of(in.expect("the number of atoms"), w);
    if (w.size() != 1 || !parse_int(w[0], n) || n < 0) in.fail("number of atoms is not a non-negative integer");
    // A count larger than the text could hold is corrupt: refuse before allocating.
    if (static_cast<std::uint64_t>(n) > text.size() / 8) in.fail("number of atoms " + std::to_string(n) + " is larger than the file can hold");
    line = in.expect("'ITEM: BOX BOUNDS'");
    if (!starts_with(line, "ITEM: BOX BOUNDS")) in.fail("expected 'ITEM: BOX BOUNDS'");
    words_of(line, w);
    if (std::find(w.begin(), w.end(), "xy") != w.end()) in.fail("triclinic boxes are not supported");
    if (w.size() >= 5 && (w[3] != "pp" || w[4] != "pp")) in.fail("the box must be periodic in x and y (pp pp)");
    double bounds[3][2] = {{0, 1}, {0, 1}, {-0.5, 0.5}};
    for (int d = 0; d < 3; ++d) {
        words_of(in.expect("box bounds"), w);
        // Three numbers are a triclinic tilt (LAMMPS writes them only with 'xy xz yz').
        if (w.size() != 2 || !parse_double(w[0], bounds[d][0]) || !parse_double(w[1], bounds[d][1]))
            in.fail("box bounds must be two finite numbers");
        if (d < 2 && !(bounds[d][1] > bounds[d][0])) in.fail("box bounds are inverted or empty");
    }
    c.box = {bounds[0][0], bounds[0][1], bounds[1][0], bounds[1][1]};
    if (auto why = box_problem(c.box); !why.empty()) in.fail(why);
    line = in.expect("'ITEM: ATOMS'");
    if (!starts_with(line, "ITEM: ATOMS")) in.fail("expected 'ITEM: ATOMS id type x y radius ...'");
    words_of(line.substr(11), w);
    const std::size_t ncol = w.size();
    auto find = [&](std::initializer_list<std::string_view> names) -> int {
        for (auto nm : names)
            for (std::size_t k = 0; k < ncol; ++k)
                if (w[k] == nm) return static_cast<int>(k);
        return -1;
    };
    const int c_id = find({"id"}), c_type = find({"type"});
    const int c_x = find({"x"}), c_xu = find({"xu"}), c_xs = find({"xs"});
    const int c_y = find({"y"}), c_yu = find({"yu"}), c_ys = find({"ys"});
    const int c_r = find({"radius"}), c_d = find({"diameter"});
    const int c_ix = find({"ix"}), c_iy = find({"iy"});
    const int c_vx = find({"vx"}), c_vy = find({"vy"}), c_om = find({"omegaz"});
    if (c_id < 0) in.fail("missing column 'id'");
    if (c_x < 0 && c_xu < 0 && c_xs < 0) in.fail("missing column 'x' (or xu, xs)");
    if (c_y < 0 && c_yu < 0 && c_ys < 0) in.fail("missing column 'y' (or yu, ys)");
    if (c_r < 0 && c_d < 0) in.fail("missing column 'radius' (or diameter)");
    const bool images_given = c_ix >= 0 && c_iy >= 0;
    // Unwrapped coordinates carry the image information themselves.
    c.has_images = images_given || (c_x < 0 && c_xu >= 0 && c_y < 0 && c_yu >= 0);
    c.has_velocities = c_vx >= 0 && c_vy >= 0 && c_om >= 0;
    c.resize(static_cast<std::size_t>(n));
    std::vector<double> v(ncol);
    std::unordered_set<std::int64_t> seen;
    seen.reserve(static_cast<std::size_t>(n) * 2);
    const double lx = c.box.lx(), ly = c.box.ly();
    for (std::int64_t i = 0; i < n; ++i) {
        if (!in.next(line) || starts_with(line, "ITEM:"))
            in.fail("found " + std::to_string(i) + " atom rows, NUMBER OF ATOMS says " + std::to_string(n));
        words_of(line, w);
        if (w.size() != ncol)
            in.fail("expected " + std::to_string(ncol) + " columns, found " + std::to_string(w.size()));
        std::int64_t id;
        if (!parse_int(w[c_id], id)) in.fail("id '" + std::string(w[c_id]) + "' is not an integer");
        for (std::size_t k = 0; k < ncol; ++k) {
            if (static_cast<int>(k) == c_id) continue;
            if (!parse_double(w[k], v[k])) in.fail("'" + std::string(w[k]) + "' is not a finite number");
        }
        if (!seen.insert(id).second) in.fail("duplicate grain id " + std::to_string(id));
        std::size_t j = static_cast<std::size_t>(i);
        c.id[j] = id;
        if (c_type >= 0) {
            double t = v[c_type];
            if (t != std::floor(t) || std::abs(t) > 2e9) in.fail("type is not an integer");
            c.type[j] = static_cast<std::int32_t>(t);
        }
        double r = c_r >= 0 ? v[c_r] : 0.5 * v[c_d];
        if (!(r > 0)) in.fail("radius must be positive");
        c.radius[j] = r;
        auto image = [&](int col) -> std::int32_t {
            double m = v[col];
            if (m != std::floor(m)) in.fail("image counter is not an integer");
            if (m < -2147483648.0 || m > 2147483647.0) in.fail("image counter " + to_text(m) + " is outside the 32-bit range");
            return static_cast<std::int32_t>(m);
        };
        if (images_given) {
            c.ix[j] = image(c_ix);
            c.iy[j] = image(c_iy);
        }
        // Plain x is kept exactly as written; unwrapped or scaled forms are mapped into the box.
        // Image counters are 32-bit: a coordinate a billion boxes away is corrupt, not a grain.
        auto check_far = [&](double u, double lo, double l) {
            if (std::abs(u - lo) > 1e9 * l) in.fail("coordinate " + to_text(u) + " is absurdly far outside the box");
        };
        if (c_x < 0) check_far(c_xu >= 0 ? v[c_xu] : c.box.xlo + v[c_xs] * lx, c.box.xlo, lx);
        if (c_y < 0) check_far(c_yu >= 0 ? v[c_yu] : c.box.ylo + v[c_ys] * ly, c.box.ylo, ly);
        if (c_x >= 0) c.x[j] = v[c_x];
        else {
            double xx = c_xu >= 0 ? v[c_xu] : c.box.xlo + v[c_xs] * lx;
            std::int32_t m = 0;
            wrap_coordinate(xx, m, c.box.xlo, lx);
            c.x[j] = xx;
            c.ix[j] = c_xu >= 0 ? m : c.ix[j] + m;
        }
        if (c_y >= 0) c.y[j] = v[c_y];
        else {
            double yy = c_yu >= 0 ? v[c_yu] : c.box.ylo + v[c_ys] * ly;
            std::int32_t m = 0;
            wrap_coordinate(yy, m, c.box.ylo, ly);
            c.y[j] = yy;
            c.iy[j] = c_yu >= 0 ? m : c.iy[j] + m;
        }
        if (!(2 * r < std::min(lx, ly)) ||
            !coordinate_in_range(c.x[j], c.ix[j], c.box.xlo, lx) || !coordinate_in_range(c.y[j], c.iy[j], c.box.ylo, ly))
            in.fail(grain_extent_problem(c, j));
        if (c.has_velocities) {
            c.vx[j] = v[c_vx];
            c.vy[j] = v[c_vy];
            c.omega[j] = v[c_om];
        }
    }
    // Only the first frame is read; after its rows may come its reference box (written by
    // write_text_dump after the rows, where LAMMPS's read_dump, ASE and OVITO look no
    // further), then only another frame.
    bool reference_seen = false;
    while (in.next(line)) {
        if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
        if (!reference_seen && starts_with(line, reference_item)) {
            words_of(line.substr(reference_item.size()), w);
            if (!w.empty()) in.fail("expected '" + std::string(reference_item) + "' alone on its line");
            double rb[2][2];
            for (int d = 0; d < 2; ++d) {
                words_of(in.expect("reference box bounds"), w);
                if (w.size() != 2 || !parse_double(w[0], rb[d][0]) || !parse_double(w[1], rb[d][1]))
                    in.fail("reference box bounds must be two finite numbers");
            }
            c.reference = {rb[0][0], rb[0][1], rb[1][0], rb[1][1]};
            if (auto why = box_problem(c.reference); !why.empty()) in.fail("reference " + why);
            c.has_reference = true;
            reference_seen = true;
            continue;
        }
        if (!starts_with(line, "ITEM: TIMESTEP") && !starts_with(line, "ITEM: TIME") && !starts_with(line, "ITEM: UNITS"))
            in.fail(reference_seen ? "unexpected line after the reference box"
                                   : "more atom rows than NUMBER OF ATOMS (" + std::to_string(n) + ")");
        break;
    }
    if (!c.has_reference) c.reference = c.box;
    return c;
}

void write_text_dump(std::ostream& out, const Configuration& c)
{
    std::string s;
    s.reserve(128 + c.size() * 96);
    // LAMMPS's own item for the time (dump_modify time yes): read_dump skips it, OVITO
    // shows it, ASE ignores it. Absent means 0, so a zero time writes nothing.
    if (c.time != 0 || std::signbit(c.time)) {
        s += "ITEM: TIME\n";
        append_number(s, c.time);
        s += '\n';
    }
    s += "ITEM: TIMESTEP\n";
    append_number(s, c.timestep);
    s += "\nITEM: NUMBER OF ATOMS\n";
    append_number(s, static_cast<std::int64_t>(c.size()));
    s += "\nITEM: BOX BOUNDS pp pp pp\n";
    append_number(s, c.box.xlo); s += ' '; append_number(s, c.box.xhi); s += '\n';
    append_number(s, c.box.ylo); s += ' '; append_number(s, c.box.yhi); s += '\n';
    // z (always 0) as LAMMPS writes it in 2D: readers such as ASE's need all three coordinates.
    s += "-0.5 0.5\nITEM: ATOMS id type x y z radius";
    // Image counters only when the configuration has them: zeros written for a file that
    // had none would later be trusted to unwrap a grain that crossed the boundary.
    if (c.has_images) s += " ix iy";
    if (c.has_velocities) s += " vx vy omegaz";
    s += '\n';
    for (std::size_t i = 0; i < c.size(); ++i) {
        append_number(s, c.id[i]); s += ' ';
        append_number(s, static_cast<std::int64_t>(c.type[i])); s += ' ';
        append_number(s, c.x[i]); s += ' ';
        append_number(s, c.y[i]); s += " 0 ";
        append_number(s, c.radius[i]);
        if (c.has_images) {
            s += ' '; append_number(s, static_cast<std::int64_t>(c.ix[i]));
            s += ' '; append_number(s, static_cast<std::int64_t>(c.iy[i]));
        }
        if (c.has_velocities) {
            s += ' '; append_number(s, c.vx[i]);
            s += ' '; append_number(s, c.vy[i]);
            s += ' '; append_number(s, c.omega[i]);
        }
        s += '\n';
        if (s.size() > (1u << 20)) { out << s; s.clear(); }
    }
    // The box at zero strain, after the rows: readers of one frame stop before it.
    if (c.has_reference) {
        s += reference_item;
        s += '\n';
        append_number(s, c.reference.xlo); s += ' '; append_number(s, c.reference.xhi); s += '\n';
        append_number(s, c.reference.ylo); s += ' '; append_number(s, c.reference.yhi); s += '\n';
    }
    out << s;
}

void write_lammps_data(std::ostream& out, const Configuration& c)
{
    std::int32_t types = 1;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.id[i] <= 0) throw Failure("grain id " + std::to_string(c.id[i]) + ": LAMMPS needs positive atom ids");
        if (c.type[i] <= 0)
            throw Failure("grain " + std::to_string(c.id[i]) + ": LAMMPS needs positive atom types, found " +
                          std::to_string(c.type[i]));
        types = std::max(types, c.type[i]);
    }
    std::string s;
    s.reserve(256 + c.size() * (c.has_velocities ? 160 : 100));
    // The first line is a title LAMMPS ignores; the density column is the mass per area
    // (DESIGN: rho = 1), which LAMMPS's read_data takes as a mass per volume.
    s += "LAMMPS data file from gran-convert: 2D disks, atom_style sphere, timestep ";
    append_number(s, c.timestep);
    s += "; after read_data: set group all density/disc 1.0\n\n";
    append_number(s, static_cast<std::int64_t>(c.size()));
    s += " atoms\n";
    append_number(s, static_cast<std::int64_t>(types));
    s += " atom types\n\n";
    append_number(s, c.box.xlo); s += ' '; append_number(s, c.box.xhi); s += " xlo xhi\n";
    append_number(s, c.box.ylo); s += ' '; append_number(s, c.box.yhi); s += " ylo yhi\n";
    s += "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < c.size(); ++i) {
        append_number(s, c.id[i]); s += ' ';
        append_number(s, static_cast<std::int64_t>(c.type[i])); s += ' ';
        append_number(s, 2 * c.radius[i]); s += " 1 "; // diameter (2r is exact), density
        append_number(s, c.x[i]); s += ' ';
        append_number(s, c.y[i]); s += " 0";
        if (c.has_images) {
            s += ' '; append_number(s, static_cast<std::int64_t>(c.ix[i]));
            s += ' '; append_number(s, static_cast<std::int64_t>(c.iy[i]));
            s += " 0";
        }
        s += '\n';
        if (s.size() > (1u << 20)) { out << s; s.clear(); }
    }
    if (c.has_velocities) {
        s += "\nVelocities\n\n";
        for (std::size_t i = 0; i < c.size(); ++i) {
            append_number(s, c.id[i]); s += ' ';
            append_number(s, c.vx[i]); s += ' ';
            append_number(s, c.vy[i]); s += " 0 0 0 ";
            append_number(s, c.omega[i]); s += '\n';
            if (s.size() > (1u << 20)) { out << s; s.clear(); }
        }
    }
    out << s;
}

// ---------------------------------------------------------------- binary
//
// Layout (version 1, little-endian, no padding):
//   char[8]  "GRANCONF"
//   u32      version (1)
//   u32      flags: 1 = image counters meaningful, 2 = velocities, 4 = reference box
//   u64      n
//   i64      timestep
//   f64      time
//   f64[4]   box xlo xhi ylo yhi
//   f64[4]   reference box xlo xhi ylo yhi
//   i64[n] id, i32[n] type, f64[n] x, f64[n] y, f64[n] radius, i32[n] ix, i32[n] iy,
//   and when flag 2: f64[n] vx, f64[n] vy, f64[n] omega
//   u64      checksum: FNV-1a over the preceding bytes taken as 64-bit words
//            (the tail, if any, zero-padded)

namespace {

constexpr std::uint32_t binary_version = 1;
constexpr std::size_t header_size = 8 + 4 + 4 + 8 + 8 + 8 + 32 + 32;
constexpr std::uint32_t flag_images = 1, flag_velocities = 2, flag_reference = 4;

std::size_t binary_size(std::uint64_t n, bool velocities)
{
    return header_size + n * (8 + 4 + 8 * 3 + 4 + 4) + (velocities ? n * 24 : 0) + 8;
}

template <class T> void put(std::string& s, const T& v)
{
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> void put_array(std::string& s, const std::vector<T>& v)
{
    s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

} // namespace

void write_binary(std::ostream& out, const Configuration& c)
{
    std::string s;
    const std::uint64_t n = c.size();
    s.reserve(binary_size(n, c.has_velocities));
    s.append(binary_magic);
    put(s, binary_version);
    std::uint32_t flags = (c.has_images ? flag_images : 0) | (c.has_velocities ? flag_velocities : 0) |
                          (c.has_reference ? flag_reference : 0);
    put(s, flags);
    put(s, n);
    put(s, c.timestep);
    put(s, c.time);
    for (double v : {c.box.xlo, c.box.xhi, c.box.ylo, c.box.yhi}) put(s, v);
    const Box& r = c.has_reference ? c.reference : c.box;
    for (double v : {r.xlo, r.xhi, r.ylo, r.yhi}) put(s, v);
    put_array(s, c.id);
    put_array(s, c.type);
    put_array(s, c.x);
    put_array(s, c.y);
    put_array(s, c.radius);
    put_array(s, c.ix);
    put_array(s, c.iy);
    if (c.has_velocities) {
        put_array(s, c.vx);
        put_array(s, c.vy);
        put_array(s, c.omega);
    }
    put(s, checksum64(s.data(), s.size()));
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

Configuration parse_binary(std::string_view data, const std::string& source)
{
    auto fail = [&](const std::string& what) { throw InputError(source, 0, what); };
    if (data.size() < header_size + 8) fail("truncated binary configuration (header incomplete)");
    if (data.substr(0, 8) != binary_magic) fail("not a binary configuration (bad magic)");
    std::size_t pos = 8;
    auto get = [&](auto& v) {
        std::memcpy(&v, data.data() + pos, sizeof v);
        pos += sizeof v;
    };
    std::uint32_t version, flags;
    std::uint64_t n;
    get(version);
    if (version != binary_version)
        fail("unsupported binary configuration version " + std::to_string(version) + " (this reader knows 1)");
    get(flags);
    if (flags & ~(flag_images | flag_velocities | flag_reference)) fail("unknown flags in binary header");
    get(n);
    Configuration c;
    c.has_images = flags & flag_images;
    c.has_velocities = flags & flag_velocities;
    c.has_reference = flags & flag_reference;
    // Check the size before allocating anything: a corrupt count must not cost memory.
    if (n > data.size() || binary_size(n, c.has_velocities) != data.size())
        fail("size mismatch: header says " + std::to_string(n) + " grains, which needs " +
             (n > data.size() ? std::string("more") : std::to_string(binary_size(n, c.has_velocities))) +
             " bytes, file has " + std::to_string(data.size()));
    std::uint64_t stored;
    std::memcpy(&stored, data.data() + data.size() - 8, 8);
    if (stored != checksum64(data.data(), data.size() - 8)) fail("checksum mismatch (corrupt file)");
    get(c.timestep);
    get(c.time);
    get(c.box.xlo); get(c.box.xhi); get(c.box.ylo); get(c.box.yhi);
    get(c.reference.xlo); get(c.reference.xhi); get(c.reference.ylo); get(c.reference.yhi);
    c.resize(n);
    auto get_array = [&](auto& v) {
        std::size_t bytes = v.size() * sizeof(v[0]);
        std::memcpy(v.data(), data.data() + pos, bytes);
        pos += bytes;
    };
    get_array(c.id);
    get_array(c.type);
    get_array(c.x);
    get_array(c.y);
    get_array(c.radius);
    get_array(c.ix);
    get_array(c.iy);
    if (c.has_velocities) {
        get_array(c.vx);
        get_array(c.vy);
        get_array(c.omega);
    }
    if (!std::isfinite(c.time)) fail("time is not finite");
    validate(c, source);
    return c;
}

Configuration parse_configuration(std::string_view data, const std::string& source)
{
    if (data.substr(0, 8) == binary_magic) return parse_binary(data, source);
    // Binary garbage is not a text dump either; say so rather than "expected ITEM".
    if (data.find('\0') != std::string_view::npos) throw InputError(source, 0, "not a configuration (binary data without the GRANCONF magic)");
    return parse_text_dump(data, source);
}

Configuration read_configuration(const std::string& path)
{
    return parse_configuration(read_all(path), path);
}

void write_configuration(std::ostream& out, const Configuration& c, ConfigFormat format)
{
    switch (format) {
    case ConfigFormat::binary: write_binary(out, c); break;
    case ConfigFormat::text: write_text_dump(out, c); break;
    case ConfigFormat::lammps_data: write_lammps_data(out, c); break;
    }
}

void write_configuration(const std::string& path, const Configuration& c, ConfigFormat format)
{
    Output out(path, format == ConfigFormat::binary);
    write_configuration(out.stream(), c, format);
    out.commit();
}

} // namespace gran::io
