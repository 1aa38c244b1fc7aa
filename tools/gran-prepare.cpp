// gran-prepare: a dense, isotropic, periodic packing of frictionless disks at sigma3.
#include <iostream>
#include <sstream>

#include "core/cli.hpp"
#include "core/signals.hpp"
#include "io/numbers.hpp"
#include "dem/plan.hpp"
#include "dem/prepare.hpp"
#include "io/config.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-prepare", "[OPTION]... -n N",
        "Prepare N disks (diameters uniform in [D_min, D_max], D_min = 1, D_max = 3 by default): a random gas in a\n"
        "square periodic cell, compressed isotropically without friction to sigma3 = 1 until static\n"
        "equilibrium (stress error and unbalanced force below their tolerances). --method md (the\n"
        "default) runs damped dynamics with both edges under stress control (and also waits for the\n"
        "kinetic energy to fall below --tol-ke); --method fire minimises the enthalpy U + sigma3 A\n"
        "over the grain positions and both cell lengths with FIRE 2.0, about ten times faster, with\n"
        "slightly looser packings (see docs/dem.md). Writes the configuration (.gran binary when the\n"
        "name ends in .gran, a LAMMPS text dump otherwise) with the reference box set to the final\n"
        "box, zero image counters and the velocities (zero with fire); prints what it reached on\n"
        "standard error.");
    std::string method = "md";
    long n = 0;
    int threads = 1;
    std::string output;
    gran::dem::PrepareOptions o;
    double kn_level = 1000;
    bool plan = false;
    tool.option("number,n", n, "N", "number of grains", false);
    tool.seed_option(o.seed);
    tool.output_option(output);
    tool.option("d-max", o.d_max, "D", "largest diameter in units of D_min (size ratio; the method's is 3)");
    tool.option("kn-level", kn_level, "KAPPA", "stiffness level k_n / sigma3");
    tool.option("kt-ratio", o.params.kt_ratio, "R", "k_t / k_n");
    tool.option("damping", o.params.zeta, "ZETA", "normal viscous damping, fraction of critical");
    tool.option("method", method, "M", "md (damped dynamics) or fire (enthalpy minimisation)");
    tool.option("gas-fraction", o.phi0, "PHI", "packing fraction of the initial random gas");
    tool.option("tol-stress", o.tol_stress, "T", "equilibrium: |sigma_aa / sigma3 - 1| below T on both axes");
    tool.option("tol-force", o.tol_force, "T", "equilibrium: mean |net force| / mean contact force below T");
    tool.option("max-iterations", o.fire.max_iterations, "K", "fire: give up (exit 1) after K iterations");
    tool.option("fire-dt-max", o.fire.dt_max, "C", "fire: largest time step, C sqrt(m / k_n) (unit masses)");
    tool.option("fire-dt-start", o.fire.dt_start, "C", "fire: initial time step, C sqrt(m / k_n)");
    tool.option("fire-cell-mass", o.fire.cell_mass, "M", "fire: mass of each cell-length degree of freedom (grains: 1)");
    tool.option("fire-max-step", o.fire.max_step, "D", "fire: largest move per iteration, in D_min");
    tool.option("fire-alpha", o.fire.alpha_start, "A", "fire: initial velocity-mixing factor");
    tool.option("fire-delay", o.fire.n_delay, "K", "fire: iterations with positive power before the step grows");
    tool.option("dt-factor", o.dt_factor, "C", "md: time step dt = C sqrt(m_min / k_n)");
    tool.option("rate", o.rate_inertial, "I", "md: largest compression rate, as an inertial number");
    tool.option("tol-ke", o.tol_ke, "T", "md: kinetic energy per grain / (sigma3 <d>^2) below T");
    tool.option("max-steps", o.max_steps, "S", "md: give up (exit 1) after S steps");
    tool.option("skin", o.params.skin, "S", "Verlet skin of the neighbour list (length)");
    tool.threads_option(threads);
    tool.flag("plan", plan, "print the estimated CPU seconds of this preparation instead of running it\n"
              "(lib/dem/plan: n^1.5 from the method's measured 10 000-grain samples, bench/results/prepare.txt)");
    tool.example("gran-prepare -n 10000 --seed 7 -o sample.gran");
    tool.example("gran-prepare -n 40000 --method fire --plan");
    return tool.run(argc, argv, [&] {
        gran::cli::require(n > 0, "-n must be positive");
        // One grain alone has nothing to press against: it would run to --max-steps.
        gran::cli::require(n >= 2, "-n must be at least 2: one grain alone cannot be compressed to a packing");
        for (auto [name, v] : {std::pair{"kn-level", kn_level}, {"kt-ratio", o.params.kt_ratio},
                               {"dt-factor", o.dt_factor}, {"gas-fraction", o.phi0}, {"rate", o.rate_inertial},
                               {"tol-stress", o.tol_stress}, {"tol-ke", o.tol_ke}, {"tol-force", o.tol_force},
                               {"skin", o.params.skin}, {"fire-dt-max", o.fire.dt_max},
                               {"fire-dt-start", o.fire.dt_start}, {"fire-cell-mass", o.fire.cell_mass},
                               {"fire-max-step", o.fire.max_step}, {"fire-alpha", o.fire.alpha_start}})
            gran::cli::require_positive(name, v);
        gran::cli::require_non_negative("damping", o.params.zeta);
        gran::cli::require(o.d_max >= o.d_min, "--d-max must be at least 1 (D_min)");
        gran::cli::require(o.phi0 < 0.6, "--gas-fraction must be below 0.6 (random addition jams near 0.55)");
        gran::cli::require(o.max_steps > 0, "--max-steps must be positive");
        gran::cli::require(o.fire.max_iterations > 0, "--max-iterations must be positive");
        gran::cli::require(o.fire.n_delay >= 0, "--fire-delay must not be negative");
        gran::cli::require(o.fire.alpha_start < 1, "--fire-alpha must be below 1");
        gran::cli::require(o.fire.dt_start <= o.fire.dt_max, "--fire-dt-start must not exceed --fire-dt-max");
        o.method = gran::dem::prepare_method_from_name(method);
        if (plan) {
            std::cout << "grains " << n << "\ncpu_s "
                      << gran::io::to_text(gran::dem::plan_prepare_cpu_s(static_cast<std::size_t>(n),
                             gran::dem::prepare_ref_grains, gran::dem::prepare_ref_cpu_s(o.method))) << "\n";
            return;
        }
        gran::dem::set_threads(threads);
        gran::install_stop_signals();
        o.n = static_cast<std::size_t>(n);
        o.params.k_n = kn_level * o.sigma3;
        auto res = gran::dem::prepare(o, [&](const std::string& s) { tool.progress_line(s); }, gran::stop_flag());
        tool.progress_done();
        gran::io::write_configuration(output, res.config, gran::io::format_from_extension(output));
        std::ostringstream m;
        m.precision(6);
        m << "n " << n << " packing_fraction " << res.packing_fraction << " coordination " << res.coordination
          << " sigma_xx " << res.sxx << " sigma_yy " << res.syy << " force_ratio " << res.force_ratio
          << (o.method == gran::dem::PrepareMethod::fire ? " iterations " : " steps ") << res.steps;
        tool.message(m.str());
    });
}
