// gran-band: the shear band of a coarse-grained map, its direction and its width.
#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "strain/band.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-band", "[OPTION]... [MAP]",
        "Find the band of MAP (a gran-cg --map table; - or nothing for standard input) and\n"
        "measure its width. In the periodic cell a straight band follows a lattice direction:\n"
        "the lines s = frac(p x/Lx + q y/Ly) = const. For every primitive (p, q) up to\n"
        "--max-index the cells are averaged along those lines; the direction whose profile\n"
        "varies most is the candidate. It is a band when shuffling the values among the cells\n"
        "gives that much variance (in any direction) in at most a fraction --alpha of\n"
        "--permutations maps, and when --min-coverage of the cells on its peak line are above\n"
        "half maximum (a hot spot is not a band). The width is the full width at half maximum\n"
        "of the profile above its median; a band narrower than one map cell across it is\n"
        "flagged (below_resolution 1), since the map cannot resolve it.");
    std::string input = "-", output, field = "shear";
    gran::strain::BandOptions o;
    double unit = 1;
    tool.output_option(output);
    tool.seed_option(o.seed);
    tool.option("field", field, "NAME", "the map column to analyse");
    tool.option("max-index", o.max_index, "K", "directions (p, q) with |p|, |q| <= K");
    tool.option("permutations", o.permutations, "M", "shuffled maps of the existence test");
    tool.option("alpha", o.alpha, "A", "a band needs a permutation p-value <= A", false);
    tool.option("min-coverage", o.min_coverage, "F", "a band needs this fraction of its peak line above half maximum", false);
    tool.option("length-unit", unit, "D", "write lengths in units of D (for example D_max)", false);
    tool.positional("map", input);
    tool.epilog(
        "Defaults: --alpha 0.01, --min-coverage 0.5, --length-unit 1.\n"
        "Output: '# param value' lines: found (1 or 0), width (the FWHM, or 'none' without a\n"
        "band), resolution (a map cell's extent across the band), below_resolution (1 when\n"
        "width < resolution), p, q, angle (of the band from the x axis, degrees), spacing\n"
        "(between lines s = const), bin (the profile's step), position (s of the peak),\n"
        "contrast ((peak - median)/median), coverage, p_value.");
    tool.example("gran-cg tri.txt --fields shear --map-level 5 --map map.txt -o cg.txt && gran-band map.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require(o.max_index >= 1 && o.max_index <= 16, "--max-index must be between 1 and 16");
        gran::cli::require(o.permutations >= 19, "--permutations must be at least 19");
        gran::cli::require(o.alpha > 0 && o.alpha < 1, "--alpha must be between 0 and 1");
        gran::cli::require(o.min_coverage >= 0 && o.min_coverage <= 1, "--min-coverage must be between 0 and 1");
        gran::cli::require_positive("length-unit", unit);
        const auto map = gran::strain::grid_map_from_table(gran::io::read_table(input), field);
        const auto band = gran::strain::measure_band(map, o);
        gran::io::Output out(output);
        gran::strain::write_band(out.stream(), band, map, unit);
        out.commit();
    });
}
