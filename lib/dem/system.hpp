// The DEM engine: frictional disks in a periodic deformable rectangular cell,
// linear spring-dashpot contacts with an incremental Coulomb tangential spring,
// Gear (3rd order) or velocity-Verlet integration, cell lists with a Verlet skin.
// Results are bit-identical for any number of OpenMP threads (see docs/dem.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "io/config.hpp"

namespace gran::dem {

enum class Integrator : std::uint32_t { gear = 0, verlet = 1 };

/// Number of OpenMP threads used by the engine (results do not depend on it); t >= 1.
void set_threads(int t);

/// Parse "gear" / "verlet"; throws UsageError.
Integrator integrator_from_name(const std::string& name);
const char* integrator_name(Integrator integrator);

/// Physical and numerical parameters (DESIGN section 3 units: sigma3 = D_min = rho = 1).
struct Params {
    double k_n = 1000;          ///< normal stiffness (force per length of overlap)
    double kt_ratio = 1;        ///< k_t / k_n
    double zeta = 0.7;          ///< normal viscous damping, fraction of critical
    double mu = 0;              ///< Coulomb friction coefficient
    double dt = 1e-3;           ///< time step
    double skin = 0.1;          ///< Verlet skin (length) of the neighbour list
    double max_overlap = 0.2;   ///< instability: overlap beyond this fraction of the smaller radius
    double max_ke = 0.01;       ///< instability: kinetic energy per grain beyond max_ke k_n d_min^2
    Integrator integrator = Integrator::gear;
    bool sort = true;           ///< spatially sort grains at each neighbour-list rebuild
};

/// Gear 3rd-order (4-value) predictor-corrector coefficients for second-order ODEs.
inline constexpr double gear_c0 = 1.0 / 6.0, gear_c1 = 5.0 / 6.0, gear_c2 = 1.0, gear_c3 = 1.0 / 3.0;

/// One edge of the cell and the law that drives it.
struct CellAxis {
    enum class Mode : std::uint32_t {
        fixed = 0,          ///< L constant
        strain_rate = 1,    ///< L = L_ref (1 - (e0 + (step - step0) de)), exactly, from the step counter
        stress_mass = 2,    ///< M L'' = L_other (sigma - target): a fictitious cell mass
        stress_rate = 3,    ///< L'/L = -gain clamp((target - sigma)/target, -1, 1): overdamped control
    };
    Mode mode = Mode::fixed;
    double L = 1;       ///< current length
    double L1 = 0;      ///< dL/dt
    double L2 = 0;      ///< d2L/dt2 (Gear; the last acceleration for Verlet)
    double L3 = 0;      ///< d3L/dt3 (Gear)
    double L_ref = 1;   ///< strain_rate: reference length (strain origin)
    double e0 = 0;      ///< strain_rate: strain at step0
    std::int64_t step0 = 0;
    double de = 0;      ///< strain_rate: strain per step (positive = shortening)
    double target = 1;  ///< stress modes: target stress (compression positive)
    double mass = 1;    ///< stress_mass: the cell mass M
    double gain = 0;    ///< stress_rate: maximum strain rate (1/time)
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

/// The whole simulation state, structure of arrays, in the engine's internal order
/// (grains are reordered spatially; id[] keeps the identity).
class System {
public:
    Params p;
    double xlo = 0, ylo = 0;     ///< fixed lower corner of the cell
    CellAxis cx, cy;
    Box reference;               ///< strain origin
    std::int64_t step = 0;
    double time = 0;

    // grains
    std::vector<std::int64_t> id;
    std::vector<std::int32_t> type, imx, imy;
    std::vector<double> a, inv_m, inv_I;          ///< radius, 1/mass, 1/moment of inertia
    std::vector<double> sx, sy;                   ///< reduced positions s = h^-1 (r - lo)
    std::vector<double> vx, vy, w;                ///< fluctuating velocity and spin
    std::vector<double> ax, ay, aw;               ///< accelerations (Gear: predicted/corrected; Verlet: last F/m)
    std::vector<double> jx, jy, jw;               ///< third derivatives (Gear only)
    std::vector<double> bsx, bsy;                 ///< reduced positions at the last neighbour-list build
    double build_Lx = 1, build_Ly = 1;

    // neighbour list: half list of pairs i < j sorted by i, with contact history
    std::vector<std::int32_t> pi, pj;
    std::vector<double> pft;                      ///< tangential spring force along t = (-n_y, n_x)

    Observables obs;
    std::int64_t rebuilds = 0;

    std::size_t size() const { return id.size(); }
    Box box() const { return {xlo, xlo + cx.L, ylo, ylo + cy.L}; }

    /// Initialise from a configuration: velocities (if any) taken as fluctuating velocities,
    /// no contact history. Builds the list and evaluates the forces once (no history increment).
    void load(const io::Configuration& c);
    /// The configuration at the current state, grains sorted by id, positions wrapped
    /// into the box (the state itself is not touched), velocities = fluctuation + affine part.
    io::Configuration configuration() const;

    /// Advance one time step. Throws Failure on instability (nothing is modified afterwards).
    void advance();
    /// Force evaluation without a tangential-history increment (after load or a
    /// parameter change); sets accelerations and observables.
    void initial_forces();
    /// Rebuild the neighbour list now (wrap, sort, search, carry history).
    void rebuild();
    /// After sx, sy or the cell lengths were changed from outside (a minimiser): rebuild the
    /// neighbour list if the Verlet-skin criterion asks for it, then initial_forces().
    void refresh_forces();

    /// Total momentum of the fluctuating velocities.
    void momentum(double& px, double& py) const;
    double mass_of(std::size_t i) const { return 1.0 / inv_m[i]; }

    /// Per-grain net force of the last evaluation (internal order).
    const std::vector<double>& force_x() const { return m_fx; }
    const std::vector<double>& force_y() const { return m_fy; }
    const std::vector<double>& torque() const { return m_tq; }
    /// Per-pair force on pi[k] from pj[k] of the last evaluation, and its contact flag.
    const std::vector<double>& pair_fx() const { return m_pfx; }
    const std::vector<double>& pair_fy() const { return m_pfy; }
    const std::vector<std::uint8_t>& pair_flag() const { return m_pflag; }

    /// Recompute derived per-pair index structures after pi/pj were set externally (checkpoint).
    void index_pairs();

private:
    /// stage 0: initial evaluation (no history increment, no integration);
    /// 1: Gear corrector, 2: Verlet second half kick, fused with the per-grain accumulation.
    void compute_forces(int stage);
    void check_rebuild(double max_disp2);
    void fail_instability(const std::string& what) const;

    std::vector<double> m_fx, m_fy, m_tq;       ///< net force and torque per grain
    std::vector<double> m_pfx, m_pfy;           ///< per-pair force on i
    std::vector<double> m_peta;                 ///< per-pair damping eta = 2 zeta sqrt(m_ij k_n)
    std::vector<double> m_mass, m_inertia;      ///< 1/inv_m, 1/inv_I (no divisions in the loops)
    std::vector<std::uint8_t> m_pflag;          ///< 1 contact, 2 sliding
    std::vector<std::int32_t> m_first;          ///< pairs with i as first: [m_first[i], m_first[i+1])
    std::vector<std::int32_t> m_second_begin;   ///< CSR of pairs with i as second
    std::vector<std::int32_t> m_second;
    double m_amax = 0, m_amin = 0;
    std::vector<double> m_block;                ///< per-block partial sums (fixed block size)
};

} // namespace gran::dem
