// Grain configurations: a LAMMPS-compatible text dump and a versioned,
// little-endian binary format (.gran). Readers detect the format from the content.
#pragma once
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/box.hpp"

namespace gran::io {

/// One frame of grains in a periodic box, structure of arrays.
struct Configuration {
    Box box;
    std::int64_t timestep = 0;
    double time = 0;                      ///< simulated time (text: ITEM: TIME, absent = 0)
    bool has_images = false;              ///< ix, iy came from the file
    bool has_velocities = false;          ///< vx, vy, omega came from the file
    bool has_reference = false;           ///< reference box (strain origin) is set
    Box reference;                        ///< the box at zero strain (text: ITEM: REFERENCE BOX)
    std::vector<std::int64_t> id;
    std::vector<std::int32_t> type;
    std::vector<double> x, y, radius;
    std::vector<std::int32_t> ix, iy;     ///< image counters (zeros when absent)
    std::vector<double> vx, vy, omega;    ///< empty unless has_velocities

    std::size_t size() const { return id.size(); }
    void resize(std::size_t n);
    /// Unwrapped position of grain i: x + ix * Lx (and y).
    double x_unwrapped(std::size_t i) const { return x[i] + ix[i] * box.lx(); }
    double y_unwrapped(std::size_t i) const { return y[i] + iy[i] * box.ly(); }
};

/// text: a LAMMPS text dump (read and written); binary: .gran (read and written);
/// lammps_data: a LAMMPS data file, atom_style sphere (written only).
enum class ConfigFormat { text, binary, lammps_data };

/// Magic bytes at the start of a binary configuration.
inline constexpr std::string_view binary_magic = "GRANCONF";

/// Read a configuration from path ("-" = standard input), detecting the format.
/// Throws InputError(path, line, ...) for anything malformed.
Configuration read_configuration(const std::string& path);
/// Parse from memory; source names the input in messages.
Configuration parse_configuration(std::string_view data, const std::string& source);
Configuration parse_text_dump(std::string_view text, const std::string& source);
Configuration parse_binary(std::string_view data, const std::string& source);

/// Check the invariants every reader enforces (finite values, positive radii,
/// unique ids, a proper box); throws InputError(source, 0, ...).
void validate(const Configuration& c, const std::string& source);

/// The text dump, exact to the last bit for every field: `ITEM: TIME` first when time is
/// not 0 (LAMMPS's dump_modify time form), `ITEM: ATOMS id type x y z radius [ix iy]
/// [vx vy omegaz]` (image counters only when has_images), and after the rows, when
/// has_reference, `ITEM: REFERENCE BOX` with two lines `xlo xhi`, `ylo yhi`.
void write_text_dump(std::ostream& out, const Configuration& c);
/// A LAMMPS data file for `atom_style sphere` in a 2D run (`dimension 2`, z in
/// [-0.5, 0.5]): `id type diameter density x y z [ix iy iz]`, density 1 (the mass per
/// area; LAMMPS takes it per volume, so follow read_data with `set group all
/// density/disc 1.0`), a Velocities section (vx vy 0 0 0 omega) when has_velocities.
/// Every number at full precision. Throws Failure for ids or types that are not positive.
void write_lammps_data(std::ostream& out, const Configuration& c);
void write_binary(std::ostream& out, const Configuration& c);
void write_configuration(std::ostream& out, const Configuration& c, ConfigFormat format);
/// Write to path atomically ("" or "-" = standard output).
void write_configuration(const std::string& path, const Configuration& c, ConfigFormat format);

/// Format from a file name: ".gran" binary, ".dump" (or anything else) text.
ConfigFormat format_from_extension(const std::string& path);
/// Output format from a file name, without guessing: ".gran" binary, ".dump" and
/// ".lammpstrj" text, ".data" lammps_data; nullopt for anything else.
std::optional<ConfigFormat> output_format_of(const std::string& path);
/// A format by name: binary (gran), text (dump, lammps-dump), lammps-data (data).
std::optional<ConfigFormat> format_named(std::string_view name);

} // namespace gran::io
