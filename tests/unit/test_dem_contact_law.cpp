// The contact law (dem/contact.hpp) on its own: geometry, relative velocity and the
// Hookean normal / Coulomb tangential force, against analytic results.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/contact.hpp"

using namespace gran::dem;

namespace {

/// Head-on collision of two disks of mass m (reduced mass m/2) driven by the law alone:
/// the overlap delta obeys m_ij delta'' = -f_n, integrated by a fine velocity-Verlet in the
/// test itself (the engine's integrators are not used). Returns duration and restitution.
std::pair<double, double> law_collision(double zeta)
{
    const double m = M_PI * 0.25, m_ij = m / 2, k_n = 1000, v0 = 0.1;
    const LawParams law{k_n, k_n, 0.0};
    const double eta = damping_eta(2 * zeta * std::sqrt(k_n), 1 / m, 1 / m);
    const double dt = 1e-6 * std::sqrt(m_ij / k_n) * 2 * M_PI;
    double delta = 0, ddelta = v0, t = 0; // approaching at v0: v_n = -delta'
    auto accel = [&](double d, double dd) {
        return -hooke_coulomb(law, d > 0 ? 1.0 : 0.0, d > 0 ? d : 0.0, -dd, 0, 0, eta, 0).f_n / m_ij;
    };
    double acc = accel(delta, ddelta);
    bool touched = false;
    for (;;) {
        const double half = ddelta + 0.5 * dt * acc;
        delta += dt * half;
        acc = accel(delta, half);
        ddelta = half + 0.5 * dt * acc;
        t += dt;
        const double f = hooke_coulomb(law, delta > 0 ? 1.0 : 0.0, delta > 0 ? delta : 0.0, -ddelta, 0, 0, eta, 0).f_n;
        if (f > 0) touched = true;
        if (touched && f == 0) break;
    }
    return {t, -ddelta / v0};
}

} // namespace

TEST_CASE("the law's head-on damped collision has the analytic duration and restitution", "[dem][law]")
{
    for (double zeta : {0.0, 0.3, 0.7}) {
        const double m_ij = M_PI * 0.125, k = 1000;
        const double w0 = std::sqrt(k / m_ij), beta = zeta * w0, w = w0 * std::sqrt(1 - zeta * zeta);
        // the force k delta + eta delta' (not the overlap) vanishes first: delta'' = 0 there
        const double tc = (M_PI - std::atan2(2 * beta * w, w * w - beta * beta)) / w;
        const double e = std::exp(-beta * tc) * (std::cos(w * tc) - beta / w * std::sin(w * tc));
        auto [duration, restitution] = law_collision(zeta);
        INFO("zeta " << zeta);
        // the test's own integration step is 1e-6 of a period: errors of that order
        CHECK(duration == Approx(tc).epsilon(1e-5));
        CHECK(restitution == Approx(-e).epsilon(1e-5));
    }
}

TEST_CASE("the damping coefficient is 2 zeta sqrt(m_ij k_n)", "[dem][law]")
{
    const double zeta = 0.7, k_n = 1000, mi = 2.0, mj = 5.0;
    CHECK(damping_eta(2 * zeta * std::sqrt(k_n), 1 / mi, 1 / mj) ==
          Approx(2 * zeta * std::sqrt(mi * mj / (mi + mj) * k_n)).epsilon(1e-14));
}

TEST_CASE("the normal force is elastic plus viscous and never attractive", "[dem][law]")
{
    const LawParams law{1000, 1000, 0.5};
    const double eta = 10;
    // approaching (v_n < 0) adds to the spring, separating subtracts
    CHECK(hooke_coulomb(law, 1, 0.01, -0.2, 0, 0, eta, 0).f_n == Approx(10 + 2).epsilon(1e-15));
    CHECK(hooke_coulomb(law, 1, 0.01, 0.2, 0, 0, eta, 0).f_n == Approx(10 - 2).epsilon(1e-15));
    // separating fast enough: the total would pull, it is zero instead, and so is the friction cap
    const ContactForce f = hooke_coulomb(law, 1, 0.01, 5.0, 0.3, 0.2, eta, 1e-3);
    CHECK(f.f_n == 0);
    CHECK(f.f_t == 0);
    CHECK(f.sliding == 1);
    // apart: nothing, and the tangential history is reset
    const ContactForce apart = hooke_coulomb(law, 0, 0, -1, 1, 0.7, eta, 1e-3);
    CHECK(apart.f_n == 0);
    CHECK(apart.f_t == 0);
    CHECK(apart.sliding == 0);
}

TEST_CASE("the tangential spring grows by k_t v_t dt until the Coulomb cap mu f_n, keeping its sign", "[dem][law][coulomb]")
{
    const LawParams law{1000, 800, 0.3};
    const double delta = 0.005, dt = 1e-3; // f_n = 5, cap 1.5
    for (double v_t : {0.05, -0.05}) {
        double ft = 0;
        int k = 0;
        ContactForce f{};
        for (; k < 100; ++k) {
            f = hooke_coulomb(law, 1, delta, 0, v_t, ft, 0, dt);
            ft = f.f_t;
            if (f.sliding > 0) break;
            CHECK(ft == Approx(800 * v_t * dt * (k + 1)).epsilon(1e-12));
        }
        INFO("v_t " << v_t);
        // 1.5 / (800 * 0.05e-3) = 37.5 increments: the 38th is capped
        CHECK(k == 37);
        CHECK(std::abs(ft) == Approx(1.5).epsilon(1e-15));
        CHECK(ft * v_t > 0);
        // moving back un-sticks it: the spring decreases from the cap, no longer sliding
        f = hooke_coulomb(law, 1, delta, 0, -v_t, ft, 0, dt);
        CHECK(f.sliding == 0);
        CHECK(std::abs(f.f_t) == Approx(1.5 - 800 * 0.05e-3).epsilon(1e-12));
    }
    // no friction: the tangential force is always zero and every contact slides on the cap
    const ContactForce f0 = hooke_coulomb({1000, 1000, 0}, 1, delta, 0, 0.1, 0, 0, dt);
    CHECK(f0.f_t == 0);
    CHECK(f0.sliding == 1);
}

TEST_CASE("pair geometry: the overlap and the unit normal from i to j", "[dem][law]")
{
    const PairGeometry q = pair_geometry(0.6, 0.8, 1.1);
    CHECK(q.c == 1);
    CHECK(q.delta == Approx(0.1).epsilon(1e-14));
    CHECK(q.nx == Approx(0.6).epsilon(1e-15));
    CHECK(q.ny == Approx(0.8).epsilon(1e-15));
    const PairGeometry apart = pair_geometry(0.6, 0.8, 0.9);
    CHECK(apart.c == 0);
    CHECK(apart.delta == 0);
    CHECK(std::isfinite(apart.nx + apart.ny));
    CHECK(apart.nx == Approx(0.6).epsilon(1e-15)); // |l| = 1: n = l / |l| also when apart
    CHECK(apart.ny == Approx(0.8).epsilon(1e-15));
    // coincident centres have no normal: not finite, which the driver reports as an instability
    const PairGeometry same = pair_geometry(0, 0, 1);
    CHECK(same.c == 1);
    CHECK_FALSE(std::isfinite(same.nx + same.ny));
}

TEST_CASE("the relative velocity is that of the total (affine plus fluctuating) velocities at the contact point", "[dem][law][affine]")
{
    // cell rates h'/h and a pair straddling the x boundary of a cell of width L
    const double ex = 2e-3, ey = -3e-3, L = 12;
    const double xi = 0.3, yi = 5.0, xj_image = L - 0.5, yj = 5.4; // j's primary image near x = L
    const double vxi = 0.01, vyi = -0.02, vxj = 0.03, vyj = 0.004, ai = 0.6, aj = 0.5, wi = 0.05, wj = -0.02;
    const double dx = (xj_image - L) - xi, dy = yj - yi; // minimum-image branch vector
    const double r = std::hypot(dx, dy), nx = dx / r, ny = dy / r;
    const RelativeVelocity v = relative_velocity(vxj - vxi, vyj - vyi, ex, ey, dx, dy, nx, ny, ai, wi, aj, wj);
    // total velocities: affine field (ex x, ey y) at the image of j next to i, plus fluctuations
    const double ux = (vxj + ex * (xj_image - L)) - (vxi + ex * xi);
    const double uy = (vyj + ey * yj) - (vyi + ey * yi);
    // contact-point velocities of rotation: w x (a n) = a w t for i, -a w t for j (t = (-n_y, n_x))
    CHECK(v.v_n == Approx(ux * nx + uy * ny).epsilon(1e-13));
    CHECK(v.v_t == Approx(-ux * ny + uy * nx - ai * wi - aj * wj).epsilon(1e-13));
    // with no fluctuations and no spin, a purely affine motion still has its affine approach rate
    const RelativeVelocity affine = relative_velocity(0, 0, ex, ey, dx, dy, nx, ny, ai, 0, aj, 0);
    CHECK(affine.v_n == Approx(ex * dx * nx + ey * dy * ny).epsilon(1e-13));
    // and it is the same for every periodic image of j: the branch vector, not the position, enters
    const RelativeVelocity again = relative_velocity(vxj - vxi, vyj - vyi, ex, ey, dx, dy, nx, ny, ai, wi, aj, wj);
    CHECK(again.v_n == v.v_n);
}

namespace {

/// The relative motion of a head-on pair under the law with a given eta (any masses):
/// m_ij delta'' = -f_n, fine velocity Verlet in the test. With attractive = true the raw
/// spring-dashpot force k_n delta - eta v_n is used (no max(0, .)) and the contact ends when
/// the overlap returns to 0; otherwise it ends when the law's force vanishes.
double rate_collision(double m_ij, double eta, bool attractive)
{
    const double k_n = 1000, v0 = 0.1;
    const LawParams law{k_n, k_n, 0.0};
    const double dt = 1e-6 * std::sqrt(m_ij / k_n) * 2 * M_PI;
    auto force = [&](double d, double dd) {
        if (attractive) return k_n * d + eta * dd;
        return hooke_coulomb(law, d > 0 ? 1.0 : 0.0, d > 0 ? d : 0.0, -dd, 0, 0, eta, 0).f_n;
    };
    double delta = 0, ddelta = v0;
    double acc = -force(delta, ddelta) / m_ij;
    bool touched = false;
    for (;;) {
        const double half = ddelta + 0.5 * dt * acc;
        delta += dt * half;
        acc = -force(delta, half) / m_ij;
        ddelta = half + 0.5 * dt * acc;
        if (delta > 0) touched = true;
        if (attractive ? (touched && delta <= 0) : (touched && force(delta, ddelta) <= 0)) break;
    }
    return -ddelta / v0;
}

} // namespace

TEST_CASE("in the fixed-rate variant eta = m_ij gamma_n and the per-pair law's rate is 2 zeta sqrt(k_n / m_ij)", "[dem][law][damping]")
{
    const double gamma_n = 12.5, mi = 2.0, mj = 5.0, m_ij = mi * mj / (mi + mj), zeta = 0.7, k_n = 1000;
    CHECK(damping_eta_rate(gamma_n, 1 / mi, 1 / mj) == Approx(m_ij * gamma_n).epsilon(1e-14));
    CHECK(damping_rate_per_pair(zeta, k_n, 1 / mi, 1 / mj) == Approx(2 * zeta * std::sqrt(k_n / m_ij)).epsilon(1e-14));
    // the per-pair eta divided by m_ij is that rate
    CHECK(damping_eta(2 * zeta * std::sqrt(k_n), 1 / mi, 1 / mj) / m_ij ==
          Approx(damping_rate_per_pair(zeta, k_n, 1 / mi, 1 / mj)).epsilon(1e-14));
}

TEST_CASE("at a fixed damping rate a head-on collision has the restitution of the oscillator damped at gamma_n", "[dem][law][damping]")
{
    // m_ij x'' = -k_n x - m_ij gamma_n x'  <=>  x'' + gamma_n x' + w0^2 x = 0,  w0^2 = k_n / m_ij:
    // beta = gamma_n / 2, w = sqrt(w0^2 - beta^2), x = (v0 / w) e^(-beta t) sin(w t).
    // Back at x = 0 (t = pi / w): e = exp(-beta pi / w) = exp(-pi gamma_n / sqrt(4 w0^2 - gamma_n^2)).
    // The law's force is never attractive: the contact ends earlier, where k_n x + m_ij gamma_n x'
    // = -m_ij x'' vanishes, tan(w t) = 2 beta w / (beta^2 - w^2), and
    // e = -e^(-beta tc) (cos w tc - (beta / w) sin w tc).
    const double k_n = 1000, gamma_n = 20;
    for (double m_ij : {M_PI * 0.125, M_PI * 9 / 8.0 / 2, 2.0}) { // d = 1 on both, d = 3 on both, uneven
        const double w0 = std::sqrt(k_n / m_ij), beta = gamma_n / 2, w = std::sqrt(w0 * w0 - beta * beta);
        const double e_x0 = std::exp(-M_PI * gamma_n / std::sqrt(4 * w0 * w0 - gamma_n * gamma_n));
        const double tc = (M_PI - std::atan2(2 * beta * w, w * w - beta * beta)) / w;
        const double e_force = -std::exp(-beta * tc) * (std::cos(w * tc) - beta / w * std::sin(w * tc));
        const double eta = damping_eta_rate(gamma_n, 0.5 / m_ij, 0.5 / m_ij); // any masses with this m_ij
        INFO("m_ij " << m_ij);
        // the test's own integration step is 1e-6 of a period: errors of that order
        CHECK(rate_collision(m_ij, eta, true) == Approx(e_x0).epsilon(1e-5));
        CHECK(rate_collision(m_ij, eta, false) == Approx(e_force).epsilon(1e-5));
        CHECK(e_force > e_x0); // the attractive tail would slow the separation further
    }
}
