// gran-grad: periodic Delaunay triangulation of the grain centres and the
// displacement gradient of every triangle.
#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"
#include "strain/precision.hpp"
#include "strain/rattlers.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-grad", "[OPTION]... [DISPLACEMENTS | A B]",
        "Triangulate the grain centres of DISPLACEMENTS (a gran-diff table; - or nothing for\n"
        "standard input), or of configuration A with B's displacements, with the periodic\n"
        "Delaunay triangulation of the rectangular cell (CGAL, exact predicates): every triangle\n"
        "of the periodic tiling once, 2N triangles covering the cell, lattices included. Writes\n"
        "each triangle's displacement gradient (that of the linear interpolant); a periodic\n"
        "image at r + h1*n is displaced by u + (h2 - h1)*n, so boundary triangles carry the\n"
        "cell's deformation.");
    std::string input = "-", second, output, rattlers = "keep";
    bool vertices = false;
    int threads = 0, min_contacts = 2;
    tool.output_option(output);
    tool.threads_option(threads);
    tool.flag("vertices", vertices, "add the columns x1 y1 x2 y2 x3 y3 (vertex positions, for maps)");
    tool.option("rattlers", rattlers, "CHOICE",
                "keep, drop-triangles (leave out triangles with a rattler vertex) or drop-grains\n"
                "(triangulate without the rattlers)");
    tool.option("rattler-min-contacts", min_contacts, "K",
                "a grain with fewer than K contacts among the non-rattlers is a rattler");
    tool.positional("displacements", input);
    tool.positional("b", second);
    tool.epilog(
        "Output columns: i j k cx cy area dudx dudy dvdx dvdy. i j k: vertex grain ids,\n"
        "counter-clockwise, smallest first; cx cy: centroid wrapped into the cell; dudx = du/dx\n"
        "etc. Rows sorted by (i, j, k). Metadata: # cell, # origin, # cell2, # origin2.\n"
        "Invariants (gran-cg): div = dudx + dvdy; shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2)\n"
        "(the true shear invariant; a minus sign in the second square would measure rotation).\n"
        "Degenerate triangles (|2*area| <= 1e-12 * longest edge^2) get area |2*area|/2 and the\n"
        "least-squares gradient along their longest edge: never NaN. Points closer than\n"
        "2^-42 of the cell are refused (exit 1). --threads 0 (the default): one per core, for\n"
        "parsing and formatting the tables.\n"
        "Rattlers (--rattlers drop-*): from the t1 positions and radii, contacts are the pairs\n"
        "with overlap r_i + r_j - |r_ij| > 0 (periodic); grains with fewer than K contacts are\n"
        "removed repeatedly until none is left below K. Metadata: # rattlers FRACTION COUNT N,\n"
        "# rattler_choice, # rattler_min_contacts; a one-line note on standard error unless -q.\n"
        "keep (the default) looks for no rattler and writes exactly the full table.\n"
        "Precision: when the positions carry fewer than 15 significant digits (a LAMMPS dump at\n"
        "its default %g has 6), the noise their rounding adds to each triangle's gradient is\n"
        "estimated (var du/dx = sigma^2 sum (dphi/dx)^2) and a warning on standard error gives the\n"
        "bias it implies on the RMS shear and div when over 1 % (unless -q); write dumps with\n"
        "'dump_modify ID format float %.17g'.");
    tool.example("gran-diff a.gran b.gran | gran-grad | gran-cg");
    tool.example("gran-grad a.dump b.dump -o triangles.txt");
    tool.example("gran-grad --rattlers drop-triangles a.gran b.gran | gran-cg");
    return tool.run(argc, argv, [&] {
        gran::cli::require_non_negative("threads", threads);
        const auto choice = gran::strain::parse_rattler_choice(rattlers);
        if (min_contacts < 1) throw gran::UsageError("--rattler-min-contacts must be at least 1");
        gran::strain::DisplacementField d;
        gran::strain::Rounding round_a, round_b;
        if (second.empty()) {
            d = gran::strain::read_displacements(input, threads);
            round_a = round_b = gran::strain::coordinate_rounding(d.x, d.y); // t2 taken as rounded alike
        } else {
            if (input == "-" && second == "-") throw gran::UsageError("A and B cannot both be standard input");
            auto a = gran::io::read_configuration(input);
            auto b = gran::io::read_configuration(second);
            d = gran::strain::displacements(a, b, input, second);
            round_a = gran::strain::coordinate_rounding(a.x, a.y);
            round_b = gran::strain::coordinate_rounding(b.x, b.y);
        }
        auto precision = gran::strain::estimate_precision(d, round_a, round_b);
        const bool check = precision.sigma_u > 0; // the bias needs the vertices; written only if asked
        if (choice != gran::strain::RattlerChoice::keep && !d.has_radius)
            throw gran::InputError(input, 0, "no column r: the rattlers' contacts need the grain radii");
        gran::strain::RattlerReport rep;
        auto field = gran::strain::triangulate_gradients(d, choice, min_contacts, vertices || check, &rep);
        if (check) {
            gran::strain::estimate_gradient_bias(precision, field);
            if (const auto warning = gran::strain::precision_warning(precision); !warning.empty()) tool.message(warning);
            if (!vertices) {
                field.has_vertices = false;
                field.vertices.clear();
            }
        }
        if (choice != gran::strain::RattlerChoice::keep) tool.message(gran::strain::describe(rep, choice, min_contacts));
        gran::io::Output out(output);
        gran::strain::write_triangles(out.stream(), field, threads);
        out.commit();
    });
}
