// analysis_stages: where the time of `gran-diff A B | gran-grad | gran-cg` goes,
// stage by stage in one process (median of repeated runs, milliseconds).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/input.hpp"
#include "io/table.hpp"
#include "strain/coarse.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"
#include "strain/triangulation.hpp"

namespace {

double median_ms(int repeats, const std::function<void()>& f)
{
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

} // namespace

int main(int argc, char** argv)
{
    gran::cli::Tool tool("analysis_stages", "[OPTION]... A B",
        "Time each stage of the strain analysis of the pair A B (median of --repeats runs).");
    std::string a, b;
    int repeats = 5;
    tool.option("repeats", repeats, "R", "runs per stage");
    tool.positional("a", a);
    tool.positional("b", b);
    return tool.run(argc, argv, [&] {
        using namespace gran;
        std::string da, db;
        io::Configuration ca, cb;
        strain::DisplacementField d;
        std::string dtext, ttext;
        io::Table dtable, ttable;
        std::vector<strain::PeriodicTriangle> tris;
        strain::TriangleField field;
        std::vector<strain::ScaleRow> rows;
        strain::TriangulationInfo info;
        struct Stage { const char* name; double ms; };
        std::vector<Stage> stages;
        auto stage = [&](const char* name, const std::function<void()>& f) { stages.push_back({name, median_ms(repeats, f)}); };
        stage("diff: read A and B", [&] { da = io::read_all(a); db = io::read_all(b); ca = io::parse_configuration(da, a); cb = io::parse_configuration(db, b); });
        stage("diff: match and unwrap", [&] { d = strain::displacements(ca, cb, a, b); });
        stage("diff: write table", [&] { std::ostringstream s; strain::write_displacements(s, d, 1); dtext = s.str(); });
        stage("grad: parse table", [&] { dtable = io::parse_table(dtext, "d"); d = strain::displacements_from_table(dtable); });
        stage("grad: triangulate (CGAL)", [&] { tris = strain::periodic_delaunay(d.x, d.y, d.box, &d.id, &info); });
        stage("grad: gradients and sort", [&] { field = strain::triangle_gradients(d, tris); });
        stage("grad: write table", [&] { std::ostringstream s; strain::write_triangles(s, field, 1); ttext = s.str(); });
        stage("cg: parse table", [&] { ttable = io::parse_table(ttext, "t"); field = strain::triangles_from_table(ttable); });
        stage("cg: coarse-grain", [&] { rows = strain::coarse_grain(field, {}, strain::default_max_level(field.size())); });
        double total = 0;
        for (const auto& s : stages) total += s.ms;
        std::printf("# grains %zu triangles %zu ghosts %zu attempts %d\n", d.size(), field.size(), info.ghosts, info.attempts);
        std::printf("# stage ms share\n");
        for (const auto& s : stages) std::printf("%-28s %8.2f %5.1f%%\n", s.name, s.ms, 100 * s.ms / total);
        std::printf("%-28s %8.2f\n", "total (in process)", total);
    });
}
