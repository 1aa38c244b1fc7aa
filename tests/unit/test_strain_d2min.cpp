// Tests of lib/strain/d2min: affine fields have D^2_min = 0 and F - I = the field's
// gradient; a planted non-affine grain has the D^2_min the lattice gives analytically.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "strain/d2min.hpp"

using namespace gran;

namespace {

/// A square lattice of spacing a, nx by ny sites, with the displacement u = G x about
/// the cell's origin; box2 follows the diagonal part of G (periodic images consistent).
strain::DisplacementField lattice(int nx, int ny, double a, strain::Gradient G, bool periodic_consistent)
{
    strain::DisplacementField d;
    d.box = {0, nx * a, 0, ny * a};
    d.box2 = periodic_consistent ? Box{0, nx * a * (1 + G.dudx), 0, ny * a * (1 + G.dvdy)} : d.box;
    d.resize(static_cast<std::size_t>(nx * ny));
    std::size_t k = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i, ++k) {
            d.id[k] = static_cast<std::int64_t>(k) + 1;
            d.x[k] = (i + 0.5) * a;
            d.y[k] = (j + 0.5) * a;
            d.u[k] = G.dudx * d.x[k] + G.dudy * d.y[k];
            d.v[k] = G.dvdx * d.x[k] + G.dvdy * d.y[k];
            d.r[k] = 0.5 * a;
        }
    return d;
}

} // namespace

TEST_CASE("an affine field has D2min zero and its own gradient at every grain", "[strain][d2min]")
{
    // Diagonal gradient: the periodic cell deforms with it, boundary grains included.
    const strain::Gradient diag{0.01, 0, 0, -0.02};
    auto g = strain::d2min(lattice(10, 8, 1.0, diag, true), 1.5);
    for (std::size_t i = 0; i < g.size(); ++i) {
        REQUIRE(g.neighbours[i] == 8); // 4 at distance 1, 4 at sqrt 2
        REQUIRE(g.d2min[i] == Approx(0).margin(1e-24));
        REQUIRE(g.grad[i].dudx == Approx(0.01).margin(1e-13));
        REQUIRE(g.grad[i].dvdy == Approx(-0.02).margin(1e-13));
        REQUIRE(g.grad[i].dudy == Approx(0).margin(1e-13));
    }
    // A general gradient (shear and rotation), in a cell large enough that the grains
    // tested see no image: the interior grains recover it exactly.
    const strain::Gradient full{0.003, -0.007, 0.011, 0.002};
    auto h = strain::d2min(lattice(20, 20, 1.0, full, false), 1.1);
    std::size_t interior = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
        if (h.x[i] < 2 || h.x[i] > 18 || h.y[i] < 2 || h.y[i] > 18) continue;
        ++interior;
        REQUIRE(h.d2min[i] == Approx(0).margin(1e-24));
        REQUIRE(h.grad[i].dudy == Approx(-0.007).margin(1e-13));
        REQUIRE(h.grad[i].dvdx == Approx(0.011).margin(1e-13));
    }
    REQUIRE(interior == 16 * 16); // sites at 2.5 ... 17.5
}

TEST_CASE("a planted non-affine grain has D2min = n |delta|^2, its far neighbours zero", "[strain][d2min]")
{
    const strain::Gradient diag{0.004, 0, 0, -0.006};
    auto d = lattice(12, 12, 1.0, diag, true);
    const std::size_t planted = 5 * 12 + 6;
    const double dx = 3e-3, dy = -4e-3; // |delta|^2 = 2.5e-5
    d.u[planted] += dx;
    d.v[planted] += dy;
    // Cutoff 1.1: the four nearest sites, symmetric (sum d0 = 0), so the fit absorbs nothing
    // of delta and each of the four residuals is -delta.
    auto g = strain::d2min(d, 1.1);
    REQUIRE(g.neighbours[planted] == 4);
    REQUIRE(g.d2min[planted] == Approx(4 * (dx * dx + dy * dy)).epsilon(1e-9));
    for (std::size_t i = 0; i < g.size(); ++i) {
        const double rx = g.x[i] - g.x[planted], ry = g.y[i] - g.y[planted];
        if (rx * rx + ry * ry > 1.21) REQUIRE(g.d2min[i] == Approx(0).margin(1e-24));
        else if (i != planted) REQUIRE(g.d2min[i] > 1e-7);
    }
}

TEST_CASE("d2min refuses cutoffs that leave a grain without a fit or see two images", "[strain][d2min]")
{
    auto d = lattice(6, 6, 1.0, {}, true);
    REQUIRE_THROWS_AS(strain::d2min(d, 0.5), Failure);  // no neighbour
    REQUIRE_THROWS_AS(strain::d2min(d, 3.0), Failure);  // not below half the cell
    REQUIRE_THROWS_AS(strain::d2min(d, -1), Failure);
    REQUIRE_NOTHROW(strain::d2min(d, 1.2));
}
