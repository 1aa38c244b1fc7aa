// gran-d2min: per-grain strain, the Falk-Langer D^2_min and best affine deformation.
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "strain/d2min.hpp"
#include "strain/displacement.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-d2min", "[OPTION]... [DISPLACEMENTS | A B]",
        "Per-grain strain of DISPLACEMENTS (a gran-diff table; - or nothing for standard input)\n"
        "or of configuration A with B's displacements (Falk & Langer 1998, OVITO's atomic strain):\n"
        "for each grain, the best affine deformation F of the vectors to its neighbours within\n"
        "--cutoff at t1 (periodic), and D^2_min, the sum of the squared residuals of that fit.");
    std::string input = "-", second, output;
    std::optional<double> cutoff;
    tool.output_option(output);
    tool.option("cutoff", cutoff, "RC", "neighbours closer than RC at t1 (required; e.g. 1.5 mean diameters)");
    tool.positional("displacements", input);
    tool.positional("b", second);
    tool.epilog(
        "With d0 = r_j - r_i at t1 and d = d0 + u_j - u_i at t2 (a periodic image's u with the\n"
        "cell's deformation): X = sum d d0^T, Y = sum d0 d0^T, F = X Y^-1, D^2_min = sum |d - F d0|^2.\n"
        "Output columns: id x y d2min dudx dudy dvdx dvdy div shear n; rows sorted by id.\n"
        "dudx ... = F - I; div = dudx + dvdy; shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2) (as\n"
        "gran-cg); n: the neighbours used. Metadata: # cutoff, # cell, # origin, # cell2, # origin2.\n"
        "A grain with fewer than two neighbours, or all on one line: exit 1 (raise --cutoff).\n"
        "The cutoff must be below half the shorter cell side.");
    tool.example("gran-d2min --cutoff 3 a.gran b.gran -o grains.txt");
    tool.example("gran-diff a.dump b.dump | gran-d2min --cutoff 3");
    return tool.run(argc, argv, [&] {
        if (!cutoff) throw gran::UsageError("--cutoff RC is required");
        gran::cli::require_positive("cutoff", *cutoff);
        gran::strain::DisplacementField d;
        if (second.empty()) {
            d = gran::strain::read_displacements(input);
        } else {
            if (input == "-" && second == "-") throw gran::UsageError("A and B cannot both be standard input");
            auto a = gran::io::read_configuration(input);
            auto b = gran::io::read_configuration(second);
            d = gran::strain::displacements(a, b, input, second);
        }
        auto g = gran::strain::d2min(d, *cutoff);
        gran::io::Output out(output);
        gran::strain::write_grain_strain(out.stream(), g);
        out.commit();
    });
}
