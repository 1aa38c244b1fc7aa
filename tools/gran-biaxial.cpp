// gran-biaxial: strain-controlled biaxial test of a prepared sample (DEM), with the
// macroscopic curve, snapshot pairs and exact checkpoints.
#include <iostream>
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "dem/biaxial.hpp"
#include "dem/checkpoint.hpp"
#include "dem/plan.hpp"
#include "io/config.hpp"
#include "io/input.hpp"
#include "io/numbers.hpp"
#include "core/paths.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-biaxial", "[OPTION]... IN --until EPS1 --curve FILE",
        "Load the configuration IN (from gran-prepare; or a checkpoint) in a biaxial test: L_y shortens\n"
        "at the constant axial strain rate set by the inertial number, sigma_xx is held at sigma3 by a\n"
        "cell mass on L_x, friction mu switched on. Writes the curve table with the columns\n"
        "step time eps1 eps2 epsv sigma1 sigma2 tau coord sliding ke (strains and stresses positive\n"
        "in compression, tau = (sigma1 - sigma3)/sigma3, coord = 2 contacts / N), snapshot pairs and\n"
        "checkpoints; --resume continues a checkpoint bit-identically (IN is then not needed).");
    std::string input = "-", curve, snap_at, snap_dir = ".", checkpoint, keep, resume, integrator, damping_mode;
    std::optional<double> mu, zeta, kn, kt, dtf, sps, inertial, cell_mass, skin, gamma_n;
    double until = -1, curve_every = 1e-4, window = 5e-6, ckpt_every = 0;
    int threads = 1;
    bool plan = false;
    std::optional<double> plan_grains, plan_d_max, plan_rate;
    tool.option("until", until, "EPS1", "stop at the first step with eps1 >= EPS1 (required)", false);
    tool.output_file_option("curve", curve, "FILE", "write the curve table to FILE (required; - for standard output)");
    tool.option("curve-every", curve_every, "DEPS", "a curve row each time eps1 crosses a multiple of DEPS");
    tool.option("snap-at", snap_at, "LIST", "comma list of eps1 targets: a snapshot pair DIR/<e>_a.gran, <e>_b.gran");
    tool.option("window", window, "W", "the b snapshot at the first step with eps1 >= eps1(a) + W");
    tool.option("snap-dir", snap_dir, "DIR", "folder of the snapshots and their index.txt");
    tool.output_file_option("checkpoint", checkpoint, "FILE", "rolling full-state checkpoint (atomic; also at the end and on SIGINT/SIGTERM)");
    tool.option("checkpoint-every", ckpt_every, "EPS", "a checkpoint each time eps1 crosses a multiple of EPS", false);
    tool.option("keep-checkpoints", keep, "DIR", "also keep every checkpoint in DIR, listed in DIR/index.txt");
    tool.input_file_option("resume", resume, "CKPT", "continue the run saved in CKPT (physics options come from it)",
                           "checkpoint");
    tool.threads_option(threads);
    tool.option("integrator", integrator, "NAME", "gear (3rd-order predictor-corrector) or verlet [gear]");
    tool.option("dt-factor", dtf, "C", "time step dt = C sqrt(m_min / k_n) [0.1 gear, 0.3 verlet: see bench/results/accuracy.txt]");
    tool.option("strain-per-step", sps, "S", "time step from the axial strain per step instead (the method: 8.5e-9)");
    tool.option("inertial", inertial, "I", "inertial number I = eps1' <d> sqrt(rho / sigma3) [5e-5]");
    tool.option("mu", mu, "MU", "friction coefficient [1]");
    tool.option("damping", zeta, "ZETA", "normal viscous damping, fraction of critical [0.7]");
    tool.option("damping-mode", damping_mode, "MODE", "per-pair: eta = 2 ZETA sqrt(m_ij k_n); rate: eta = m_ij gamma_n [per-pair]");
    tool.option("gamma-n", gamma_n, "G", "rate mode: the damping rate [mean 2 ZETA sqrt(k_n/m_ij) over the loaded contacts]");
    tool.option("kn-level", kn, "KAPPA", "stiffness level k_n / sigma3 [1000]");
    tool.option("kt-ratio", kt, "R", "k_t / k_n [1]");
    tool.option("cell-mass", cell_mass, "M", "mass of the lateral cell degree of freedom [total grain mass / sqrt(N)]");
    tool.option("skin", skin, "S", "Verlet skin of the neighbour list [0.1]");
    tool.flag("plan", plan, "print the run's cost instead of running it: dt, strain per step, steps to --until and\n"
              "estimated CPU seconds (lib/dem/plan; IN, or --plan-grains for a sample not prepared yet)");
    tool.option("plan-grains", plan_grains, "N", "--plan without IN: N grains of diameters uniform in [1, --plan-d-max]");
    tool.option("plan-d-max", plan_d_max, "D", "--plan without IN: the size ratio [3]");
    tool.option("plan-rate", plan_rate, "R", "--plan: particle steps per CPU second [2.469e7: bench/results/md.txt]");
    tool.positional("in", input);
    tool.example("gran-biaxial --plan --plan-grains 10000 --until 0.015 --inertial 5e-5 --integrator verlet");
    tool.example("gran-biaxial sample.gran --until 0.01 --curve curve.txt --snap-at 0.002,0.005 --window 5e-6 --snap-dir snaps");
    tool.example("gran-biaxial sample.gran --until 0.02 --curve curve.txt --checkpoint run.ckpt --checkpoint-every 0.001");
    tool.example("gran-biaxial --resume run.ckpt --until 0.02 --curve curve.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require(until >= 0, "--until EPS1 is required");
        // eps1 = 1 - L_y/L_y0 is a fraction (0.01 is 1 %); half the cell height is beyond any biaxial test.
        gran::cli::require(until <= 0.5, "--until " + gran::cli::format_number(until) +
                                             " is not a sane axial strain (at most 0.5; 0.01 is 1 %)");
        gran::cli::require(plan || !curve.empty(), "--curve FILE is required");
        gran::cli::require_positive("curve-every", curve_every);
        gran::cli::require_positive("window", window);
        gran::cli::require_non_negative("checkpoint-every", ckpt_every);
        gran::cli::require(ckpt_every == 0 || !checkpoint.empty(), "--checkpoint-every needs --checkpoint FILE");
        gran::cli::require(keep.empty() || !checkpoint.empty(), "--keep-checkpoints needs --checkpoint FILE");
        gran::cli::require(!(dtf && sps), "give --dt-factor or --strain-per-step, not both");
        for (auto [name, v] : {std::pair{"dt-factor", dtf}, {"strain-per-step", sps}, {"inertial", inertial},
                               {"kn-level", kn}, {"kt-ratio", kt}, {"cell-mass", cell_mass}, {"skin", skin}})
            if (v) gran::cli::require_positive(name, *v);
        if (mu) gran::cli::require_non_negative("mu", *mu);
        if (zeta) gran::cli::require_non_negative("damping", *zeta);
        if (gamma_n) gran::cli::require_non_negative("gamma-n", *gamma_n);
        gran::dem::BiaxialPhysics ph{mu, zeta, kn, kt, dtf, sps, inertial, cell_mass, std::nullopt, skin,
                                     std::nullopt, std::nullopt, gamma_n};
        if (!integrator.empty()) ph.integrator = gran::dem::integrator_from_name(integrator);
        if (!damping_mode.empty()) ph.damping = gran::dem::damping_from_name(damping_mode);
        gran::cli::require(!gamma_n || damping_mode == "rate", "--gamma-n needs --damping-mode rate");
        gran::cli::require(!(gamma_n && zeta), "give --damping ZETA (the default rate) or --gamma-n, not both");
        if (plan) { // the cost alone: nothing is run or written
            gran::cli::require(resume.empty(), "--plan plans a fresh run (not --resume)");
            gran::cli::require(plan_grains.has_value() != (input != "-"), "--plan needs IN or --plan-grains N (one of them)");
            if (plan_grains) gran::cli::require_positive("plan-grains", *plan_grains);
            if (plan_rate) gran::cli::require_positive("plan-rate", *plan_rate);
            const auto g = plan_grains ? gran::dem::grain_sizes_uniform(static_cast<std::size_t>(*plan_grains), 1,
                                                                          plan_d_max.value_or(3.0))
                                       : gran::dem::grain_sizes(gran::io::read_configuration(input));
            const auto p = gran::dem::plan_biaxial(g, ph, until, plan_rate.value_or(gran::dem::default_particle_steps_per_cpu_s));
            std::cout << "grains " << g.n << "\ndt " << gran::io::to_text(p.dt) << "\nstrain_per_step "
                      << gran::io::to_text(p.strain_per_step) << "\nsteps " << gran::io::to_text(p.steps)
                      << "\ncpu_s " << gran::io::to_text(p.cpu_s) << "\n";
            return;
        }
        gran::dem::BiaxialOutputs out;
        out.until = until;
        out.curve_path = curve;
        out.curve_every = curve_every;
        if (!snap_at.empty()) {
            out.snap_values = gran::cli::parse_number_list("snap-at", snap_at);
            std::size_t start = 0;
            while (start <= snap_at.size()) {
                std::size_t end = snap_at.find(',', start);
                if (end == std::string::npos) end = snap_at.size();
                out.snap_text.push_back(snap_at.substr(start, end - start));
                start = end + 1;
            }
        }
        for (std::size_t k = 0; k < out.snap_values.size(); ++k)
            for (std::size_t m = 0; m < k; ++m)
                gran::cli::require(out.snap_values[m] != out.snap_values[k],
                                   "--snap-at lists " + out.snap_text[k] + " twice");
        out.window = window;
        out.snap_dir = snap_dir;
        out.checkpoint_path = checkpoint;
        out.checkpoint_every = ckpt_every;
        out.keep_dir = keep;
        gran::dem::check_outputs(out, resume.empty() ? input : "-", resume);
        // Output folders before any work (the files were checked by the cli layer).
        for (const auto& dir : {keep, out.snap_text.empty() ? std::string() : snap_dir})
            if (!dir.empty()) gran::check_folder_creatable(dir);
        gran::dem::set_threads(threads);
        gran::dem::BiaxialRun run;
        if (resume.empty() && input != "-" && gran::dem::is_checkpoint(gran::io::read_all(input))) resume = input;
        if (!resume.empty()) run.resume(resume, ph);
        else run.start(gran::io::read_configuration(input), ph);
        gran::install_stop_signals();
        run.run(out, [&](const std::string& s) { tool.progress_line(s); }, gran::stop_flag());
        tool.progress_done();
        run.write_curve(curve);
        if (threads > 1) { // what the thread governor chose (dem/threads.hpp): the results do not depend on it
            const auto& gov = run.sys.thread_governor();
            if (run.sys.size() < gran::dem::parallel_min_grains)
                tool.message("every step on one thread: below " + std::to_string(gran::dem::parallel_min_grains) +
                             " grains the engine runs serially");
            else
                tool.message(std::to_string(gov.steps_multi()) + " steps on " + std::to_string(threads) +
                             " threads, " + std::to_string(gov.steps_single()) +
                             " on one (probes that found every core taken: " + std::to_string(gov.busy_probes()) +
                             ")");
        }
    });
}
