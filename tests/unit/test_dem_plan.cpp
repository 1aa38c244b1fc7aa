// The cost model (lib/dem/plan): steps = strain / (dt eps1'), dt = c sqrt(m_min / k_n),
// eps1' = I sqrt(sigma3) / <d>, against the formula written out here and against what a
// run really does (its time step and strain per step).
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/biaxial.hpp"
#include "dem/plan.hpp"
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

} // namespace

TEST_CASE("plan: steps and CPU seconds follow dt = c sqrt(m_min/k_n) and eps1' = I/<d>", "[dem][plan]")
{
    // 10 000 grains of diameters uniform in [1, 3]: m_min = pi / 4, <d> = 2; Verlet c = 0.3,
    // k_n = 1000, I = 5e-5: eps1 per step = 5e-5 / 2 * 0.3 sqrt(pi / 4 / 1000).
    const auto g = dem::grain_sizes_uniform(10000, 1, 3);
    dem::BiaxialPhysics ph;
    ph.integrator = dem::Integrator::verlet;
    ph.inertial = 5e-5;
    const double sps = 5e-5 / 2 * 0.3 * std::sqrt(M_PI / 4 / 1000);
    const auto p = dem::plan_biaxial(g, ph, 0.015, 2e7);
    REQUIRE(p.strain_per_step == Approx(sps).epsilon(1e-12));
    REQUIRE(p.steps == std::ceil(0.015 / sps));
    REQUIRE(p.cpu_s == Approx(p.steps * 10000 / 2e7).epsilon(1e-12));
    // Gear's default factor is a third of Verlet's: three times the steps. A stiffer
    // contact (kn-level 4000) halves dt; a larger size ratio changes <d> only.
    dem::BiaxialPhysics gear = ph;
    gear.integrator = dem::Integrator::gear;
    REQUIRE(dem::plan_biaxial(g, gear, 0.015).strain_per_step == Approx(sps / 3).epsilon(1e-12));
    dem::BiaxialPhysics stiff = ph;
    stiff.k_n = 4000;
    REQUIRE(dem::plan_biaxial(g, stiff, 0.015).strain_per_step == Approx(sps / 2).epsilon(1e-12));
    const auto wide = dem::grain_sizes_uniform(10000, 1, 5);
    REQUIRE(dem::plan_biaxial(wide, ph, 0.015).strain_per_step == Approx(sps * 2 / 3).epsilon(1e-12));
    // Preparation: n^1.5 from the measured one.
    REQUIRE(dem::plan_prepare_cpu_s(40000, 10000, 12.8) == Approx(12.8 * 8).epsilon(1e-12));
}

TEST_CASE("plan: a configuration's plan has the time step and strain per step of its run", "[dem][plan]")
{
    for (auto integ : {dem::Integrator::gear, dem::Integrator::verlet}) {
        dem::BiaxialPhysics ph;
        ph.integrator = integ;
        ph.inertial = 2e-4;
        dem::BiaxialRun run;
        run.start(four_disks(), ph);
        const auto p = dem::plan_biaxial(dem::grain_sizes(four_disks()), ph, 0.01);
        REQUIRE(p.dt == run.sys.params().dt);
        REQUIRE(p.strain_per_step == Approx(run.sys.cy.de).epsilon(1e-12));
    }
    REQUIRE_THROWS(dem::plan_biaxial(dem::grain_sizes_uniform(10, 1, 3), {}, 0.01, 0));
}
