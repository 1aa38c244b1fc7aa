// gran-diff: the displacement of every grain between two configurations.
#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "strain/displacement.hpp"
#include "strain/precision.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-diff", "[OPTION]... A B",
        "Displacements of the grains from configuration A (time t1) to B (t2). Each may be a\n"
        "LAMMPS text dump or a .gran binary (detected from the content; - for standard input).\n"
        "Grains are matched by id, in any order. With image counters (ix iy) in both files the\n"
        "motion is unwrapped with them; otherwise the image of the grain in B nearest to the\n"
        "affine image of its position in A is taken (the boxes may move and change size), and\n"
        "a grain that moved more than a quarter of the cell beyond the affine motion is refused.\n"
        "Different grain sets or non-finite values: exit 1.");
    std::string a = "-", b, output;
    int threads = 0;
    tool.output_option(output);
    tool.threads_option(threads);
    tool.positional("a", a);
    tool.positional("b", b);
    tool.epilog(
        "Output columns: id x y u v r, rows sorted by id. x y: the position at t1 wrapped into\n"
        "A's box; u v: the displacement of that copy (an image at (x, y) + h1*n moves by\n"
        "(u, v) + (h2 - h1)*n, h the diagonal cell matrix); r: the radius. Metadata:\n"
        "'# cell Lx Ly' and '# origin xlo ylo' (A's box), '# cell2' and '# origin2' (B's box).\n"
        "--threads 0 (the default): one per core, for formatting the table.\n"
        "Precision: when the coordinates carry fewer than 15 significant digits (a LAMMPS dump at\n"
        "its default %g has 6), their rounding is set against the non-affine displacements and a\n"
        "warning on standard error gives the ratio when it exceeds 1 % (unless -q); write dumps\n"
        "with 'dump_modify ID format float %.17g'.");
    tool.example("gran-diff snap_0.gran snap_1.gran | gran-grad | gran-cg");
    tool.example("gran-diff a.dump b.dump -o displacements.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require_non_negative("threads", threads);
        if (b.empty()) throw gran::UsageError("expected two configurations A B");
        if (a == "-" && b == "-") throw gran::UsageError("A and B cannot both be standard input");
        auto ca = gran::io::read_configuration(a);
        auto cb = gran::io::read_configuration(b);
        auto d = gran::strain::displacements(ca, cb, a, b);
        const auto warning = gran::strain::precision_warning(gran::strain::estimate_precision(
            d, gran::strain::coordinate_rounding(ca.x, ca.y), gran::strain::coordinate_rounding(cb.x, cb.y)));
        if (!warning.empty()) tool.message(warning);
        gran::io::Output out(output);
        gran::strain::write_displacements(out.stream(), d, threads);
        out.commit();
    });
}
