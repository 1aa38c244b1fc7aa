// gran-vtk: export a triangulated strain field to VTK (.vtu) for ParaView.
#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"
#include "strain/vtk.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-vtk", "[OPTION]... [TRIANGLES | A B]",
        "Write the triangulated strain field as a VTK unstructured grid (.vtu) that ParaView\n"
        "opens as it is: one triangle per row of TRIANGLES (a gran-grad --vertices table; - or\n"
        "nothing for standard input), or of the periodic triangulation of configuration A with\n"
        "B's displacements. Triangles crossing the boundary keep their vertices outside the cell.");
    std::string input = "-", second, output;
    bool binary = false;
    tool.output_option(output);
    tool.flag("binary", binary, "raw appended binary data instead of ASCII (smaller, faster)");
    tool.positional("triangles", input);
    tool.positional("b", second);
    tool.epilog(
        "Cell data: div = dudx + dvdy; shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2) (the true\n"
        "shear invariant; a minus sign in the second square would measure rotation);\n"
        "rot = dvdx - dudy; area; dudx dudy dvdx dvdy; ids (the three vertex grain ids).");
    tool.example("gran-vtk a.gran b.gran --binary -o field.vtu");
    tool.example("gran-grad --vertices a.gran b.gran | gran-vtk -o field.vtu");
    return tool.run(argc, argv, [&] {
        gran::strain::TriangleField field;
        if (second.empty()) {
            field = gran::strain::read_triangles(input);
            if (!field.has_vertices)
                throw gran::InputError(input, 0, "no vertex columns x1 y1 x2 y2 x3 y3 (write the table with gran-grad --vertices)");
        } else {
            if (input == "-" && second == "-") throw gran::UsageError("A and B cannot both be standard input");
            auto a = gran::io::read_configuration(input);
            auto b = gran::io::read_configuration(second);
            field = gran::strain::triangulate_gradients(gran::strain::displacements(a, b, input, second), true);
        }
        gran::io::Output out(output, binary);
        gran::strain::write_vtu(out.stream(), field, binary);
        out.commit();
    });
}
