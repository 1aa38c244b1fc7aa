// The biaxial protocol's default time step follows the integrator (the factors
// chosen from bench/results/accuracy.txt).
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/biaxial.hpp"
#include "io/config.hpp"

using namespace gran;

namespace {

io::Configuration four_disks()
{
    io::Configuration c;
    c.box = {0, 20, 0, 20};
    c.resize(4);
    const double r[] = {0.5, 0.7, 1.0, 1.5};
    for (int i = 0; i < 4; ++i) {
        c.id[i] = i + 1;
        c.x[i] = 2.5 + 5 * i;
        c.y[i] = 10;
        c.radius[i] = r[i];
    }
    return c;
}

double expected_dt(double factor)
{
    const double m_min = M_PI * 0.5 * 0.5; // rho = 1 per unit area, smallest radius 0.5
    return factor * std::sqrt(m_min / 1000.0);
}

} // namespace

TEST_CASE("the default time step factor is 0.1 for Gear and 0.3 for Verlet", "[dem][defaults]")
{
    dem::BiaxialRun gear, verlet, chosen;
    gear.start(four_disks(), {});
    REQUIRE(gear.sys.params().dt == Approx(expected_dt(0.1)).epsilon(1e-14));
    dem::BiaxialPhysics v;
    v.integrator = dem::Integrator::verlet;
    verlet.start(four_disks(), v);
    REQUIRE(verlet.sys.params().dt == Approx(expected_dt(0.3)).epsilon(1e-14));
    // An explicit factor wins over the integrator's default.
    v.dt_factor = 0.05;
    chosen.start(four_disks(), v);
    REQUIRE(chosen.sys.params().dt == Approx(expected_dt(0.05)).epsilon(1e-14));
}
