// Preparation protocol: a random loose gas of disks in a square periodic cell,
// compressed isotropically without friction to sigma3 until static equilibrium,
// by FIRE minimisation of the enthalpy (default) or by damped dynamics.
#pragma once
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>

#include "dem/fire.hpp"
#include "dem/system.hpp"
#include "io/config.hpp"

namespace gran::dem {

enum class PrepareMethod { fire, md };

/// Parse "fire" / "md"; throws UsageError.
PrepareMethod prepare_method_from_name(const std::string& name);
const char* prepare_method_name(PrepareMethod m);

struct PrepareOptions {
    PrepareMethod method = PrepareMethod::fire;
    std::size_t n = 1000;
    std::uint64_t seed = 1;
    double d_min = 1, d_max = 3;    ///< diameters uniform in [d_min, d_max]
    double phi0 = 0.4;              ///< packing fraction of the initial gas
    double sigma3 = 1;
    double tol_stress = 1e-3;       ///< |sigma_aa / sigma3 - 1| below this, both axes
    double tol_force = 1e-3;        ///< mean |net force| / mean contact normal force below this
    FireParams fire;                ///< fire: the minimiser's parameters (max_iterations included)
    // md: damped dynamics with both cell edges under overdamped stress control
    double dt_factor = 0.1;         ///< dt = c sqrt(m_min / k_n)
    double rate_inertial = 3e-3;    ///< largest compression rate as an inertial number
    double tol_ke = 1e-8;           ///< kinetic energy per grain / (sigma3 <d>^2) below this
    std::int64_t max_steps = 20000000;
    int check_every = 100;
    Params params;                  ///< mu is forced to 0 (and zeta to 0 for fire)
};

struct PrepareResult {
    io::Configuration config;
    std::int64_t steps = 0;         ///< time steps (md) or FIRE iterations (fire)
    double packing_fraction = 0, coordination = 0, sxx = 0, syy = 0, ke_ratio = 0, force_ratio = 0;
};

/// Run the preparation. progress (may be empty) gets a status line now and then;
/// stop (may be null) is polled and ends the run with Interrupted. Throws Failure
/// when equilibrium is not reached within max_steps (md) / fire.max_iterations (fire)
/// or on instability. The configuration has ids sorted, image counters 0, the
/// reference box equal to the final box, timestep 0, time 0 (fire: zero velocities).
PrepareResult prepare(const PrepareOptions& o, const std::function<void(const std::string&)>& progress = {},
                      const volatile std::sig_atomic_t* stop = nullptr);

/// The random gas alone (random sequential addition, largest grains first, ids 1..n).
io::Configuration random_gas(const PrepareOptions& o);

/// dt = c sqrt(m_min / k_n) for the grains of a configuration (rho = 1).
double time_step_from_factor(double c, double r_min, double k_n);

} // namespace gran::dem
