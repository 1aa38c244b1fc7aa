// The integrators (dem/integrator.hpp) on their own: a harmonic oscillator, constant
// acceleration, free flight, a cell edge, and their state exchange. No contact law, no driver.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/integrator.hpp"

using namespace gran::dem;

namespace {

/// x'' = -omega^2 x in the x slot of one Motion (cell edge 1), over `periods` periods.
/// Returns the final position error and the largest relative energy error.
template <class Integ> std::pair<double, double> oscillator(double steps_per_period, double periods)
{
    const double omega = 2.0, T = 2 * M_PI / omega, dt = T / steps_per_period;
    Integ integ;
    integ.resize(1);
    Motion g{1.0, 0.0, 0.0, 0.0, 0.0};
    integ.start(0, -omega * omega * g.sx, 0, 0);
    const StepConstants k = step_constants(dt, 1.0, 1.0);
    const long steps = std::lround(steps_per_period * periods);
    double worst = 0;
    for (long s = 0; s < steps; ++s) {
        integ.predict(g, 0, k);
        integ.correct(g, 0, -omega * omega * g.sx, 0, 0, k);
        const double e = 0.5 * g.vx * g.vx + 0.5 * omega * omega * g.sx * g.sx;
        worst = std::max(worst, std::abs(e / (0.5 * omega * omega) - 1));
    }
    const double t = static_cast<double>(steps) * dt;
    return {std::abs(g.sx - std::cos(omega * t)), worst};
}

} // namespace

TEST_CASE("velocity Verlet is second order on a harmonic oscillator, with bounded energy error", "[dem][integrator]")
{
    // at 1.25 periods (at a whole period the phase error cancels to higher order)
    const double e1 = oscillator<VelocityVerlet>(100, 1.25).first, e2 = oscillator<VelocityVerlet>(200, 1.25).first;
    INFO("errors " << e1 << " " << e2);
    CHECK(e1 / e2 == Approx(4).epsilon(0.05));
    // symplectic: after 1000 periods the energy error stays at its one-period size (dt^2)
    const double long_run = oscillator<VelocityVerlet>(100, 1000).second;
    CHECK(long_run < 2e-3);
    CHECK(long_run > 0);
}

TEST_CASE("Gear PC3 converges faster than first order and tracks the oscillator closely", "[dem][integrator]")
{
    const double e1 = oscillator<GearPC3>(100, 1.25).first, e2 = oscillator<GearPC3>(200, 1.25).first;
    INFO("errors " << e1 << " " << e2);
    CHECK(e1 / e2 > 3.5); // at least second order
    CHECK(e1 < 1e-3);
    // not symplectic: the energy drifts, but slowly at 100 steps per period
    CHECK(oscillator<GearPC3>(100, 10).second < 1e-3);
}

TEST_CASE("both integrators are exact for free flight and for a constant acceleration", "[dem][integrator]")
{
    auto run = [](auto integ) {
        const double dt = 0.01, g_acc = -0.5, L = 4; // reduced positions: s = x / L
        integ.resize(2);
        Motion free{0.1, 0.2, 0.3, -0.1, 0.5}, fall{0.5, 0.5, 0.0, 0.0, 0.0};
        integ.start(0, 0, 0, 0);
        integ.start(1, 0, g_acc, 0);
        const StepConstants k = step_constants(dt, L, L);
        for (int s = 0; s < 100; ++s) {
            integ.predict(free, 0, k);
            integ.correct(free, 0, 0, 0, 0, k);
            integ.predict(fall, 1, k);
            integ.correct(fall, 1, 0, g_acc, 0, k);
        }
        const double t = 1.0;
        CHECK(free.sx == Approx(0.1 + 0.3 * t / L).epsilon(1e-13));
        CHECK(free.sy == Approx(0.2 - 0.1 * t / L).epsilon(1e-13));
        CHECK(free.vx == 0.3);
        CHECK(free.w == 0.5);
        CHECK(fall.sy == Approx(0.5 + 0.5 * g_acc * t * t / L).epsilon(1e-13));
        CHECK(fall.vy == Approx(g_acc * t).epsilon(1e-13));
    };
    SECTION("Gear") { run(GearPC3{}); }
    SECTION("Verlet") { run(VelocityVerlet{}); }
}

TEST_CASE("a cell edge under a constant force follows the parabola with either integrator", "[dem][integrator][cell]")
{
    auto run = [](auto tag) {
        using Integ = decltype(tag);
        double L = 10, L1 = 0.1, L2 = 0.02, L3 = 0;
        const StepConstants k = step_constants(0.05, 1, 1);
        for (int s = 0; s < 200; ++s) {
            Integ::predict_edge({L, L1, L2, L3}, k);
            Integ::correct_edge({L, L1, L2, L3}, 0.02, k);
        }
        const double t = 10;
        CHECK(L == Approx(10 + 0.1 * t + 0.01 * t * t).epsilon(1e-13));
        CHECK(L1 == Approx(0.1 + 0.02 * t).epsilon(1e-13));
    };
    SECTION("Gear") { run(GearPC3{}); }
    SECTION("Verlet") { run(VelocityVerlet{}); }
}

TEST_CASE("the integrators' state survives save, restore and a permutation", "[dem][integrator]")
{
    GearPC3 g;
    g.resize(3);
    Motion m[3] = {{0.1, 0.1, 1, 0, 0}, {0.2, 0.2, 0, 1, 0}, {0.3, 0.3, 0, 0, 1}};
    for (std::size_t i = 0; i < 3; ++i) g.start(i, 0.1 * i, 0.2 * i, 0.3 * i);
    const StepConstants k = step_constants(0.01, 1, 1);
    for (std::size_t i = 0; i < 3; ++i) {
        g.predict(m[i], i, k);
        g.correct(m[i], i, 1.0 + i, 2.0, 3.0, k); // nonzero Delta a: j becomes nonzero
    }
    Derivatives d = g.save();
    CHECK(d.jx[2] != 0);
    GearPC3 h;
    h.restore(Derivatives(d));
    h.permute({2, 0, 1});
    const Derivatives e = h.save();
    CHECK(e.ax[0] == d.ax[2]);
    CHECK(e.jx[0] == d.jx[2]);
    CHECK(e.jw[1] == d.jw[0]);
    VelocityVerlet v;
    v.restore(std::move(d));
    const Derivatives f = v.save();
    CHECK(f.ax[2] == e.ax[0]); // the unpermuted state
    CHECK(f.jx == std::vector<double>(3, 0.0)); // Verlet carries no third derivative
    Derivatives bad = g.save();
    bad.jy.pop_back();
    CHECK_THROWS(h.restore(std::move(bad)));
}
