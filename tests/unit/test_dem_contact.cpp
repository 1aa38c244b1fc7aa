// Contact law and periodic deformable cell, against analytic expectations.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/system.hpp"

using namespace gran;
using namespace gran::dem;

namespace {

io::Configuration two_disks(double L, double x1, double y1, double r1, double x2, double y2, double r2)
{
    io::Configuration c;
    c.box = {0, L, 0, L};
    c.has_velocities = true;
    c.resize(2);
    c.id = {1, 2};
    c.x = {x1, x2};
    c.y = {y1, y2};
    c.radius = {r1, r2};
    c.vx = {0, 0};
    c.vy = {0, 0};
    c.omega = {0, 0};
    return c;
}

/// Index of the grain with this id in the engine's internal order.
std::size_t at(const System& s, std::int64_t id)
{
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s.ids()[i] == id) return i;
    FAIL("no grain " << id);
    return 0;
}

struct Collision {
    double duration = 0, restitution = 0;
};

/// Head-on collision of two equal disks (radius 0.5) approaching at relative speed v0.
Collision collide(Integrator integ, double zeta, double dt_factor)
{
    const double v0 = 0.1;
    auto c = two_disks(20, 5, 10, 0.5, 6.05, 10, 0.5);
    c.vx = {v0 / 2, -v0 / 2};
    System s;
    const double m = M_PI * 0.25;
    {
        auto pq = s.params();
        pq.k_n = 1000;
        pq.zeta = zeta;
        pq.mu = 0;
        pq.integrator = integ;
        pq.dt = dt_factor * std::sqrt(m / pq.k_n);
        s.set_params(pq);
    }
    s.load(c);
    bool in_contact = false, done = false;
    double t_start = 0, t_end = 0;
    for (int k = 0; k < 200000 && !done; ++k) {
        s.advance();
        bool now = s.observables().contacts > 0 && s.observables().sum_fn > 0;
        if (now && !in_contact) t_start = s.time - s.params().dt / 2;
        if (!now && in_contact) {
            t_end = s.time - s.params().dt / 2;
            done = true;
        }
        in_contact = now;
    }
    REQUIRE(done);
    const std::size_t i = at(s, 1), j = at(s, 2);
    return {t_end - t_start, (s.grain(j).vx - s.grain(i).vx) / v0};
}

/// Analytic damped linear spring that stops when the force (not the overlap) vanishes.
Collision analytic(double zeta)
{
    const double m = M_PI * 0.25, m_ij = m / 2, k = 1000;
    const double w0 = std::sqrt(k / m_ij), beta = zeta * w0, w = w0 * std::sqrt(1 - zeta * zeta);
    // force k delta + eta delta' vanishes where delta'' = 0: tan(w t) = 2 beta w / (beta^2 - w^2)
    const double tc = (M_PI - std::atan2(2 * beta * w, w * w - beta * beta)) / w;
    const double e = std::exp(-beta * tc) * (std::cos(w * tc) - beta / w * std::sin(w * tc));
    return {tc, -e};
}

} // namespace

TEST_CASE("a head-on damped collision has the analytic restitution and duration", "[dem][contact]")
{
    for (Integrator integ : {Integrator::verlet, Integrator::gear}) {
        for (double zeta : {0.0, 0.3, 0.7}) {
            const double dtf = 0.005;
            Collision sim = collide(integ, zeta, dtf);
            Collision ref = analytic(zeta);
            const double dt = dtf * std::sqrt(M_PI * 0.25 / 1000);
            INFO("integrator " << integrator_name(integ) << " zeta " << zeta);
            // the contact start and end are known to within a step each
            CHECK(std::abs(sim.duration - ref.duration) < 2 * dt);
            // restitution is exact up to the integrator's error at this small step
            CHECK(sim.restitution == Approx(ref.restitution).margin(2e-3));
        }
    }
    // undamped: elastic bounce, half a period of the spring
    CHECK(analytic(0).restitution == Approx(1.0));
}

TEST_CASE("a contact across the periodic boundary acts exactly like one inside the cell, also while the cell deforms", "[dem][contact][periodic]")
{
    const double L = 12;
    // the same pair, once straddling x = 0 (and y = 0), once in the middle of the cell
    auto across = two_disks(L, 0.3, 0.2, 0.6, L - 0.65, L - 0.25, 0.5);
    auto inside = two_disks(L, 6.3, 6.2, 0.6, 5.35, 5.75, 0.5);
    for (auto* c : {&across, &inside}) {
        c->vx = {0.01, -0.02};
        c->vy = {0.003, 0.004};
        c->omega = {0.05, -0.01};
    }
    auto run = [&](const io::Configuration& c, bool deform) {
        System s;
        {
            auto pq = s.params();
            pq.mu = 0.5;
            pq.zeta = 0.5;
            pq.dt = 1e-3;
            s.set_params(pq);
        }
        s.load(c);
        if (deform) {
            s.cy.mode = CellAxis::Mode::strain_rate;
            s.cy.L_ref = L;
            s.cy.de = 1e-5; // strong compression of y: 1e-2 per unit time
            s.cx.mode = CellAxis::Mode::strain_rate;
            s.cx.L_ref = L;
            s.cx.de = -0.5e-5; // and extension of x
            s.initial_forces();
        }
        for (int k = 0; k < 10; ++k) s.advance();
        return s;
    };
    for (bool deform : {false, true}) {
        System a = run(across, deform), b = run(inside, deform);
        INFO("deforming " << deform);
        REQUIRE(a.observables().contacts == 1);
        REQUIRE(b.observables().contacts == 1);
        for (std::int64_t id : {1, 2}) {
            const std::size_t i = at(a, id), j = at(b, id);
            // Same physics; only the rounding of positions far from the origin differs.
            CHECK(a.force_x()[i] == Approx(b.force_x()[j]).epsilon(1e-9));
            CHECK(a.force_y()[i] == Approx(b.force_y()[j]).epsilon(1e-9));
            CHECK(a.torque()[i] == Approx(b.torque()[j]).epsilon(1e-9).margin(1e-14));
            CHECK(a.grain(i).vx == Approx(b.grain(j).vx).epsilon(1e-9));
            CHECK(a.grain(i).w == Approx(b.grain(j).w).epsilon(1e-9));
        }
        CHECK(a.observables().sxx == Approx(b.observables().sxx).epsilon(1e-9));
        CHECK(a.observables().sxy == Approx(b.observables().sxy).epsilon(1e-9));
    }
}

TEST_CASE("under a purely affine deformation the damping and tangential forces follow the affine relative velocity", "[dem][contact][affine]")
{
    const double L = 12, ex = 2e-3, ey = -3e-3; // rates h'/h
    auto c = two_disks(L, 5.0, 5.0, 0.5, 5.8, 5.55, 0.5);
    const double dx0 = 0.8, dy0 = 0.55;
    SECTION("normal damping from the affine approach velocity")
    {
        System s;
        {
            auto pq = s.params();
            pq.zeta = 0.4;
            pq.mu = 0.5;
            s.set_params(pq);
        }
        s.load(c);
        s.cx.L1 = ex * L;
        s.cy.L1 = ey * L;
        s.initial_forces();
        const double r = std::hypot(dx0, dy0), nx = dx0 / r, ny = dy0 / r;
        const double v_n = ex * dx0 * nx + ey * dy0 * ny;
        const double m = M_PI * 0.25, eta = 2 * 0.4 * std::sqrt(m / 2 * 1000);
        const double f_n = 1000 * (1 - r) - eta * v_n;
        const std::size_t i = at(s, 1);
        REQUIRE(s.pair_fx().size() == 1);
        const double sign = s.pair_i()[0] == static_cast<std::int32_t>(i) ? 1 : -1; // pair force is on pi
        CHECK(sign * s.pair_fx()[0] == Approx(-f_n * nx).epsilon(1e-12));
        CHECK(sign * s.pair_fy()[0] == Approx(-f_n * ny).epsilon(1e-12));
    }
    SECTION("tangential spring increment from the affine shear velocity")
    {
        System s;
        {
            auto pq = s.params();
            pq.zeta = 0;
            pq.mu = 10; // no slip
            pq.dt = 1e-3;
            pq.integrator = Integrator::verlet;
            s.set_params(pq);
        }
        s.load(c);
        // Immovable grains: only the cell moves them (affinely).
        for (std::size_t i = 0; i < s.size(); ++i) s.set_inverse_mass(i, 1e-300, 1e-300);
        s.cx.mode = CellAxis::Mode::strain_rate;
        s.cx.L_ref = L;
        s.cx.de = -ex * s.params().dt;
        s.cy.mode = CellAxis::Mode::strain_rate;
        s.cy.L_ref = L;
        s.cy.de = -ey * s.params().dt;
        s.initial_forces();
        s.advance();
        const double Lx = s.cx.L, Ly = s.cy.L;
        const double dx = dx0 / L * Lx, dy = dy0 / L * Ly; // affinely moved branch vector
        const double r = std::hypot(dx, dy), nx = dx / r, ny = dy / r;
        const double erx = s.cx.L1 / Lx, ery = s.cy.L1 / Ly;
        const double v_t = -(erx * dx) * ny + (ery * dy) * nx;
        const double f_t = 1000 * v_t * s.params().dt; // k_t = k_n
        const double f_n = 1000 * (1 - r);
        const double sign = s.ids()[s.pair_i()[0]] == 1 ? 1 : -1;
        const double Fx = sign * s.pair_fx()[0], Fy = sign * s.pair_fy()[0];
        CHECK(Fx * (-ny) + Fy * nx == Approx(f_t).epsilon(1e-9));
        CHECK(-(Fx * nx + Fy * ny) == Approx(f_n).epsilon(1e-9));
        CHECK(s.pair_ft()[0] == Approx(f_t).epsilon(1e-9));
    }
}

TEST_CASE("a steadily sliding contact reaches the Coulomb limit and stays on it", "[dem][contact][coulomb]")
{
    const double L = 12, mu = 0.3, vt = 0.05, dt = 1e-3;
    auto c = two_disks(L, 5.0, 5.0, 0.5, 5.995, 5.0, 0.5); // overlap 5e-3, normal along x
    c.vy = {0, vt};                                        // j slides along +y = +t
    System s;
    {
        auto pq = s.params();
        pq.zeta = 0;
        pq.mu = mu;
        pq.dt = dt;
        pq.integrator = Integrator::verlet;
        pq.max_ke = 1e300;
        s.set_params(pq);
    }
    s.load(c);
    for (std::size_t i = 0; i < s.size(); ++i) s.set_inverse_mass(i, 1e-12, 1e-12); // velocities stay as set (to 1e-16 per step)
    const double sign = s.ids()[s.pair_i()[0]] == 1 ? 1 : -1;
    const std::size_t i1 = at(s, 1), i2 = at(s, 2);
    int steps_to_slide = -1;
    for (int k = 1; k <= 400; ++k) {
        s.advance();
        const double Fx = sign * s.pair_fx()[0], Fy = sign * s.pair_fy()[0];
        // actual normal from 1 to 2 (it turns slowly as 2 slides along +y), t = (-n_y, n_x)
        const double dx = (s.grain(i2).sx - s.grain(i1).sx) * L, dy = (s.grain(i2).sy - s.grain(i1).sy) * L;
        const double r = std::hypot(dx, dy), nx = dx / r, ny = dy / r;
        const double f_n = -(Fx * nx + Fy * ny), f_t = -Fx * ny + Fy * nx;
        if (steps_to_slide < 0 && (s.pair_flag()[0] & 2)) steps_to_slide = k;
        if (steps_to_slide < 0) {
            // elastic stage: linear growth of k_t v_t dt; v_t = vt cos(angle turned) with the angle below 0.02
            CHECK(f_t == Approx(1000 * vt * dt * k).epsilon(2e-4));
        } else {
            CHECK(std::abs(f_t) == Approx(mu * f_n).epsilon(1e-12));
            CHECK(f_t > 0);
        }
    }
    // mu f_n = 0.3 * 5 = 1.5 reached after 1.5 / (k_t vt dt) = 30 steps
    CHECK(steps_to_slide >= 29);
    CHECK(steps_to_slide <= 32);
    CHECK(s.observables().sliding == 1);
}

TEST_CASE("a homogeneously compressed rectangular lattice has the analytic stress", "[dem][stress]")
{
    const int nx = 8, ny = 8;
    const double ax = 0.99, ay = 0.995, R = 0.5;
    io::Configuration c;
    c.box = {-1.5, -1.5 + nx * ax, 2.0, 2.0 + ny * ay};
    c.resize(nx * ny);
    for (int q = 0; q < ny; ++q)
        for (int p = 0; p < nx; ++p) {
            const int k = q * nx + p;
            c.id[k] = k + 1;
            c.x[k] = c.box.xlo + (p + 0.5) * ax;
            c.y[k] = c.box.ylo + (q + 0.5) * ay;
            c.radius[k] = R;
        }
    System s;
    s.load(c);
    // One x contact and one y contact per grain; sigma_xx = k delta_x a_x N / (N a_x a_y).
    CHECK(s.observables().contacts == 2 * nx * ny);
    CHECK(s.observables().sxx == Approx(1000 * (1 - ax) / ay).epsilon(1e-12));
    CHECK(s.observables().syy == Approx(1000 * (1 - ay) / ax).epsilon(1e-12));
    CHECK(std::abs(s.observables().sxy) < 1e-12);
    // Every grain is balanced.
    for (std::size_t i = 0; i < s.size(); ++i) {
        // contact forces are 5 and 10: rounding of the positions leaves ~1e-12
        CHECK(std::abs(s.force_x()[i]) < 1e-9);
        CHECK(std::abs(s.force_y()[i]) < 1e-9);
    }
}

TEST_CASE("with --damping-mode rate the engine's head-on collisions are damped at gamma_n whatever the masses", "[dem][contact][damping]")
{
    // Relative motion m_ij x'' = -k_n x - m_ij gamma_n x': the oscillator of analytic() with
    // beta = gamma_n / 2 and w0 = sqrt(k_n / m_ij) of each pair (see test_dem_contact_law.cpp).
    const double k_n = 1000, gamma_n = 20, v0 = 0.1, dtf = 0.005;
    for (Integrator integ : {Integrator::verlet, Integrator::gear}) {
        for (auto [r1, r2] : {std::pair{0.5, 0.5}, {0.5, 1.5}, {1.5, 1.5}}) {
            const double m1 = M_PI * r1 * r1, m2 = M_PI * r2 * r2, m_ij = m1 * m2 / (m1 + m2);
            auto c = two_disks(20, 5, 10, r1, 5 + r1 + r2 + 0.05, 10, r2);
            c.vx = {v0 * m2 / (m1 + m2), -v0 * m1 / (m1 + m2)}; // zero momentum
            System s;
            {
                auto pq = s.params();
                pq.k_n = k_n;
                pq.zeta = 0.7; // not used in rate mode
                pq.damping = Damping::rate;
                pq.gamma_n = gamma_n;
                pq.mu = 0;
                pq.integrator = integ;
                pq.dt = dtf * std::sqrt(M_PI * 0.25 / k_n);
                s.set_params(pq);
            }
            s.load(c);
            bool in_contact = false, done = false;
            for (int k = 0; k < 400000 && !done; ++k) {
                s.advance();
                const bool now = s.observables().contacts > 0 && s.observables().sum_fn > 0;
                done = in_contact && !now;
                in_contact = now;
            }
            REQUIRE(done);
            const double restitution = (s.grain(at(s, 2)).vx - s.grain(at(s, 1)).vx) / v0;
            const double w0 = std::sqrt(k_n / m_ij), beta = gamma_n / 2, w = std::sqrt(w0 * w0 - beta * beta);
            const double tc = (M_PI - std::atan2(2 * beta * w, w * w - beta * beta)) / w;
            const double e = std::exp(-beta * tc) * (std::cos(w * tc) - beta / w * std::sin(w * tc));
            INFO("integrator " << integrator_name(integ) << " radii " << r1 << " " << r2);
            // exact up to the integrator's error at this small step (as the per-pair test)
            CHECK(restitution == Approx(-e).margin(2e-3));
        }
    }
}
