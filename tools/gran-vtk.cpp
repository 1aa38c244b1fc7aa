// gran-vtk: export a triangulated strain field to VTK (.vtu) for ParaView, one window
// or a series of windows with a .pvd collection.
#include <cstdio>
#include <memory>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"
#include "strain/vtk.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-vtk", "[OPTION]... [TRIANGLES | A B | --series FILE.pvd C1 C2 C3...]",
        "Write the triangulated strain field as a VTK unstructured grid (.vtu) that ParaView\n"
        "opens as it is: one triangle per row of TRIANGLES (a gran-grad --vertices table; - or\n"
        "nothing for standard input), or of the periodic triangulation of configuration A with\n"
        "B's displacements. Triangles crossing the boundary keep their vertices outside the cell.\n"
        "With --series, every consecutive pair of configurations is a window, written beside\n"
        "FILE.pvd as FILE_0000.vtu, FILE_0001.vtu, ..., and FILE.pvd lists them for ParaView.");
    std::string input = "-", second, output, series;
    std::vector<std::string> more;
    bool binary = false;
    tool.output_option(output, false);
    tool.output_file_option("series", series, "FILE.pvd", "write a .vtu per window and the collection FILE.pvd");
    tool.flag("binary", binary, "raw appended binary data instead of ASCII (smaller, faster)");
    tool.positional("triangles", input);
    tool.positional("b", second);
    tool.positionals("configurations", more, 0);
    tool.epilog(
        "Cell data: div = dudx + dvdy; shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2) (the true\n"
        "shear invariant; a minus sign in the second square would measure rotation);\n"
        "rot = dvdx - dudy; area; dudx dudy dvdx dvdy; ids (the three vertex grain ids).\n"
        "Point data (from configurations A B): displacement (u, v, 0) of each vertex, a periodic\n"
        "image's with the cell's deformation. Field data: time, time2, and when both carry a\n"
        "strain origin eps1 = 1 - Ly/Ly_ref at t1 and width (eps1 at t2 minus eps1 at t1).\n"
        "In the .pvd, each window's time step is its eps1 (its time without a strain origin).");
    tool.example("gran-vtk a.gran b.gran --binary -o field.vtu");
    tool.example("gran-grad --vertices a.gran b.gran | gran-vtk -o field.vtu");
    tool.example("gran-vtk --series run.pvd snaps/snap_*.gran      # then: paraview run.pvd");
    return tool.run(argc, argv, [&] {
        namespace s = gran::strain;
        auto window = [&](const std::string& na, const std::string& nb, s::VtuExtras& extras) {
            if (na == "-" && nb == "-") throw gran::UsageError("A and B cannot both be standard input");
            auto a = gran::io::read_configuration(na);
            auto b = gran::io::read_configuration(nb);
            auto d = s::displacements(a, b, na, nb);
            auto field = s::triangulate_gradients(d, true);
            extras.displacement = s::vertex_displacements(field, d);
            extras.field = s::window_field_data(a, b);
            return field;
        };
        if (!series.empty()) {
            if (!output.empty()) throw gran::UsageError("--series and -o exclude each other");
            if (series.size() < 5 || series.compare(series.size() - 4, 4, ".pvd") != 0)
                throw gran::UsageError("--series needs a file name ending in .pvd");
            std::vector<std::string> configs{input, second};
            configs.insert(configs.end(), more.begin(), more.end());
            if (second.empty()) throw gran::UsageError("--series needs at least two configurations");
            const std::string stem = series.substr(0, series.size() - 4);
            const std::string base = stem.substr(stem.find_last_of('/') == std::string::npos ? 0 : stem.find_last_of('/') + 1);
            // Every file is committed only once all windows are written: a failure leaves none.
            std::vector<s::PvdEntry> entries;
            std::vector<std::unique_ptr<gran::io::Output>> files;
            for (std::size_t k = 0; k + 1 < configs.size(); ++k) {
                s::VtuExtras extras;
                auto field = window(configs[k], configs[k + 1], extras);
                char suffix[32];
                std::snprintf(suffix, sizeof suffix, "_%04zu.vtu", k);
                files.push_back(std::make_unique<gran::io::Output>(stem + suffix, binary));
                s::write_vtu(files.back()->stream(), field, binary, extras);
                entries.push_back({extras.field.front().second, base + suffix}); // eps1, else time
            }
            files.push_back(std::make_unique<gran::io::Output>(series));
            s::write_pvd(files.back()->stream(), entries);
            for (auto& f : files) f->commit();
            return;
        }
        if (!more.empty()) throw gran::UsageError("unexpected argument '" + more.front() + "' (a series needs --series)");
        s::TriangleField field;
        s::VtuExtras extras;
        if (second.empty()) {
            field = s::read_triangles(input);
            if (!field.has_vertices)
                throw gran::InputError(input, 0, "no vertex columns x1 y1 x2 y2 x3 y3 (write the table with gran-grad --vertices)");
        } else {
            field = window(input, second, extras);
        }
        gran::io::Output out(output, binary);
        s::write_vtu(out.stream(), field, binary, extras);
        out.commit();
    });
}
