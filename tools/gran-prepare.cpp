// gran-prepare: a dense, isotropic, periodic packing of frictionless disks at sigma3.
#include <sstream>

#include "core/cli.hpp"
#include "core/signals.hpp"
#include "dem/prepare.hpp"
#include "io/config.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-prepare", "[OPTION]... -n N",
        "Prepare N disks (diameters uniform in [D_min, D_max], D_min = 1, D_max = 3 by default): a random gas in a\n"
        "square periodic cell, compressed isotropically without friction under stress control\n"
        "to sigma3 = 1 until static equilibrium (stress error, kinetic energy and unbalanced\n"
        "force below their tolerances). Writes the configuration (.gran binary when the name\n"
        "ends in .gran, a LAMMPS text dump otherwise) with the reference box set to the final\n"
        "box, zero image counters and the velocities; prints what it reached on standard error.");
    long n = 0;
    int threads = 1;
    std::string output;
    gran::dem::PrepareOptions o;
    double kn_level = 1000;
    tool.option("number,n", n, "N", "number of grains", false);
    tool.seed_option(o.seed);
    tool.output_option(output);
    tool.option("d-max", o.d_max, "D", "largest diameter in units of D_min (size ratio; the method's is 3)");
    tool.option("kn-level", kn_level, "KAPPA", "stiffness level k_n / sigma3");
    tool.option("kt-ratio", o.params.kt_ratio, "R", "k_t / k_n");
    tool.option("damping", o.params.zeta, "ZETA", "normal viscous damping, fraction of critical");
    tool.option("dt-factor", o.dt_factor, "C", "time step dt = C sqrt(m_min / k_n)");
    tool.option("gas-fraction", o.phi0, "PHI", "packing fraction of the initial random gas");
    tool.option("rate", o.rate_inertial, "I", "largest compression rate, as an inertial number");
    tool.option("tol-stress", o.tol_stress, "T", "equilibrium: |sigma_aa / sigma3 - 1| below T on both axes");
    tool.option("tol-ke", o.tol_ke, "T", "equilibrium: kinetic energy per grain / (sigma3 <d>^2) below T");
    tool.option("tol-force", o.tol_force, "T", "equilibrium: mean |net force| / mean contact force below T");
    tool.option("max-steps", o.max_steps, "S", "give up (exit 1) after S steps");
    tool.option("skin", o.params.skin, "S", "Verlet skin of the neighbour list (length)");
    tool.threads_option(threads);
    tool.example("gran-prepare -n 10000 --seed 7 -o sample.gran");
    return tool.run(argc, argv, [&] {
        gran::cli::require(n > 0, "-n must be positive");
        // One grain alone has nothing to press against: it would run to --max-steps.
        gran::cli::require(n >= 2, "-n must be at least 2: one grain alone cannot be compressed to a packing");
        for (auto [name, v] : {std::pair{"kn-level", kn_level}, {"kt-ratio", o.params.kt_ratio},
                               {"dt-factor", o.dt_factor}, {"gas-fraction", o.phi0}, {"rate", o.rate_inertial},
                               {"tol-stress", o.tol_stress}, {"tol-ke", o.tol_ke}, {"tol-force", o.tol_force},
                               {"skin", o.params.skin}})
            gran::cli::require_positive(name, v);
        gran::cli::require_non_negative("damping", o.params.zeta);
        gran::cli::require(o.d_max >= o.d_min, "--d-max must be at least 1 (D_min)");
        gran::cli::require(o.phi0 < 0.6, "--gas-fraction must be below 0.6 (random addition jams near 0.55)");
        gran::cli::require(o.max_steps > 0, "--max-steps must be positive");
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
          << " sigma_xx " << res.sxx << " sigma_yy " << res.syy << " steps " << res.steps;
        tool.message(m.str());
    });
}
