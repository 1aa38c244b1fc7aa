// FIRE minimiser of the enthalpy H = U + sigma3 A of a frictionless packing over the
// grain positions and the two cell lengths (Bitzek et al. 2006; FIRE 2.0 of Guénolé
// et al. 2020, semi-implicit Euler with the half-step back-off). The engine is the
// force and stress evaluator.
#pragma once
#include <csignal>
#include <cstdint>
#include <functional>

#include "dem/system.hpp"

namespace gran::dem {

/// FIRE parameters. Times are in units of sqrt(m / k_n) with m = 1: every grain has
/// unit mass in the minimiser (the minimum does not depend on the masses, and equal
/// masses equalise the contact frequencies).
struct FireParams {
    double dt_start = 0.1;      ///< initial time step
    double dt_max = 0.5;        ///< largest time step
    double dt_min = 0.002;      ///< smallest time step
    int n_delay = 20;           ///< iterations with P > 0 before dt may grow (and initial delay)
    double f_inc = 1.1;         ///< dt growth factor
    double f_dec = 0.5;         ///< dt reduction factor when P <= 0
    double alpha_start = 0.25;  ///< initial mixing factor
    double f_alpha = 0.99;      ///< mixing decay factor
    double cell_mass = 1;       ///< mass of each cell-length degree of freedom (grain masses are 1)
    double max_step = 0.02;     ///< largest move per iteration, in D_min: a grain's, or a cell edge's
                                ///< strain times D_max (the affine change of a contact)
    std::int64_t max_iterations = 1000000;
};

/// When the minimiser stops: |sigma_aa / sigma3 - 1| < tol_stress on both axes and
/// mean |net force| / mean contact normal force < tol_force.
struct FireGoal {
    double sigma3 = 1;
    double tol_stress = 1e-3;
    double tol_force = 1e-3;
};

struct FireStatus {
    std::int64_t iterations = 0;
    double stress_error = 0;  ///< max over the axes of |sigma_aa / sigma3 - 1| (contact stress)
    double force_ratio = 1;   ///< mean |net force| / mean contact normal force (1 without contacts)
    double dt = 0;            ///< the current FIRE time step (units of sqrt(m / k_n))
};

/// Minimise U + sigma3 Lx Ly from the current state of s (friction and damping must be
/// zero, velocities are overwritten). The cell lengths are driven by the generalised
/// forces -dH/dL_x = L_y (sigma_xx - sigma3), -dH/dL_y = L_x (sigma_yy - sigma3) (stress
/// compression positive, grains at fixed reduced positions). On return the velocities
/// are zero and the forces and observables are those of the final state. progress (may
/// be empty) is called every iteration; stop (may be null) is polled and ends the run
/// with Interrupted. Throws Failure when the goal is not reached within max_iterations.
FireStatus fire_minimise(System& s, const FireParams& p, const FireGoal& goal,
                         const std::function<void(const FireStatus&)>& progress = {},
                         const volatile std::sig_atomic_t* stop = nullptr);

} // namespace gran::dem
