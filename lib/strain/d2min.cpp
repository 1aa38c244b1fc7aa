#include "strain/d2min.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"

namespace gran::strain {

GrainStrain d2min(const DisplacementField& d, double cutoff)
{
    const double lx = d.box.lx(), ly = d.box.ly();
    if (!(cutoff > 0) || !std::isfinite(cutoff)) throw Failure("the cutoff must be positive");
    if (!(2 * cutoff < std::min(lx, ly)))
        throw Failure("the cutoff " + io::to_text(cutoff) + " must be below half the shorter cell side (" +
                      io::to_text(std::min(lx, ly) / 2) + ")");
    const std::size_t n = d.size();
    const double dlx = d.box2.lx() - lx, dly = d.box2.ly() - ly;
    // Cell list over the t1 cell, cells at least cutoff wide: neighbours lie in the 3x3 block.
    const int cx = std::max(1, static_cast<int>(std::floor(lx / cutoff)));
    const int cy = std::max(1, static_cast<int>(std::floor(ly / cutoff)));
    auto cell_of = [&](double x, double lo, double l, int c) {
        int k = static_cast<int>(std::floor((x - lo) / l * c));
        return std::clamp(k, 0, c - 1);
    };
    std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cy));
    for (std::size_t i = 0; i < n; ++i)
        cells[static_cast<std::size_t>(cell_of(d.y[i], d.box.ylo, ly, cy)) * static_cast<std::size_t>(cx) +
              static_cast<std::size_t>(cell_of(d.x[i], d.box.xlo, lx, cx))].push_back(i);
    GrainStrain g;
    g.cutoff = cutoff;
    g.box = d.box;
    g.box2 = d.box2;
    g.id = d.id;
    g.x = d.x;
    g.y = d.y;
    g.d2min.resize(n);
    g.grad.resize(n);
    g.neighbours.resize(n);
    const double rc2 = cutoff * cutoff;
    struct Pair { double d0x, d0y, dx, dy; };
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < n; ++i) {
        pairs.clear();
        const int ix = cell_of(d.x[i], d.box.xlo, lx, cx), iy = cell_of(d.y[i], d.box.ylo, ly, cy);
        // With fewer than three cells along an axis the 3x3 block repeats cells: visit each once.
        std::vector<int> xs, ys;
        for (int o = -1; o <= 1; ++o) {
            const int a = ((ix + o) % cx + cx) % cx, b = ((iy + o) % cy + cy) % cy;
            if (std::find(xs.begin(), xs.end(), a) == xs.end()) xs.push_back(a);
            if (std::find(ys.begin(), ys.end(), b) == ys.end()) ys.push_back(b);
        }
        for (int b : ys)
            for (int a : xs)
                for (std::size_t j : cells[static_cast<std::size_t>(b) * static_cast<std::size_t>(cx) + static_cast<std::size_t>(a)]) {
                    if (j == i) continue;
                    // Minimum image: 2 cutoff < L, so at most one image is within the cutoff.
                    const double nx = std::nearbyint((d.x[i] - d.x[j]) / lx), ny = std::nearbyint((d.y[i] - d.y[j]) / ly);
                    const double d0x = d.x[j] + nx * lx - d.x[i], d0y = d.y[j] + ny * ly - d.y[i];
                    if (d0x * d0x + d0y * d0y >= rc2) continue;
                    const double uj = d.u[j] + nx * dlx, vj = d.v[j] + ny * dly;
                    pairs.push_back({d0x, d0y, d0x + uj - d.u[i], d0y + vj - d.v[i]});
                }
        // X = sum d d0^T, Y = sum d0 d0^T.
        double X[2][2] = {{0, 0}, {0, 0}}, Y[2][2] = {{0, 0}, {0, 0}};
        for (const Pair& p : pairs) {
            X[0][0] += p.dx * p.d0x; X[0][1] += p.dx * p.d0y;
            X[1][0] += p.dy * p.d0x; X[1][1] += p.dy * p.d0y;
            Y[0][0] += p.d0x * p.d0x; Y[0][1] += p.d0x * p.d0y; Y[1][1] += p.d0y * p.d0y;
        }
        Y[1][0] = Y[0][1];
        const double det = Y[0][0] * Y[1][1] - Y[0][1] * Y[1][0];
        if (pairs.size() < 2 || !(det > 1e-12 * (Y[0][0] + Y[1][1]) * (Y[0][0] + Y[1][1])))
            throw Failure("grain " + std::to_string(d.id[i]) + ": " + std::to_string(pairs.size()) +
                          " neighbours within the cutoff " + io::to_text(cutoff) +
                          (pairs.size() < 2 ? "" : ", all on one line") + ": raise --cutoff");
        const double Yi[2][2] = {{Y[1][1] / det, -Y[0][1] / det}, {-Y[1][0] / det, Y[0][0] / det}};
        double F[2][2];
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) F[r][c] = X[r][0] * Yi[0][c] + X[r][1] * Yi[1][c];
        double sum = 0;
        for (const Pair& p : pairs) {
            const double ex = p.dx - (F[0][0] * p.d0x + F[0][1] * p.d0y);
            const double ey = p.dy - (F[1][0] * p.d0x + F[1][1] * p.d0y);
            sum += ex * ex + ey * ey;
        }
        g.d2min[i] = sum;
        g.grad[i] = {F[0][0] - 1, F[0][1], F[1][0], F[1][1] - 1};
        g.neighbours[i] = static_cast<std::int32_t>(pairs.size());
    }
    return g;
}

void write_grain_strain(std::ostream& out, const GrainStrain& g)
{
    io::TableWriter w(out, {"id", "x", "y", "d2min", "dudx", "dudy", "dvdx", "dvdy", "div", "shear", "n"});
    w.meta("cutoff", std::vector<double>{g.cutoff});
    w.meta("cell", std::vector<double>{g.box.lx(), g.box.ly()});
    w.meta("cell2", std::vector<double>{g.box2.lx(), g.box2.ly()});
    w.meta("origin", std::vector<double>{g.box.xlo, g.box.ylo});
    w.meta("origin2", std::vector<double>{g.box2.xlo, g.box2.ylo});
    for (std::size_t i = 0; i < g.size(); ++i) {
        const Gradient& G = g.grad[i];
        w.row({static_cast<double>(g.id[i]), g.x[i], g.y[i], g.d2min[i], G.dudx, G.dudy, G.dvdx, G.dvdy,
               divergence(G), shear(G), static_cast<double>(g.neighbours[i])});
    }
    w.finish();
}

} // namespace gran::strain
