// The contact law of DESIGN section 3 for two disks: pair geometry, the relative
// velocity at the contact point (affine part of the cell included) and the linear
// spring-dashpot normal force with an incremental tangential spring capped by Coulomb.
// Plain inline functions of doubles, branch-free (selects only), so that the pair
// loop that calls them vectorises; the operation order is part of the engine's
// bit-identity (docs/dem.md), so keep it when editing.
#pragma once
#include <cmath>

namespace gran::dem {

/// Parameters of the law: k_n (force per overlap), k_t (tangential stiffness), mu.
struct LawParams {
    double k_n = 1000, k_t = 1000, mu = 0;
};

/// Geometry of a pair from the branch vector l = r_j - r_i (minimum image) and
/// R = a_i + a_j: c = 1 when touching (|l| < R) else 0, the unit normal n = l / |l| from i
/// to j (also when apart, where it multiplies zero forces) and the overlap delta = R - |l|
/// (0 when apart).
struct PairGeometry {
    double c, nx, ny, delta;
};

inline PairGeometry pair_geometry(double dx, double dy, double R)
{
    const double r2 = dx * dx + dy * dy;
    const double c = r2 < R * R ? 1.0 : 0.0;
    // No select on the argument: GCC turned sqrt(c ? r2 : b) into two square roots and two
    // divisions per vector, blended afterwards. Apart, r >= R > 0 is finite and not 0, and
    // only sets the length of an n that multiplies zero forces (whose signs are those of dx
    // and dy, as before); coincident centres give r = 0 and a normal that is not finite.
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    return {c, dx * inv_r, dy * inv_r, c > 0 ? R - r : 0.0};
}

/// Relative velocity of j with respect to i at the contact point, in the contact frame:
///   v_rel = (v~_j - v~_i) + h' h^-1 l          (fluctuations plus the affine field; the same
///                                                for every periodic image of j)
///   v_n = v_rel . n   (> 0 separating),   v_t = v_rel . t - (a_i w_i + a_j w_j),   t = (-n_y, n_x).
/// dvx, dvy = v~_j - v~_i; ex, ey = the cell's rates L_x'/L_x, L_y'/L_y.
struct RelativeVelocity {
    double v_n, v_t;
};

inline RelativeVelocity relative_velocity(double dvx, double dvy, double ex, double ey, double dx, double dy,
                                          double nx, double ny, double a_i, double w_i, double a_j, double w_j)
{
    const double vrx = dvx + ex * dx;
    const double vry = dvy + ey * dy;
    return {vrx * nx + vry * ny, -vrx * ny + vry * nx - (a_i * w_i + a_j * w_j)};
}

/// The normal and tangential forces (on j, along n and t) of a contact, DESIGN section 3:
///   f_n = max(0, k_n delta - eta v_n)                         never attractive
///   f_t = clamp(f_t_old + k_t v_t dt, -mu f_n, mu f_n)        incremental spring, Coulomb slip
/// with eta = 2 zeta sqrt(m_ij k_n) given per pair (or eta = m_ij gamma_n in the fixed-rate
/// variant of docs/dem.md, damping_eta_rate). When the pair is apart (c = 0) both
/// forces are 0: the history is reset. dt = 0 evaluates without a history increment.
/// sliding = 1 when the Coulomb cap was applied (|f_t| = mu f_n), else 0.
struct ContactForce {
    double f_n, f_t, sliding;
};

inline ContactForce hooke_coulomb(const LawParams& p, double c, double delta, double v_n, double v_t,
                                  double ft_old, double eta, double dt)
{
    const double fn0 = p.k_n * delta - eta * v_n;
    const double f_n = (c > 0 && fn0 > 0) ? fn0 : 0.0;
    const double ft0 = c > 0 ? ft_old + p.k_t * v_t * dt : 0.0;
    const double f_max = p.mu * f_n;
    const double sl = std::abs(ft0) > f_max ? 1.0 : 0.0;
    const double f_t = sl > 0 ? std::copysign(f_max, ft0) : ft0;
    return {f_n, f_t, sl};
}

/// Damping coefficient of a pair, eta = 2 zeta sqrt(m_ij k_n), m_ij = 1 / (1/m_i + 1/m_j),
/// written as eta0 sqrt(m_ij) with eta0 = 2 zeta sqrt(k_n) (the engine's precomputed form).
inline double damping_eta(double eta0, double inv_m_i, double inv_m_j)
{
    return eta0 * std::sqrt(1.0 / (inv_m_i + inv_m_j));
}

/// The fixed-rate variant (docs/dem.md; LAMMPS's gran/hooke): eta = m_ij gamma_n, so that the
/// relative motion m_ij delta'' = -k_n delta - eta delta' is damped at the rate gamma_n
/// for every pair, whatever its masses.
inline double damping_eta_rate(double gamma_n, double inv_m_i, double inv_m_j)
{
    return gamma_n / (inv_m_i + inv_m_j);
}

/// The damping rate eta / m_ij of a pair under the per-pair law: 2 zeta sqrt(k_n / m_ij).
inline double damping_rate_per_pair(double zeta, double k_n, double inv_m_i, double inv_m_j)
{
    return 2 * zeta * std::sqrt(k_n * (inv_m_i + inv_m_j));
}

} // namespace gran::dem
