// Time integrators of the DEM engine: third-order Gear predictor-corrector and
// velocity Verlet. Each owns the derivatives it carries beyond position and velocity
// (Gear: a, j; Verlet: the last a = F/m) and exposes the same small interface:
//   coefficients(dt)           the constants of one step
//   predict(g, i, k)           before the force evaluation (Gear predictor; Verlet half kick + drift)
//   correct(g, i, ax, ay, aw)  with the new accelerations F/m (Gear corrector; Verlet half kick)
//   the same for a run of m grains i0.. in structure-of-arrays form (MotionArrays), the
//   form the driver uses: plain loops over arrays, which the compiler vectorises
//   predict_cell / correct_cell the same for a cell edge driven by a cell mass
// The driver (System) owns the grains' positions and velocities in its own layout and
// calls these inline per grain; the per-grain functions are header-inline for that.
// The operation order of every update is part of the engine's bit-identity.
#pragma once
#include <cstdint>
#include <vector>

namespace gran::dem {

enum class Integrator : std::uint32_t { gear = 0, verlet = 1 };

/// Gear 3rd-order (4-value) predictor-corrector coefficients for second-order ODEs.
inline constexpr double gear_c0 = 1.0 / 6.0, gear_c1 = 5.0 / 6.0, gear_c2 = 1.0, gear_c3 = 1.0 / 3.0;

/// Position and velocity of one degree of freedom set: reduced position s = h^-1 (r - lo),
/// fluctuating velocity and spin. The driver's per-grain record derives from it.
struct Motion {
    double sx, sy; ///< reduced position
    double vx, vy; ///< fluctuating velocity (about the affine field)
    double w;      ///< spin
};

/// Motion of m consecutive grains as arrays (grain i0 + l is element l).
struct MotionArrays {
    double *sx, *sy, *vx, *vy, *w;
};

/// One grain's Motion seen as a run of length 1.
inline MotionArrays arrays_of(Motion& g) { return {&g.sx, &g.sy, &g.vx, &g.vy, &g.w}; }

/// Constants of one step (the cell's inverse edges at the new time map displacements to s).
struct StepConstants {
    double dt, dt2h, dt3s; ///< dt, dt^2/2, dt^3/6
    double hdt;            ///< dt/2 (Verlet)
    double cr, cv, cj;     ///< Gear corrector: c0 dt^2/2, c1 dt/2, c3 3/dt
    double ilx, ily;       ///< 1/L_x, 1/L_y
};

inline StepConstants step_constants(double dt, double Lx, double Ly)
{
    StepConstants k;
    k.dt = dt;
    k.dt2h = 0.5 * dt * dt;
    k.dt3s = dt * dt * dt / 6.0;
    k.hdt = 0.5 * dt;
    k.cr = gear_c0 * k.dt2h;
    k.cv = gear_c1 * 0.5 * dt;
    k.cj = gear_c3 * 3.0 / dt;
    k.ilx = 1.0 / Lx;
    k.ily = 1.0 / Ly;
    return k;
}

/// Per-grain derivatives in the checkpoint's layout (a = d2 s/dt2 in real units, j = da/dt).
struct Derivatives {
    std::vector<double> ax, ay, aw, jx, jy, jw;
};

/// A cell edge L with its derivatives L1 = L', L2 = L'', L3 = L''' (the integrators' view of CellAxis).
struct EdgeState {
    double& L;
    double& L1;
    double& L2;
    double& L3;
};

/// The Gear corrector on arrays (see GearPC3). A free function of restrict pointers and
/// plain constants: GCC 12 does not vectorise this loop (its 14 arrays) written as a member.
inline void gear_correct(double* __restrict sx, double* __restrict sy, double* __restrict vx, double* __restrict vy,
                         double* __restrict w, double* __restrict ax, double* __restrict ay, double* __restrict aw,
                         double* __restrict jx, double* __restrict jy, double* __restrict jw,
                         const double* __restrict gx, const double* __restrict gy, const double* __restrict gw, int m,
                         double dt, double cr, double cv, double cj, double ilx, double ily)
{
    for (int l = 0; l < m; ++l) {
        // Delta a = F/m - a_pred with the predicted a_pred = a + j dt
        const double dx = gx[l] - (ax[l] + jx[l] * dt), dy = gy[l] - (ay[l] + jy[l] * dt),
                     dw = gw[l] - (aw[l] + jw[l] * dt);
        sx[l] += cr * dx * ilx;
        sy[l] += cr * dy * ily;
        vx[l] += cv * dx;
        vy[l] += cv * dy;
        w[l] += cv * dw;
        jx[l] += cj * dx;
        jy[l] += cj * dy;
        jw[l] += cj * dw;
        ax[l] = gx[l];
        ay[l] = gy[l];
        aw[l] = gw[l];
    }
}

/// Third-order Gear predictor-corrector (4 values r, v, a, j):
///   predictor  r += v dt + a dt^2/2 + j dt^3/6,  v += a dt + j dt^2/2,  a_pred = a + j dt
///              (a_pred is formed by the corrector, so the predictor writes no derivative)
///   corrector  with Delta a = F/m - a_pred:  r += c0 (dt^2/2) Delta a,  v += c1 (dt/2) Delta a,
///              a = F/m (c2 = 1),  j += c3 (3/dt) Delta a;   (c0, c1, c2, c3) = (1/6, 5/6, 1, 1/3).
/// Spins likewise (no angle is kept).
class GearPC3 {
public:
    static constexpr Integrator kind = Integrator::gear;

    void resize(std::size_t n);
    /// Start from accelerations F/m with zero third derivatives (or take a saved state).
    void start(std::size_t i, double ax, double ay, double aw)
    {
        m_ax[i] = ax; m_ay[i] = ay; m_aw[i] = aw;
        m_jx[i] = m_jy[i] = m_jw[i] = 0;
    }
    void restore(Derivatives&& d);
    Derivatives save() const;
    /// Reorder with the grains: new index k takes old order[k].
    void permute(const std::vector<std::int32_t>& order);

    void predict(Motion& g, std::size_t i, const StepConstants& k) { predict(arrays_of(g), i, 1, k); }
    void predict(MotionArrays g, std::size_t i0, int m, const StepConstants& k)
    {
        double *__restrict sx = g.sx, *__restrict sy = g.sy, *__restrict vx = g.vx, *__restrict vy = g.vy,
                           *__restrict w = g.w;
        const double *__restrict ax = &m_ax[i0], *__restrict ay = &m_ay[i0], *__restrict aw = &m_aw[i0];
        const double *__restrict jx = &m_jx[i0], *__restrict jy = &m_jy[i0], *__restrict jw = &m_jw[i0];
        for (int l = 0; l < m; ++l) {
            sx[l] += (vx[l] * k.dt + ax[l] * k.dt2h + jx[l] * k.dt3s) * k.ilx;
            sy[l] += (vy[l] * k.dt + ay[l] * k.dt2h + jy[l] * k.dt3s) * k.ily;
            vx[l] += ax[l] * k.dt + jx[l] * k.dt2h;
            vy[l] += ay[l] * k.dt + jy[l] * k.dt2h;
            w[l] += aw[l] * k.dt + jw[l] * k.dt2h;
        }
        // a += j dt is left to correct(): not storing it saves a write of three arrays per step
    }
    /// gx, gy, gw: the new accelerations F/m and torque/I.
    void correct(Motion& g, std::size_t i, double gx, double gy, double gw, const StepConstants& k)
    {
        correct(arrays_of(g), i, 1, &gx, &gy, &gw, k);
    }
    void correct(MotionArrays g, std::size_t i0, int m, const double* gx, const double* gy, const double* gw,
                 const StepConstants& k)
    {
        gear_correct(g.sx, g.sy, g.vx, g.vy, g.w, &m_ax[i0], &m_ay[i0], &m_aw[i0], &m_jx[i0], &m_jy[i0], &m_jw[i0], gx,
                     gy, gw, m, k.dt, k.cr, k.cv, k.cj, k.ilx, k.ily);
    }
    static void predict_edge(EdgeState c, const StepConstants& k)
    {
        c.L += c.L1 * k.dt + c.L2 * k.dt2h + c.L3 * k.dt3s;
        c.L1 += c.L2 * k.dt + c.L3 * k.dt2h;
        c.L2 += c.L3 * k.dt;
    }
    static void correct_edge(EdgeState c, double acc, const StepConstants& k)
    {
        const double d = acc - c.L2;
        c.L += k.cr * d;
        c.L1 += k.cv * d;
        c.L2 = acc;
        c.L3 += k.cj * d;
    }

private:
    std::vector<double> m_ax, m_ay, m_aw, m_jx, m_jy, m_jw;
};

/// Velocity Verlet: v += a dt/2; r += v dt; (forces, with the half-step velocities in the
/// damping); a = F/m; v += a dt/2. Spins likewise.
class VelocityVerlet {
public:
    static constexpr Integrator kind = Integrator::verlet;

    void resize(std::size_t n);
    void start(std::size_t i, double ax, double ay, double aw)
    {
        m_ax[i] = ax; m_ay[i] = ay; m_aw[i] = aw;
    }
    /// Takes a, ignores j (zero for a Verlet run).
    void restore(Derivatives&& d);
    /// a, and j = 0.
    Derivatives save() const;
    void permute(const std::vector<std::int32_t>& order);

    void predict(Motion& g, std::size_t i, const StepConstants& k) { predict(arrays_of(g), i, 1, k); }
    void predict(MotionArrays g, std::size_t i0, int m, const StepConstants& k)
    {
        double *__restrict sx = g.sx, *__restrict sy = g.sy, *__restrict vx = g.vx, *__restrict vy = g.vy,
                           *__restrict w = g.w;
        const double *__restrict ax = &m_ax[i0], *__restrict ay = &m_ay[i0], *__restrict aw = &m_aw[i0];
        for (int l = 0; l < m; ++l) {
            vx[l] += k.hdt * ax[l];
            vy[l] += k.hdt * ay[l];
            w[l] += k.hdt * aw[l];
            sx[l] += k.dt * vx[l] * k.ilx;
            sy[l] += k.dt * vy[l] * k.ily;
        }
    }
    void correct(Motion& g, std::size_t i, double gx, double gy, double gw, const StepConstants& k)
    {
        correct(arrays_of(g), i, 1, &gx, &gy, &gw, k);
    }
    void correct(MotionArrays g, std::size_t i0, int m, const double* gx_, const double* gy_, const double* gw_,
                 const StepConstants& k)
    {
        double *__restrict vx = g.vx, *__restrict vy = g.vy, *__restrict w = g.w;
        double *__restrict ax = &m_ax[i0], *__restrict ay = &m_ay[i0], *__restrict aw = &m_aw[i0];
        const double *__restrict gx = gx_, *__restrict gy = gy_, *__restrict gw = gw_;
        for (int l = 0; l < m; ++l) {
            vx[l] += k.hdt * gx[l];
            vy[l] += k.hdt * gy[l];
            w[l] += k.hdt * gw[l];
            ax[l] = gx[l];
            ay[l] = gy[l];
            aw[l] = gw[l];
        }
    }
    static void predict_edge(EdgeState c, const StepConstants& k)
    {
        c.L1 += k.hdt * c.L2;
        c.L += k.dt * c.L1;
    }
    static void correct_edge(EdgeState c, double acc, const StepConstants& k)
    {
        c.L2 = acc;
        c.L1 += k.hdt * acc;
    }

private:
    std::vector<double> m_ax, m_ay, m_aw;
};

} // namespace gran::dem
