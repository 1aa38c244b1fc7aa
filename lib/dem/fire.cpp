#include "dem/fire.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace gran::dem {

namespace {

FireStatus status_of(const System& s, const FireGoal& g)
{
    FireStatus st;
    const Observables& ob = s.observables();
    st.stress_error = std::max(std::abs(ob.sxx_c / g.sigma3 - 1), std::abs(ob.syy_c / g.sigma3 - 1));
    const double n = static_cast<double>(s.size());
    st.force_ratio = ob.contacts && ob.sum_fn > 0
                         ? (ob.sum_unbalanced / n) / (ob.sum_fn / static_cast<double>(ob.contacts))
                         : 1.0;
    return st;
}

} // namespace

FireStatus fire_minimise(System& s, const FireParams& p, const FireGoal& goal,
                         const std::function<void(const FireStatus&)>& progress,
                         const volatile std::sig_atomic_t* stop)
{
    if (s.params().mu != 0 || s.params().zeta != 0) throw Failure("the FIRE minimiser needs mu = 0 and no damping");
    const std::size_t n = s.size();
    // The grains' FIRE velocities live in the engine's velocities: the neighbour-list rebuild
    // permutes them with the grains, and with zeta = 0 and mu = 0 they do not enter the forces.
    for (std::size_t i = 0; i < n; ++i) {
        Motion& q = s.motion(i);
        q.vx = q.vy = q.w = 0;
    }
    s.cx.L1 = s.cy.L1 = 0;
    s.refresh_forces();

    double a_min = INFINITY, a_max = 0;
    for (const Grain& g : s.grains()) {
        a_min = std::min(a_min, g.a);
        a_max = std::max(a_max, g.a);
    }
    const double t0 = std::sqrt(1.0 / s.params().k_n); // sqrt(m / k_n), m = 1
    const double step_limit = p.max_step * 2 * a_min, d_max = 2 * a_max;
    const double M = p.cell_mass;
    double dt = p.dt_start * t0;
    const double dt_max = p.dt_max * t0, dt_min = p.dt_min * t0;
    double alpha = p.alpha_start;
    double Vx = 0, Vy = 0; // cell-length velocities
    std::int64_t n_pos = 0;
    // A rebuild permutes the grains: their records are looked up afresh by index each time.
    auto vx = [&](std::size_t i) -> double& { return s.motion(i).vx; };
    auto vy = [&](std::size_t i) -> double& { return s.motion(i).vy; };

    // Move every degree of freedom by tau times its velocity, tau capped so that nothing moves
    // farther than step_limit (a grain, or a contact under the cell's affine strain).
    auto move = [&](double tau) {
        double vmax2 = 0;
        for (std::size_t i = 0; i < n; ++i) vmax2 = std::max(vmax2, vx(i) * vx(i) + vy(i) * vy(i));
        const double largest = std::abs(tau) * std::max({std::sqrt(vmax2), std::abs(Vx) / s.cx.L * d_max,
                                                         std::abs(Vy) / s.cy.L * d_max});
        if (largest > step_limit) tau *= step_limit / largest;
        const double ilx = tau / s.cx.L, ily = tau / s.cy.L;
        for (std::size_t i = 0; i < n; ++i) {
            Motion& q = s.motion(i);
            q.sx += q.vx * ilx;
            q.sy += q.vy * ily;
        }
        s.cx.L += tau * Vx;
        s.cy.L += tau * Vy;
    };

    FireStatus st = status_of(s, goal);
    for (std::int64_t it = 0;; ++it) {
        st = status_of(s, goal);
        st.iterations = it;
        st.dt = dt / t0;
        if (st.stress_error < goal.tol_stress && st.force_ratio < goal.tol_force) break;
        if (stop && *stop) throw Interrupted(*stop, "interrupted at FIRE iteration " + std::to_string(it));
        if (progress) progress(st);
        if (it >= p.max_iterations) {
            std::ostringstream m;
            m.precision(3);
            m << "no equilibrium after " << it << " FIRE iterations (stress error " << st.stress_error
              << ", tolerance " << goal.tol_stress << "; force ratio " << st.force_ratio << ", tolerance "
              << goal.tol_force << "); raise --max-iterations or loosen the tolerances";
            throw Failure(m.str());
        }
        const double* F_x = s.force_x().data();
        const double* F_y = s.force_y().data();
        // Generalised forces on the cell lengths: -dH/dL_a = L_b (sigma_aa - sigma3).
        const double Gx = s.cy.L * (s.observables().sxx_c - goal.sigma3);
        const double Gy = s.cx.L * (s.observables().syy_c - goal.sigma3);

        // Power P = F . v (serial sums: the same for any thread count).
        double P = Gx * Vx + Gy * Vy;
        for (std::size_t i = 0; i < n; ++i) P += F_x[i] * vx(i) + F_y[i] * vy(i);
        if (P > 0) {
            if (++n_pos > p.n_delay) {
                dt = std::min(dt * p.f_inc, dt_max);
                alpha *= p.f_alpha;
            }
        } else {
            n_pos = 0;
            if (it >= p.n_delay) { // no slowing down during the initial delay
                dt = std::max(dt * p.f_dec, dt_min);
                alpha = p.alpha_start;
            }
            move(-0.5 * dt); // FIRE 2.0: back off half a step, then stop
            for (std::size_t i = 0; i < n; ++i) vx(i) = vy(i) = 0;
            Vx = Vy = 0;
        }
        // Semi-implicit Euler: v += dt F / m, then mix v towards F (mass-weighted norms,
        // v' = sqrt(m) v, F' = F / sqrt(m)): v <- (1 - alpha) v + alpha |v'| F / (m |F'|).
        double v2 = 0, f2 = 0;
        Vx += dt * Gx / M;
        Vy += dt * Gy / M;
        for (std::size_t i = 0; i < n; ++i) {
            vx(i) += dt * F_x[i];
            vy(i) += dt * F_y[i];
            v2 += vx(i) * vx(i) + vy(i) * vy(i);
            f2 += F_x[i] * F_x[i] + F_y[i] * F_y[i];
        }
        v2 += M * (Vx * Vx + Vy * Vy);
        f2 += (Gx * Gx + Gy * Gy) / M;
        if (f2 > 0) {
            const double c = alpha * std::sqrt(v2 / f2);
            for (std::size_t i = 0; i < n; ++i) {
                vx(i) = (1 - alpha) * vx(i) + c * F_x[i];
                vy(i) = (1 - alpha) * vy(i) + c * F_y[i];
            }
            Vx = (1 - alpha) * Vx + c * Gx / M;
            Vy = (1 - alpha) * Vy + c * Gy / M;
        }
        move(dt);
        s.refresh_forces();
    }
    for (std::size_t i = 0; i < n; ++i) vx(i) = vy(i) = 0;
    s.refresh_forces();
    return st;
}

} // namespace gran::dem
