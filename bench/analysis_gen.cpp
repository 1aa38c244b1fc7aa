// analysis_gen: a synthetic pair of configurations for the strain-analysis
// benchmarks and the shipped samples: a jittered polydisperse packing-like set at
// t1 and, at t2, the same grains after an affine deformation of a moving cell plus
// a smooth periodic fluctuation and a little noise, wrapped into the t2 box.
#include <cmath>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "io/config.hpp"
#include "io/numbers.hpp"
#include "io/output.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("analysis_gen", "[OPTION]... A B",
        "Write a synthetic configuration pair A (t1) and B (t2) with N grains (format from the\n"
        "extension: .gran binary, anything else a LAMMPS text dump).");
    long n = 10000;
    std::uint64_t seed = 1;
    double strain = 1e-3, fluct = 0.02, noise = 0.002, x0 = 0, y0 = 0, shift = 0.37;
    bool no_images = false;
    std::string a, b;
    tool.option("grains,n", n, "N", "number of grains");
    tool.seed_option(seed);
    tool.option("strain", strain, "E", "axial (y) compression of the cell from A to B; x expands by E/2");
    tool.option("fluct", fluct, "F", "amplitude of the smooth periodic fluctuation (length units)");
    tool.option("noise", noise, "S", "amplitude of the random displacement per grain");
    tool.option("x0", x0, "X", "box lower corner x at t1");
    tool.option("y0", y0, "Y", "box lower corner y at t1");
    tool.option("shift", shift, "D", "the box corner moves by (D, -D/2) from A to B");
    tool.flag("no-images", no_images, "write no image counters (the reader must use the minimum image)");
    tool.positional("a", a, false);
    tool.positional("b", b, false);
    return tool.run(argc, argv, [&] {
        if (a.empty() || b.empty()) throw gran::UsageError("expected the two output files A B");
        if (n < 1) throw gran::UsageError("-n must be positive");
        gran::Random rng(seed);
        // Grid of nx × ny sites, about 2.2 diameters² per grain for radii in [0.5, 1.5].
        const long nx = std::lround(std::ceil(std::sqrt(static_cast<double>(n) * 1.1)));
        const long ny = (n + nx - 1) / nx;
        const double spacing = 2.1;
        gran::io::Configuration c1;
        c1.box = {x0, x0 + nx * spacing, y0, y0 + ny * spacing * 1.05};
        c1.has_images = !no_images;
        c1.resize(static_cast<std::size_t>(n));
        const double lx = c1.box.lx(), ly = c1.box.ly();
        std::vector<std::int64_t> ids(static_cast<std::size_t>(n));
        for (long i = 0; i < n; ++i) ids[static_cast<std::size_t>(i)] = 1 + 3 * i;
        rng.shuffle(ids); // ids in no particular order
        for (long s = 0; s < n; ++s) {
            const auto i = static_cast<std::size_t>(s);
            const long gx = s % nx, gy = s / nx;
            c1.id[i] = ids[i];
            c1.type[i] = 1;
            c1.radius[i] = rng.uniform(0.5, 1.5);
            double x = x0 + (gx + 0.5 + rng.uniform(-0.3, 0.3)) * lx / nx;
            double y = y0 + (gy + 0.5 + rng.uniform(-0.3, 0.3)) * ly / ny;
            std::int32_t ix = no_images ? 0 : static_cast<std::int32_t>(rng.below(5)) - 2;
            std::int32_t iy = no_images ? 0 : static_cast<std::int32_t>(rng.below(5)) - 2;
            gran::wrap_coordinate(x, ix, c1.box.xlo, lx);
            gran::wrap_coordinate(y, iy, c1.box.ylo, ly);
            c1.x[i] = x;
            c1.y[i] = y;
            c1.ix[i] = ix;
            c1.iy[i] = iy;
        }
        gran::io::Configuration c2 = c1;
        c2.timestep = 1000;
        const double lx2 = lx * (1 + strain / 2), ly2 = ly * (1 - strain);
        c2.box = {x0 + shift, x0 + shift + lx2, y0 - shift / 2, y0 - shift / 2 + ly2};
        const double kx = 2 * M_PI / lx, ky = 2 * M_PI / ly;
        for (std::size_t i = 0; i < c1.size(); ++i) {
            // Reduced coordinates of the unwrapped position, mapped affinely into the t2 box.
            const double sx = (c1.x[i] - c1.box.xlo) / lx, sy = (c1.y[i] - c1.box.ylo) / ly;
            const double px = c1.x[i] - c1.box.xlo, py = c1.y[i] - c1.box.ylo;
            double x = c2.box.xlo + sx * lx2 + fluct * std::sin(kx * px + 0.3) * std::cos(2 * ky * py) +
                       noise * rng.uniform(-1, 1);
            double y = c2.box.ylo + sy * ly2 + fluct * std::cos(3 * kx * px) * std::sin(ky * py + 1.1) +
                       noise * rng.uniform(-1, 1);
            std::int32_t ix = c1.ix[i], iy = c1.iy[i];
            gran::wrap_coordinate(x, ix, c2.box.xlo, lx2);
            gran::wrap_coordinate(y, iy, c2.box.ylo, ly2);
            c2.x[i] = x;
            c2.y[i] = y;
            c2.ix[i] = no_images ? 0 : ix;
            c2.iy[i] = no_images ? 0 : iy;
        }
        auto write = [&](const std::string& path, const gran::io::Configuration& c) {
            if (!no_images || gran::io::format_from_extension(path) == gran::io::ConfigFormat::binary) {
                gran::io::write_configuration(path, c, gran::io::format_from_extension(path));
                return;
            }
            // A dump without the ix iy columns, as LAMMPS writes for `dump custom id type x y radius`.
            gran::io::write_atomically(path, [&](std::ostream& out) {
                using gran::io::to_text;
                out << "ITEM: TIMESTEP\n" << c.timestep << "\nITEM: NUMBER OF ATOMS\n" << c.size()
                    << "\nITEM: BOX BOUNDS pp pp pp\n" << to_text(c.box.xlo) << ' ' << to_text(c.box.xhi) << '\n'
                    << to_text(c.box.ylo) << ' ' << to_text(c.box.yhi) << "\n-0.5 0.5\nITEM: ATOMS id type x y radius\n";
                for (std::size_t i = 0; i < c.size(); ++i)
                    out << c.id[i] << ' ' << c.type[i] << ' ' << to_text(c.x[i]) << ' ' << to_text(c.y[i]) << ' '
                        << to_text(c.radius[i]) << '\n';
            });
        };
        write(a, c1);
        write(b, c2);
    });
}
