// The DEM engine's driver: frictional disks in a periodic deformable rectangular cell,
// the contact law of dem/contact.hpp, the integrators of dem/integrator.hpp, cell lists
// with a Verlet skin.
// Results are bit-identical for any number of OpenMP threads (see docs/dem.md).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "core/box.hpp"
#include "dem/cell.hpp"
#include "dem/contact.hpp"
#include "dem/integrator.hpp"
#include "dem/layout.hpp"
#include "dem/neighbours.hpp"
#include "dem/threads.hpp"
#include "io/config.hpp"

namespace gran::dem {

/// Parse "gear" / "verlet"; throws UsageError.
Integrator integrator_from_name(const std::string& name);
const char* integrator_name(Integrator integrator);

/// How the normal damping coefficient eta_ij of a pair is set (docs/dem.md, "Normal damping").
enum class Damping : std::uint32_t {
    per_pair = 0, ///< eta_ij = 2 zeta sqrt(m_ij k_n): a fixed fraction of critical for every pair (DESIGN)
    rate = 1,     ///< eta_ij = m_ij gamma_n: one damping rate gamma_n for every pair (LAMMPS's gran/hooke)
};
/// Parse "per-pair" / "rate"; throws UsageError.
Damping damping_from_name(const std::string& name);
const char* damping_name(Damping damping);

/// Physical and numerical parameters (DESIGN section 3 units: sigma3 = D_min = rho = 1).
struct Params {
    double k_n = 1000;          ///< normal stiffness (force per length of overlap)
    double kt_ratio = 1;        ///< k_t / k_n
    double zeta = 0.7;          ///< normal viscous damping, fraction of critical (per_pair mode)
    Damping damping = Damping::per_pair;
    double gamma_n = 0;         ///< rate mode: the damping rate eta_ij / m_ij (1/time), >= 0
    double mu = 0;              ///< Coulomb friction coefficient
    double dt = 1e-3;           ///< time step
    double skin = 0.1;          ///< Verlet skin (length) of the neighbour list
    double max_overlap = 0.2;   ///< instability: overlap beyond this fraction of the smaller radius
    double max_ke = 0.01;       ///< instability: kinetic energy per grain beyond max_ke k_n d_min^2
    Integrator integrator = Integrator::gear;
    bool sort = true;           ///< spatially sort grains at each neighbour-list rebuild
};

/// Quantities from the last force evaluation and the last corrector pass.
struct Observables {
    double sxx = 0, syy = 0, sxy = 0;        ///< total stress (contacts + kinetic), compression positive
    double sxx_c = 0, syy_c = 0, sxy_c = 0;  ///< contact part only
    double ke = 0;                           ///< kinetic energy, translation (fluctuating) + rotation
    double elastic = 0;                      ///< elastic energy of the normal springs, sum k_n delta^2 / 2
    std::int64_t contacts = 0, sliding = 0;
    double sum_fn = 0;                       ///< sum of normal force magnitudes over contacts
    double sum_unbalanced = 0;               ///< sum over grains of |net force|
};

/// The engine's per-grain and per-pair arrays in the checkpoint's layout (internal order).
struct SystemArrays {
    std::vector<std::int64_t> id;
    std::vector<std::int32_t> type, imx, imy;
    std::vector<double> a, inv_m, inv_I, sx, sy, vx, vy, w;
    Derivatives d;                          ///< the integrator's state (j = 0 for Verlet)
    std::vector<double> bsx, bsy;           ///< reduced positions at the last neighbour-list build
    double build_Lx = 1, build_Ly = 1;      ///< cell edges at the last build
    std::vector<std::int32_t> pi, pj;       ///< half list i < j sorted by i
    std::vector<double> pft;                ///< tangential spring force per pair
    std::int64_t rebuilds = 0;
};

class System;
/// Asked once per time step, when the step's cell is final (cx, cy corrected; step and time
/// still those before the step): will anything read the grains after this step? "No" lets
/// the step's grain pass run the next step's predictor too (one pass over the grains less
/// per step; the same arithmetic, so the same bits). It must not throw.
using StepObserver = std::function<bool(const System&)>;

/// The driver: owns the grains (one record each, in the engine's internal order: grains
/// are reordered spatially at every rebuild; ids() keeps the identity), the neighbour list
/// with its contact history, the pair loop that calls the contact law (dem/contact.hpp) and
/// the integrator (dem/integrator.hpp) it advances them with. Every derived quantity
/// (masses from inverse masses, pair damping, index structures) is private and kept
/// consistent by the setters.
class System {
public:
    /// The cell and the clock: the protocol's to drive (nothing is derived from them between
    /// steps, except while ahead: the next step then checks that the cell is unchanged; a
    /// minimiser that moves an edge calls refresh_forces()).
    double xlo = 0, ylo = 0;     ///< fixed lower corner of the cell
    CellAxis cx, cy;
    Box reference;               ///< strain origin
    std::int64_t step = 0;
    double time = 0;

    /// The parameters. Any of them may change between steps: set_params() refreshes what
    /// derives from them at once (the pair damping; a new integrator takes the accelerations
    /// over, Gear's third derivatives starting at zero). Set them before load() or a restore.
    const Params& params() const { return m_p; }
    void set_params(const Params& p);
    /// The quantities of the last force evaluation and corrector pass.
    const Observables& observables() const { return m_obs; }
    /// For a checkpoint's restore only: the observables saved with the state.
    void restore_observables(const Observables& o) { m_obs = o; }

    std::size_t size() const { return m_id.size(); }
    Box box() const { return {xlo, xlo + cx.L, ylo, ylo + cy.L}; }

    /// Initialise from a configuration: velocities (if any) taken as fluctuating velocities,
    /// no contact history. Builds the list and evaluates the forces once (no history increment).
    void load(const io::Configuration& c);
    /// The configuration at the current state, grains sorted by id, positions wrapped
    /// into the box (the state itself is not touched), velocities = fluctuation + affine part.
    io::Configuration configuration() const;

    /// Advance one time step. Throws Failure on instability (nothing is modified afterwards).
    void advance() { advance(StepObserver{}); }
    /// The same, asking `grains_read_after` (if set) whether the grains are read after this
    /// step. When it answers false, the system is left *ahead*: the grains already hold the
    /// next step's prediction, and until the next advance() only the cell, step, time,
    /// observables() and the thread record may be read (every accessor of the grains, the
    /// pairs or the state throws std::logic_error; gran-biaxial answers a signal that
    /// arrives meanwhile with one more step, which it observes, before its checkpoint).
    void advance(const StepObserver& grains_read_after);
    /// The grains hold the next step's prediction (see advance()).
    bool ahead() const { return m_ahead; }
    /// Force evaluation without a tangential-history increment (after load or a
    /// parameter change); sets accelerations and observables.
    void initial_forces();
    /// Rebuild the neighbour list now (wrap, sort, search, carry history).
    void rebuild();
    /// After positions or the cell lengths were changed from outside (a minimiser): rebuild the
    /// neighbour list if the Verlet-skin criterion asks for it, then initial_forces().
    void refresh_forces();

    /// Mean over the contacts of the last force evaluation (pairs that overlap) of the
    /// per-pair damping rate 2 zeta sqrt(k_n / m_ij) (whatever p.damping is): the default
    /// gamma_n of the rate mode. NaN when there is no contact.
    double mean_pair_damping_rate() const;

    /// Total momentum of the fluctuating velocities.
    void momentum(double& px, double& py) const;
    double mass_of(std::size_t i) const { return m_mass[i]; }

    /// Grains in internal order: reduced position, fluctuating velocity, spin, radius, 1/m, 1/I.
    const std::vector<Grain>& grains() const { settled("grains()"); return m_g; }
    const Grain& grain(std::size_t i) const { settled("grain()"); return m_g[i]; }
    /// Set the position and velocity of grain i (internal order); takes effect at the next step.
    void set_motion(std::size_t i, const Motion& q) { settled("set_motion()"); static_cast<Motion&>(m_g[i]) = q; }
    /// The position and velocity of grain i, writable (for an outside algorithm such as a
    /// minimiser; nothing is derived from them). A rebuild reorders the grains.
    Motion& motion(std::size_t i) { settled("motion()"); return m_g[i]; }
    /// Set 1/m and 1/I of grain i (for example 1e-300: an immovable grain); updates what derives from them.
    void set_inverse_mass(std::size_t i, double inv_m, double inv_I);
    const std::vector<std::int64_t>& ids() const { return m_id; }
    /// Image counters (periodic crossings since the start), internal order.
    const std::vector<std::int32_t>& image_x() const { return m_imx; }
    const std::vector<std::int32_t>& image_y() const { return m_imy; }
    std::int64_t rebuilds() const { return m_list.rebuilds(); }
    /// The thread governor's record (steps on one thread, on all).
    const ThreadGovernor& thread_governor() const { return m_threads.governor(); }
    /// Threads the last step ran on (1 below the size where the engine runs serially).
    int threads_last_step() const;

    /// Per-grain net force of the last evaluation (internal order).
    const std::vector<double>& force_x() const { refresh_net_forces(); return m_fx; }
    const std::vector<double>& force_y() const { refresh_net_forces(); return m_fy; }
    const std::vector<double>& torque() const { refresh_net_forces(); return m_tq; }
    /// The neighbour list: pairs (pair_i()[k], pair_j()[k]), i < j, sorted by i, with the
    /// tangential spring force along t = (-n_y, n_x) of each.
    const std::vector<std::int32_t>& pair_i() const { settled("pair_i()"); return m_list.first(); }
    const std::vector<std::int32_t>& pair_j() const { settled("pair_j()"); return m_list.second(); }
    const std::vector<double>& pair_ft() const { settled("pair_ft()"); return m_list.springs(); }
    /// Per-pair force on pair_i()[k] from pair_j()[k] of the last evaluation, and its contact
    /// flag (1 contact, 2 sliding).
    std::vector<double> pair_fx() const;
    std::vector<double> pair_fy() const;
    const std::vector<std::uint8_t>& pair_flag() const { settled("pair_flag()"); return m_pflag; }

    /// The arrays of the state (for checkpoints), and the inverse: takes them (with p,
    /// the cell and obs already set), checks their sizes (throws Failure) and derives the rest.
    SystemArrays save_arrays() const;
    void restore_arrays(SystemArrays&& s);

private:
    template <class Integ> void step_with(Integ& integ, const StepObserver& grains_read_after);
    /// Pair loop and per-grain sums. With a time step (TimeStep in system.cpp): the cell's
    /// correction between the two, the integrator's correction in the grain pass and, when
    /// the grains are not read after the step, the next step's predictor in the same pass.
    /// Without (nullptr): the initial evaluation, which adds no history.
    template <class Step> void compute_forces(Step* time_step);
    /// The predictor pass of a step that the previous one did not predict; returns the
    /// largest squared displacement since the list's build and fills m_kin.
    template <class Integ> double predict_grains(Integ& integ, const StepConstants& k);
    /// m_kin from the grains as they are (after a rebuild reordered them).
    void kinetic_blocks();
    /// Throws std::logic_error when the system is ahead (see advance()).
    void settled(const char* what) const { if (m_ahead) throw_ahead(what); }
    [[noreturn]] void throw_ahead(const char* what) const;
    void rebuild_at(double Lx, double Ly);
    /// After the list changed (rebuild, restore): the per-pair and per-slot arrays, masses, damping.
    void pairs_changed();
    void refresh_damping();
    /// Rebuilds when the Verlet-skin criterion asks for it at cell edges Lx, Ly; true if it did.
    bool check_rebuild(double max_disp2, double Lx, double Ly);
    void fail_instability(const std::string& what) const;
    /// Makes the integrator of params().integrator with state d.
    void use_integrator(Derivatives&& d);

    Params m_p;
    Observables m_obs;
    std::vector<Grain> m_g;
    std::vector<std::int64_t> m_id;
    std::vector<std::int32_t> m_type, m_imx, m_imy;
    std::variant<GearPC3, VelocityVerlet> m_integ;
    NeighbourList m_list;                       ///< the pairs, their springs, the build state, the slots
    /// Net force and torque per grain: written by the initial evaluation; after a time step
    /// summed from the incidence slots when asked (a step does not write them: less traffic).
    mutable std::vector<double> m_fx, m_fy, m_tq;
    mutable bool m_net_stale = false;
    void refresh_net_forces() const;
    std::vector<double> m_peta;                 ///< per-pair damping eta (2 zeta sqrt(m_ij k_n) or m_ij gamma_n)
    bool m_damping_stale = false;               ///< a mass changed since m_peta was computed
    std::vector<double> m_mass, m_inertia;      ///< 1/inv_m, 1/inv_I (no divisions in the loops)
    std::vector<std::uint8_t> m_pflag;          ///< 1 contact, 2 sliding
    std::vector<double> m_incx, m_incy, m_inct; ///< per slot: force on the grain, tangential force
    double m_amin = 0;                          ///< smallest radius (the kinetic-energy limit)
    std::vector<double> m_block;                ///< per-block partial sums (fixed block size)
    /// Per grain block: the kinetic stress sums (xx, yy, xy) of the predicted velocities of
    /// the coming step, written by whichever pass predicted them.
    std::vector<double> m_kin;
    bool m_ahead = false;                       ///< the grains hold the next step's prediction
    CellAxis m_ahead_x, m_ahead_y;              ///< the cell that prediction was made for
    StepThreads m_threads;
    int m_nt = 1;                               ///< threads of the parallel loops in this step
};

} // namespace gran::dem
