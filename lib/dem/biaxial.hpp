// Biaxial test protocol: constant axial strain rate on L_y (from the inertial
// number), lateral stress sigma3 held by a cell mass on L_x; curve rows,
// snapshot pairs, rolling checkpoints and exact resume.
#pragma once
#include <csignal>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dem/checkpoint.hpp"
#include "dem/system.hpp"
#include "io/config.hpp"

namespace gran::dem {

/// Physics of a biaxial run; unset fields take the defaults on a fresh start and,
/// on resume, must agree with the checkpoint when set.
struct BiaxialPhysics {
    std::optional<double> mu, zeta, k_n, kt_ratio, dt_factor, strain_per_step, inertial, cell_mass, sigma3, skin;
    std::optional<Integrator> integrator;
    /// Normal damping: per-pair (default) or rate; in rate mode gamma_n (1/time) if given,
    /// else the mean per-pair rate 2 zeta sqrt(k_n / m_ij) over the loaded configuration's contacts.
    std::optional<Damping> damping;
    std::optional<double> gamma_n;
};

/// Default time-step factors, chosen from the run-time-against-error benchmark
/// (bench/results/accuracy.txt): the largest factor of each integrator whose
/// errors stay on the floor set by the chaotic divergence of trajectories.
inline constexpr double default_dt_factor_gear = 0.1, default_dt_factor_verlet = 0.3;
inline double default_dt_factor(Integrator integrator)
{
    return integrator == Integrator::verlet ? default_dt_factor_verlet : default_dt_factor_gear;
}

/// What to write while running (none of it changes the physics).
struct BiaxialOutputs {
    double until = 0.01;
    std::string curve_path;
    double curve_every = 1e-4;
    std::vector<std::string> snap_text;   ///< targets as typed
    std::vector<double> snap_values;
    double window = 0;
    std::string snap_dir;
    std::string checkpoint_path;
    double checkpoint_every = 0;          ///< 0: only at the end and on a stop signal
    std::string keep_dir;
};

/// The 11 contract columns of the curve table.
extern const std::vector<std::string> curve_columns;

/// Check the outputs of a run before any work (UsageError): every --snap-at target within
/// --until (with its window) and short enough for a checkpoint; no snapshot, index or
/// output file naming the input (input, "-" for none), the checkpoint resumed (resume,
/// "" for none; --checkpoint may roll it on) or another output; the snapshot and kept
/// checkpoint folders distinct.
void check_outputs(const BiaxialOutputs& out, const std::string& input, const std::string& resume);

class BiaxialRun {
public:
    System sys;
    BiaxialState st;

    /// Fresh start from a configuration (its reference box is the strain origin); grains are
    /// taken in id order whatever the order of the rows, so the run depends on the packing only.
    void start(const io::Configuration& c, const BiaxialPhysics& physics);
    /// Continue from a checkpoint file; throws UsageError if a set physics field conflicts.
    void resume(const std::string& path, const BiaxialPhysics& physics);
    /// Run to out.until. progress (may be empty) gets a line now and then; stop is polled
    /// every step: on a signal a checkpoint is written (if asked) and Interrupted thrown.
    void run(const BiaxialOutputs& out, const std::function<void(const std::string&)>& progress = {},
             const volatile std::sig_atomic_t* stop = nullptr);

    double eps1() const { return 1.0 - sys.cy.L / sys.reference.ly(); }
    double eps2() const { return 1.0 - sys.cx.L / sys.reference.lx(); }
    /// The current curve row (contract columns).
    std::vector<double> row() const;
    /// Rows recorded so far plus the final row of the last run().
    const std::vector<double>& curve() const { return m_curve; }
    /// Write the curve table (metadata + rows of curve()).
    void write_curve(const std::string& path) const;
    void write_checkpoint(const std::string& path) const;

private:
    bool m_resumed = false;
    std::vector<double> m_curve;
};

/// Strain rate from the inertial number: eps1' = I sqrt(sigma3 / rho) / <d>, rho = 1.
double strain_rate_from_inertial(double inertial, double sigma3, double mean_diameter);

} // namespace gran::dem
