// gran-cg: coarse-grain a triangle table's gradients over nested square cells.
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "strain/coarse.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-cg", "[OPTION]... [TRIANGLES]",
        "Coarse-grain TRIANGLES (a gran-grad table; - or nothing for standard input): at level\n"
        "k the cell is tiled by 2^k x 2^k cells (width W = Lx/2^k) aligned with the box's lower\n"
        "corner ('# origin'); a triangle belongs to the cell holding its centroid; a cell's\n"
        "gradient is the area-weighted mean of its triangles', its scale L = sqrt(their area).\n"
        "Per level: mean L, mean |div| and mean shear over the non-empty cells.\n"
        "div = dudx + dvdy; shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2), the true shear\n"
        "invariant (printed sources show a minus sign in the second square: that is rotation).");
    std::string input = "-", output, fields_text = "div,shear", map_file;
    std::optional<std::uint64_t> shuffle_seed, levels, map_level;
    int threads = 0, shuffles = 1;
    bool subtract_mean = false;
    tool.output_option(output);
    tool.threads_option(threads);
    tool.option("fields", fields_text, "LIST", "compute only these invariants: div, shear or both");
    tool.option("shuffle", shuffle_seed, "SEED", "null test: shuffle the gradients among the triangles first");
    tool.option("shuffles", shuffles, "N",
                "with --shuffle: the mean over N shuffles, seeds SEED .. SEED+N-1 (the triangles read once)");
    tool.flag("subtract-mean", subtract_mean,
              "the fluctuation field: subtract the area-weighted mean gradient of all triangles first "
              "(after --shuffle); level 0 (then zero) is left out");
    tool.option("levels", levels, "N", "levels 0 .. N-1 (default: down to about one triangle per cell, 4^k <= triangles)");
    tool.option("map-level", map_level, "K", "level of the per-cell map written with --map");
    tool.output_file_option("map", map_file, "FILE", "write the per-cell map of --map-level to FILE (- for standard output)");
    tool.positional("triangles", input);
    tool.epilog(
        "Output columns: level W L ncells div shear. The first row (level -1, W 0) is the mesh\n"
        "scale: every triangle its own cell (zero-area triangles left out). Then level 0 (the\n"
        "whole cell, W = Lx), 1, 2, ... A column is written only for each field asked.\n"
        "Map columns (--map): cx cy L div absdiv shear, one row per non-empty cell (x fastest):\n"
        "cx cy the cell centre, div signed, absdiv = |div|; '# cellsize Wx Wy' and '# level K'.\n"
        "--subtract-mean: the gradient minus the field's homogeneous part, its area-weighted\n"
        "mean (for a full periodic tiling the cell's own strain up to rounding; with rattler\n"
        "triangles dropped, the mean of those left). '# subtracted dudx dudy dvdx dvdy' records\n"
        "it, '# cell_strain' the cell's (Lx2/Lx - 1, 0, 0, Ly2/Ly - 1) when '# cell2' differs.\n"
        "--threads 0 (the default): one per core, for parsing the table.");
    tool.example("gran-diff a.gran b.gran | gran-grad | gran-cg");
    tool.example("gran-cg --subtract-mean triangles.txt -o fluct.txt");
    tool.example("gran-cg triangles.txt --fields shear --map-level 5 --map shear_map.txt -o scales.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require_non_negative("threads", threads);
        const auto fields = gran::strain::parse_fields(fields_text);
        if (!map_file.empty() && !map_level) throw gran::UsageError("--map needs --map-level K");
        if (map_file.empty() && map_level) throw gran::UsageError("--map-level needs --map FILE");
        if (shuffles < 1) throw gran::UsageError("--shuffles must be at least 1");
        if (shuffles > 1 && !shuffle_seed) throw gran::UsageError("--shuffles needs --shuffle SEED");
        if (map_file == "-" && (output.empty() || output == "-"))
            throw gran::UsageError("--map - needs -o FILE for the scale table");
        const int limit = gran::strain::max_level_limit;
        if (levels && (*levels < 1 || *levels > std::uint64_t(limit) + 1))
            throw gran::UsageError("--levels must be between 1 and " + std::to_string(limit + 1));
        if (map_level && *map_level > std::uint64_t(limit))
            throw gran::UsageError("--map-level must be between 0 and " + std::to_string(limit));
        auto tris = gran::strain::read_triangles(input, threads);
        const int deepest = levels ? int(*levels) - 1 : gran::strain::default_max_level(tris.size());
        std::vector<gran::strain::ScaleRow> rows;
        if (shuffle_seed)
            rows = gran::strain::coarse_grain_shuffled(tris, fields, deepest, *shuffle_seed, shuffles, subtract_mean);
        if (shuffle_seed) gran::strain::shuffle_gradients(tris, *shuffle_seed);  // the map shows the first shuffle
        std::optional<gran::strain::Gradient> subtracted, cell_strain;
        if (subtract_mean) {
            subtracted = gran::strain::subtract_mean_gradient(tris);
            if (tris.box2.lx() != tris.box.lx() || tris.box2.ly() != tris.box.ly())
                cell_strain = gran::strain::cell_gradient(tris);
        }
        if (!shuffle_seed) rows = gran::strain::coarse_grain(tris, fields, deepest);
        if (subtract_mean) gran::strain::drop_whole_cell(rows);
        std::optional<gran::io::Output> map_out;
        if (!map_file.empty()) {
            map_out.emplace(map_file);
            gran::strain::write_cell_map(map_out->stream(), gran::strain::cell_map(tris, fields, int(*map_level)),
                                         fields, tris.box, int(*map_level));
        }
        gran::io::Output out(output);
        gran::strain::ScaleTableNotes notes;
        notes.shuffle_seed = shuffle_seed ? &*shuffle_seed : nullptr;
        notes.shuffles = shuffles;
        notes.subtracted = subtracted ? &*subtracted : nullptr;
        notes.cell_strain = cell_strain ? &*cell_strain : nullptr;
        gran::strain::write_scale_table(out.stream(), rows, fields, tris.box, notes);
        gran::io::commit_all({map_out ? &*map_out : nullptr, &out}); // both complete before either is in place
    });
}
