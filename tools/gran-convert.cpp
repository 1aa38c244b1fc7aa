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
        "extension of -o (.gran binary, anything else text). Positions and every other\n"
        "value are copied exactly. With --info, print a summary instead.");
    std::string input = "-", output, to;
    bool info = false;
    tool.output_option(output);
    tool.option("to", to, "FORMAT", "binary or text (default: from -o's extension; text on standard output)");
    tool.flag("info", info, "print N, the cell, the packing fraction and the size range");
    tool.positional("in", input);
    tool.example("gran-convert sample.gran -o sample.dump");
    tool.example("gran-convert --info sample.dump");
    return tool.run(argc, argv, [&] {
        gran::io::ConfigFormat format = gran::io::format_from_extension(output);
        if (to == "binary") format = gran::io::ConfigFormat::binary;
        else if (to == "text") format = gran::io::ConfigFormat::text;
        else if (!to.empty()) throw gran::UsageError("--to must be 'binary' or 'text'");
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
               << "cell " << format_number(c.box.lx()) << " " << format_number(c.box.ly()) << "\n"
               << "origin " << format_number(c.box.xlo) << " " << format_number(c.box.ylo) << "\n"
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
