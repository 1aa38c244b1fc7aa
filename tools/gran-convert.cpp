// gran-convert: convert configurations between the text dump and the binary format,
// or describe one with --info.
#include <cmath>
#include <iostream>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-convert", "[OPTION]... [IN]",
        "Convert a configuration IN (LAMMPS text dump or .gran binary, detected from the\n"
        "content; - or nothing for standard input) to the format named by --to or by the\n"
        "extension of -o: .gran binary, .dump or .lammpstrj text dump, .data LAMMPS data file;\n"
        "any other extension needs --to (it is not guessed). Every field is copied exactly:\n"
        "positions, radii, ids, types, image counters (only when IN has them), velocities, the\n"
        "time and the reference box. With --info, print a summary instead.");
    std::string input = "-", output, to;
    bool info = false;
    tool.output_option(output, false);
    tool.option("to", to, "FORMAT",
                "binary, text (alias lammps-dump) or lammps-data (default: from -o's extension;\n"
                "text on standard output)");
    tool.flag("info", info, "print N, the time, the cell, the packing fraction and the size range");
    tool.positional("in", input);
    tool.epilog(
        "Text dump: ITEM: TIME (when not 0), ITEM: ATOMS id type x y z radius [ix iy]\n"
        "[vx vy omegaz], and after the rows ITEM: REFERENCE BOX (xlo xhi, ylo yhi) when the\n"
        "configuration has a strain origin; LAMMPS's read_dump reads it (fields x y, and ix iy;\n"
        "not radius, which read_dump cannot take), as do ASE and OVITO.\n"
        "LAMMPS data: atom_style sphere for dimension 2 (z in [-0.5, 0.5]), id type diameter\n"
        "density x y z [ix iy iz], and Velocities when IN has them; density 1 is the mass per\n"
        "area, so follow read_data with 'set group all density/disc 1.0'. The time and the\n"
        "reference box have no place in a data file.");
    tool.example("gran-convert sample.gran -o sample.dump");
    tool.example("gran-convert sample.gran -o sample.data      # then in LAMMPS: read_data sample.data");
    tool.example("gran-convert --info sample.dump");
    return tool.run(argc, argv, [&] {
        using gran::io::ConfigFormat;
        ConfigFormat format = ConfigFormat::text;
        if (!to.empty()) {
            const auto named = gran::io::format_named(to);
            if (!named) throw gran::UsageError("--to must be 'binary', 'text' or 'lammps-data', not '" + to + "'");
            format = *named;
        } else if (!output.empty() && output != "-" && !info) {
            const auto from_name = gran::io::output_format_of(output);
            if (!from_name)
                throw gran::UsageError("cannot tell the format of '" + output +
                                       "' from its extension (.gran, .dump, .lammpstrj, .data): give --to");
            format = *from_name;
        }
        auto c = gran::io::read_configuration(input);
        if (info) {
            double disk_area = 0, rmin = INFINITY, rmax = 0;
            for (double r : c.radius) {
                disk_area += M_PI * r * r;
                rmin = std::min(rmin, r);
                rmax = std::max(rmax, r);
            }
            gran::io::Output out(output);
            auto& os = out.stream();
            using gran::cli::format_number;
            os << "n " << c.size() << "\n"
               << "timestep " << c.timestep << "\n"
               << "time " << format_number(c.time) << "\n"
               << "cell " << format_number(c.box.lx()) << " " << format_number(c.box.ly()) << "\n"
               << "origin " << format_number(c.box.xlo) << " " << format_number(c.box.ylo) << "\n";
            if (c.has_reference)
                os << "reference_cell " << format_number(c.reference.lx()) << " " << format_number(c.reference.ly()) << "\n";
            os << "image_counters " << (c.has_images ? "yes" : "no") << "\n"
               << "velocities " << (c.has_velocities ? "yes" : "no") << "\n"
               << "packing_fraction " << format_number(disk_area / c.box.area()) << "\n";
            if (c.size())
                os << "diameter_min " << format_number(2 * rmin) << "\n"
                   << "diameter_max " << format_number(2 * rmax) << "\n";
            out.commit();
            return;
        }
        gran::io::write_configuration(output, c, format);
    });
}
