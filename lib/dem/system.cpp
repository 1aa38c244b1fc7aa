#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "dem/layout.hpp"

namespace gran::dem {

namespace {

using namespace layout;

// Fixed block sizes for reductions: partial sums over blocks of pairs or grains
// are combined serially in block order, so the result does not depend on the
// number of threads.
constexpr std::size_t pair_block = 2048;
constexpr std::size_t grain_block = 1024;
constexpr int nvals = 10;
static_assert(grain_block % chunk == 0, "grain blocks hold whole chunks");

template <class T> void permute(std::vector<T>& v, const std::vector<std::int32_t>& order, std::vector<T>& tmp)
{
    if (v.empty()) return;
    tmp.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
    v.swap(tmp);
}

std::string number(double v)
{
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

} // namespace

Integrator integrator_from_name(const std::string& name)
{
    if (name == "gear") return Integrator::gear;
    if (name == "verlet") return Integrator::verlet;
    throw UsageError("--integrator must be 'gear' or 'verlet' (got '" + name + "')");
}

const char* integrator_name(Integrator integrator)
{
    return integrator == Integrator::gear ? "gear" : "verlet";
}

Damping damping_from_name(const std::string& name)
{
    if (name == "per-pair") return Damping::per_pair;
    if (name == "rate") return Damping::rate;
    throw UsageError("--damping-mode must be 'per-pair' or 'rate' (got '" + name + "')");
}

const char* damping_name(Damping damping)
{
    return damping == Damping::rate ? "rate" : "per-pair";
}

int System::threads_last_step() const { return size() >= parallel_min_grains ? m_nt : 1; }

void System::set_inverse_mass(std::size_t i, double inv_m, double inv_I)
{
    settled("set_inverse_mass()");
    m_g[i].inv_m = inv_m;
    m_g[i].inv_I = inv_I;
    m_mass[i] = 1.0 / inv_m;
    m_inertia[i] = 1.0 / inv_I;
    m_damping_stale = true; // the pair damping depends on the masses (refreshed once, at the next evaluation)
}

void System::throw_ahead(const char* what) const
{
    throw std::logic_error(std::string("System::") + what +
                           ": the grains hold the next step's prediction (advance() was told they are not read)");
}

void System::fail_instability(const std::string& what) const
{
    throw Failure("instability at step " + std::to_string(step + 1) + ": " + what +
                  " (time step too large? try a smaller --dt-factor)");
}

// ------------------------------------------------------------------ neighbour list

void System::rebuild()
{
    settled("rebuild()");
    rebuild_at(cx.L, cy.L);
}

void System::rebuild_at(double Lx, double Ly)
{
    const std::size_t n = size();
    // Wrap reduced positions into [0, 1), counting images.
    for (std::size_t i = 0; i < n; ++i) {
        Grain& g = m_g[i];
        double f = std::floor(g.sx);
        if (f != 0) { g.sx -= f; m_imx[i] += static_cast<std::int32_t>(f); }
        if (g.sx >= 1) { g.sx -= 1; m_imx[i] += 1; }
        f = std::floor(g.sy);
        if (f != 0) { g.sy -= f; m_imy[i] += static_cast<std::int32_t>(f); }
        if (g.sy >= 1) { g.sy -= 1; m_imy[i] += 1; }
    }
    m_list.rebuild(m_g, Lx, Ly, m_p.skin, m_p.sort, m_nt, [&](const std::vector<std::int32_t>& order) {
        std::vector<std::int64_t> tl;
        std::vector<std::int32_t> ti;
        std::vector<Grain> tg;
        permute(m_id, order, tl);
        for (auto* v : {&m_type, &m_imx, &m_imy}) permute(*v, order, ti);
        permute(m_g, order, tg);
        std::visit([&](auto& integ) { integ.permute(order); }, m_integ);
    });
    pairs_changed();
}

void System::pairs_changed()
{
    const std::size_t n = size(), np = m_list.size();
    m_amin = n ? m_g[0].a : 0;
    for (const Grain& g : m_g) m_amin = std::min(m_amin, g.a);
    m_incx.assign(m_list.slots(), 0);
    m_incy.assign(m_list.slots(), 0);
    m_inct.assign(m_list.slots(), 0);
    m_pflag.assign(np, 0);
    m_mass.resize(n);
    m_inertia.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m_mass[i] = 1.0 / m_g[i].inv_m;
        m_inertia[i] = 1.0 / m_g[i].inv_I;
    }
    refresh_damping();
    m_fx.resize(n);
    m_fy.resize(n);
    m_tq.resize(n);
}

void System::refresh_damping()
{
    const std::size_t np = m_list.size();
    const std::int32_t *PI = m_list.first().data(), *PJ = m_list.second().data();
    m_peta.resize(np);
    if (m_p.damping == Damping::rate) {
        for (std::size_t k = 0; k < np; ++k) m_peta[k] = damping_eta_rate(m_p.gamma_n, m_g[PI[k]].inv_m, m_g[PJ[k]].inv_m);
    } else {
        const double eta0 = 2 * m_p.zeta * std::sqrt(m_p.k_n);
        for (std::size_t k = 0; k < np; ++k) m_peta[k] = damping_eta(eta0, m_g[PI[k]].inv_m, m_g[PJ[k]].inv_m);
    }
    m_damping_stale = false;
}

void System::refresh_net_forces() const
{
    settled("force_x()");
    if (!m_net_stale) return;
    // The sums of the per-grain pass, in its order: the same bits.
    const std::size_t n = size();
    for (std::size_t g = 0; g * inc_lanes < n; ++g) {
        double fx[inc_lanes], fy[inc_lanes], t[inc_lanes];
        sum_group(m_list.groups().data(), g, m_incx.data(), m_incy.data(), m_inct.data(), fx, fy, t);
        for (std::size_t l = 0; l < inc_lanes && g * inc_lanes + l < n; ++l) {
            const std::size_t i = g * inc_lanes + l;
            m_fx[i] = fx[l];
            m_fy[i] = fy[l];
            m_tq[i] = m_g[i].a * t[l];
        }
    }
    m_net_stale = false;
}

std::vector<double> System::pair_fx() const
{
    settled("pair_fx()");
    std::vector<double> f(m_list.size());
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = m_incx[m_list.slot_i()[k]];
    return f;
}

std::vector<double> System::pair_fy() const
{
    settled("pair_fy()");
    std::vector<double> f(m_list.size());
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = m_incy[m_list.slot_i()[k]];
    return f;
}

double System::mean_pair_damping_rate() const
{
    settled("mean_pair_damping_rate()");
    // A serial sum in pair order: the same value for any thread count.
    double sum = 0;
    std::size_t count = 0;
    const std::int32_t *PI = m_list.first().data(), *PJ = m_list.second().data();
    for (std::size_t k = 0; k < m_list.size(); ++k) {
        if (m_pflag[k] == 0) continue;
        sum += damping_rate_per_pair(m_p.zeta, m_p.k_n, m_g[PI[k]].inv_m, m_g[PJ[k]].inv_m);
        ++count;
    }
    return count ? sum / static_cast<double>(count) : std::nan("");
}

bool System::check_rebuild(double max_disp2, double Lx, double Ly)
{
    if (!m_list.stale(max_disp2, Lx, Ly, m_p.skin)) return false;
    rebuild_at(Lx, Ly);
    return true;
}

void System::refresh_forces()
{
    settled("refresh_forces()");
    // The largest displacement since the build (a max: the same for any thread count).
    const double Lx = cx.L, Ly = cy.L;
    double max_disp2 = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        const double ux = (m_g[i].sx - m_list.build_x()[i]) * Lx, uy = (m_g[i].sy - m_list.build_y()[i]) * Ly;
        max_disp2 = std::max(max_disp2, ux * ux + uy * uy);
    }
    check_rebuild(max_disp2, Lx, Ly);
    initial_forces();
}

// ------------------------------------------------------------------ forces

/// What a time step adds to the force evaluation (see System::compute_forces).
template <class Integ> struct TimeStep {
    Integ& integ;
    StepConstants k;                   ///< this step's constants (the corrector's)
    const StepObserver& grains_read_after;
    bool ahead = false;                ///< decided between the loops: the grain pass also predicts
    CellAxis next_x{}, next_y{};       ///< the next step's predicted cell (when ahead)
    StepConstants k_next{};            ///< the next step's constants (when ahead)
    double max_disp2 = 0;              ///< after the next prediction (when ahead)
};

template <class Step> void System::compute_forces(Step* ts)
{
    constexpr bool stepping = !std::is_same_v<Step, std::nullptr_t>;
    const std::size_t n = size(), np = m_list.size();
    if (m_damping_stale) refresh_damping();
    const double Lx = cx.L, Ly = cy.L, area = Lx * Ly;
    // Affine rate h' h^-1 of the cell: enters every relative velocity, across the boundary or not.
    const double ex = cx.L1 / Lx, ey = cy.L1 / Ly;
    const double k_n = m_p.k_n, k_t = m_p.k_n * m_p.kt_ratio, mu = m_p.mu;
    const double dt = stepping ? m_p.dt : 0.0;
    const double lim = m_p.max_overlap;
    const std::size_t nbp = (np + pair_block - 1) / pair_block, nbg = (n + grain_block - 1) / grain_block;
    m_block.assign((nbp + nbg) * nvals, 0.0);
    double* bp = m_block.data();
    double* bg = m_block.data() + nbp * nvals;
    const std::int32_t* PI = m_list.first().data();
    const std::int32_t* PJ = m_list.second().data();
    double* FT = m_list.springs().data();
    const std::int32_t* SI = m_list.slot_i().data();
    const std::int32_t* SJ = m_list.slot_j().data();
    double *IX = m_incx.data(), *IY = m_incy.data(), *IT = m_inct.data();
    std::uint8_t* FLAG = m_pflag.data();
    Grain* G = m_g.data();
    const double* ETA = m_peta.data();
    const double *MM = m_mass.data(), *MI = m_inertia.data();
    double* KIN = m_kin.data();
    const double *BX = m_list.build_x().data(), *BY = m_list.build_y().data();
    Observables o;
    double bad_pair = -1, bad_ratio = 0;

#pragma omp parallel num_threads(m_nt) if (n >= parallel_min_grains)
    {
        // Built inside the region: a struct shared from outside is read through a pointer
        // the vectoriser cannot prove loop-invariant, and the pair loop would stay scalar.
        const LawParams law{k_n, k_t, mu};
#pragma omp for schedule(static)
        for (long b = 0; b < static_cast<long>(nbp); ++b) {
            const std::size_t k0 = b * pair_block, k1 = std::min(np, k0 + pair_block);
            // Groups of `lanes` pairs: their grain data is gathered into short arrays (whole records
            // transposed in registers with AVX-512, built in registers from scalar loads with AVX,
            // else scalar loads; hardware gathers are slow), then a branch-free body runs as
            // vectors. Each lane keeps its own partial sums, so the order of every addition is
            // fixed by the source: the same result for any vector width and any thread count.
            alignas(64) double acc_xx[lanes] = {}, acc_yy[lanes] = {}, acc_xy[lanes] = {}, acc_el[lanes] = {},
                               acc_fn[lanes] = {}, acc_nc[lanes] = {}, acc_ns[lanes] = {}, acc_ov[lanes] = {};
            for (std::size_t g = k0; g < k1; g += lanes) {
                const int m = static_cast<int>(std::min<std::size_t>(lanes, k1 - g));
                PairLanes L;
                gather_pairs(G, PI + g, PJ + g, FT + g, ETA + g, m, L);
                alignas(64) double oft[lanes], ofx[lanes], ofy[lanes], ofl[lanes];
                for (int l = 0; l < lanes; ++l) {
                    const double sdx = L.dx[l], sdy = L.dy[l];
                    // minimum image of the reduced separation, then l = h (s_j - s_i)
                    const double dx = (sdx > 0.5 ? sdx - 1.0 : (sdx < -0.5 ? sdx + 1.0 : sdx)) * Lx;
                    const double dy = (sdy > 0.5 ? sdy - 1.0 : (sdy < -0.5 ? sdy + 1.0 : sdy)) * Ly;
                    const PairGeometry q = pair_geometry(dx, dy, L.ai[l] + L.aj[l]);
                    const RelativeVelocity v =
                        relative_velocity(L.dvx[l], L.dvy[l], ex, ey, dx, dy, q.nx, q.ny, L.ai[l], L.wi[l], L.aj[l], L.wj[l]);
                    const ContactForce f = hooke_coulomb(law, q.c, q.delta, v.v_n, v.v_t, L.ft[l], L.eta[l], dt);
                    oft[l] = f.f_t;
                    ofl[l] = q.c + 2 * f.sliding;
                    // Force on i: -f_n n + f_t t; on j the opposite.
                    const double Fx = -f.f_n * q.nx - f.f_t * q.ny;
                    const double Fy = -f.f_n * q.ny + f.f_t * q.nx;
                    ofx[l] = Fx;
                    ofy[l] = Fy;
                    // sigma_ab = (1/A) sum f_a l_b with f the force on j and l = r_j - r_i.
                    acc_xx[l] -= Fx * dx;
                    acc_yy[l] -= Fy * dy;
                    acc_xy[l] -= 0.5 * (Fx * dy + Fy * dx);
                    acc_el[l] += 0.5 * law.k_n * q.delta * q.delta;
                    acc_fn[l] += f.f_n;
                    acc_nc[l] += q.c;
                    acc_ns[l] += f.sliding;
                    // overlap beyond lim of the smaller radius, without a division (the rare
                    // path below measures the ratio)
                    const double ov = q.delta - lim * (L.ai[l] < L.aj[l] ? L.ai[l] : L.aj[l]);
                    acc_ov[l] = acc_ov[l] > ov ? acc_ov[l] : ov;
                }
                // The contiguous stores as vectors, then the scattered slot stores (the forces on j
                // negated as vectors first).
                alignas(64) double nfx[lanes], nfy[lanes];
                for (int l = 0; l < lanes; ++l) nfx[l] = -ofx[l], nfy[l] = -ofy[l];
                if (m == lanes) {
                    std::memcpy(FT + g, oft, sizeof oft);
                    store_flags(ofl, FLAG + g);
                } else {
                    for (int l = 0; l < m; ++l) FT[g + l] = oft[l], FLAG[g + l] = static_cast<std::uint8_t>(ofl[l]);
                }
                for (int l = 0; l < m; ++l) {
                    const std::size_t k = g + l;
                    const std::int32_t si = SI[k], sj = SJ[k];
                    IX[si] = ofx[l];
                    IY[si] = ofy[l];
                    IT[si] = oft[l];
                    IX[sj] = nfx[l];
                    IY[sj] = nfy[l];
                    IT[sj] = oft[l];
                }
            }
            double sxx = 0, syy = 0, sxy = 0, el = 0, sfn = 0, bad = -1, ovmax = 0, block_bad_ratio = 0;
            double nc = 0, ns = 0;
            for (int l = 0; l < lanes; ++l) {
                sxx += acc_xx[l]; syy += acc_yy[l]; sxy += acc_xy[l]; el += acc_el[l]; sfn += acc_fn[l];
                nc += acc_nc[l]; ns += acc_ns[l];
                ovmax = std::max(ovmax, acc_ov[l]);
            }
            if (!(ovmax <= 0)) // rare: find the first offending pair of the block
                for (std::size_t k = k0; k < k1 && bad < 0; ++k) {
                    const Grain& gi = G[PI[k]];
                    const Grain& gj = G[PJ[k]];
                    const double dx = wrap_half(gj.sx - gi.sx) * Lx, dy = wrap_half(gj.sy - gi.sy) * Ly;
                    const double d = gi.a + gj.a - std::sqrt(dx * dx + dy * dy);
                    if (!(d <= lim * std::min(gi.a, gj.a))) {
                        bad = static_cast<double>(k);
                        block_bad_ratio = d / std::min(gi.a, gj.a);
                    }
                }
            double* out = bp + b * nvals;
            out[0] = sxx; out[1] = syy; out[2] = sxy; out[3] = el; out[4] = sfn;
            out[5] = nc; out[6] = ns; out[7] = bad; out[8] = block_bad_ratio;
        }
#pragma omp single
        {
            // The pair blocks' sums in block order; with a time step, the stress (the kinetic
            // part from the predicted velocities, summed by the pass that predicted them), the
            // cell's correction, and whether this pass may predict the next step.
            for (std::size_t b = 0; b < nbp; ++b) {
                const double* v = bp + b * nvals;
                o.sxx_c += v[0]; o.syy_c += v[1]; o.sxy_c += v[2]; o.elastic += v[3]; o.sum_fn += v[4];
                o.contacts += static_cast<std::int64_t>(v[5]);
                o.sliding += static_cast<std::int64_t>(v[6]);
                if (v[7] >= 0 && bad_pair < 0) {
                    bad_pair = v[7];
                    bad_ratio = v[8];
                }
            }
            o.sxx_c /= area;
            o.syy_c /= area;
            o.sxy_c /= area;
            if constexpr (stepping) {
                double kxx = 0, kyy = 0, kxy = 0;
                for (std::size_t b = 0; b < nbg; ++b) kxx += KIN[3 * b], kyy += KIN[3 * b + 1], kxy += KIN[3 * b + 2];
                o.sxx = o.sxx_c + kxx / area;
                o.syy = o.syy_c + kyy / area;
                o.sxy = o.sxy_c + kxy / area;
                using Integ = std::decay_t<decltype(ts->integ)>;
                // Both axes use the stresses of this evaluation; the y edge is corrected with the
                // x edge's predicted length (the predicted state is where the stress was measured).
                cell::correct<Integ>(cx, cy, o.sxx, ts->k);
                cell::correct<Integ>(cy, cx, o.syy, ts->k);
                ts->ahead = ts->grains_read_after && !ts->grains_read_after(*this) && bad_pair < 0;
                if (ts->ahead) {
                    ts->next_x = cx;
                    ts->next_y = cy;
                    cell::predict<Integ>(ts->next_x, o.sxx, step + 2, ts->k);
                    cell::predict<Integ>(ts->next_y, o.syy, step + 2, ts->k);
                    ts->k_next = ts->k;
                    ts->k_next.ilx = 1.0 / ts->next_x.L;
                    ts->k_next.ily = 1.0 / ts->next_y.L;
                }
            }
        }
        // Per grain, in a fixed order: its incidences (pairs where it is first, then second).
        // A chunk of grains at a time: the incidence sums (of varying length, scalar), then
        // the corrector, the kinetic terms and (ahead) the next predictor on the chunk's
        // arrays (vectorised), then the block's sums, serially in grain order.
        const std::int32_t* INC = m_list.groups().data();
        double *FX = m_fx.data(), *FY = m_fy.data(), *TQ = m_tq.data();
#pragma omp for schedule(static)
        for (long b = 0; b < static_cast<long>(nbg); ++b) {
            const std::size_t i0 = b * grain_block, i1 = std::min(n, i0 + grain_block);
            double unb = 0, bad = -1, ke = 0, disp2 = 0;
            bool with_kinetic = true;
            if constexpr (stepping) with_kinetic = ts->ahead;
            double kin[3] = {0, 0, 0};
            for (std::size_t c0 = i0; c0 < i1; c0 += chunk) {
                const int m = static_cast<int>(std::min<std::size_t>(chunk, i1 - c0));
                alignas(64) double fx[chunk], fy[chunk], t[chunk];
                for (int q = 0; q < m; q += inc_lanes)
                    sum_group(INC, (c0 + q) / inc_lanes, IX, IY, IT, fx + q, fy + q, t + q);
                GrainChunk c;
                load_chunk(G + c0, m, c);
                KineticTerms kt; // of the predicted velocities (ahead), or of the present ones (no step)
                alignas(64) double t_unb[chunk], t_ke[chunk], tq[chunk];
                alignas(64) double gx[chunk], gy[chunk], gw[chunk];
                const double *mass = MM + c0, *inertia = MI + c0;
                for (int l = 0; l < m; ++l) {
                    t_unb[l] = std::sqrt(fx[l] * fx[l] + fy[l] * fy[l]);
                    tq[l] = c.f[f_a][l] * t[l]; // torque of f_t t at lever arm a_i (same sign on both grains)
                    gx[l] = fx[l] * c.f[f_inv_m][l];
                    gy[l] = fy[l] * c.f[f_inv_m][l];
                    gw[l] = tq[l] * c.f[f_inv_I][l];
                }
                if constexpr (stepping) {
                    // The integrator's correction, fused here to stream through the grains once.
                    ts->integ.correct(motion_of(c), c0, m, gx, gy, gw, ts->k);
                    for (int l = 0; l < m; ++l) {
                        const double vx = c.f[f_vx][l], vy = c.f[f_vy][l], w = c.f[f_w][l];
                        t_ke[l] = 0.5 * ((vx * vx + vy * vy) * mass[l] + w * w * inertia[l]);
                    }
                    if (ts->ahead) {
                        ts->integ.predict(motion_of(c), c0, m, ts->k_next);
                        disp2 = std::max(disp2, max_displacement2(c, BX + c0, BY + c0, m, ts->next_x.L, ts->next_y.L));
                        kinetic_terms(c, mass, m, kt);
                    }
                    store_chunk(G + c0, m, c);
                } else {
                    kinetic_terms(c, mass, m, kt);
                    for (int l = 0; l < m; ++l) {
                        FX[c0 + l] = fx[l]; // a time step leaves them in the incidence slots (force_x() sums them)
                        FY[c0 + l] = fy[l];
                        TQ[c0 + l] = tq[l];
                    }
                }
                // Non-finite forces: a vector test of the chunk, the first such grain found only
                // when there is one (the branch in the sum loop below had kept it scalar work).
                int nonfinite = 0;
                for (int l = 0; l < m; ++l) nonfinite |= !std::isfinite(fx[l] + fy[l] + t[l]);
                if (nonfinite && bad < 0)
                    for (int l = 0; l < m && bad < 0; ++l)
                        if (!std::isfinite(fx[l] + fy[l] + t[l])) bad = static_cast<double>(c0 + l);
                if (with_kinetic) // one loop: the five chains' latencies overlap
                    for (int l = 0; l < m; ++l) {
                        unb += t_unb[l];
                        if constexpr (stepping) ke += t_ke[l];
                        kin[0] += kt.xx[l];
                        kin[1] += kt.yy[l];
                        kin[2] += kt.xy[l];
                    }
                else
                    for (int l = 0; l < m; ++l) {
                        unb += t_unb[l];
                        if constexpr (stepping) ke += t_ke[l];
                    }
            }
            double* out = bg + b * nvals;
            out[0] = kin[0]; out[1] = kin[1]; out[2] = kin[2]; out[3] = unb; out[4] = bad; out[5] = ke;
            out[6] = disp2;
        }
    }
    m_net_stale = stepping;
    double bad_grain = -1, ke = 0;
    for (std::size_t b = 0; b < nbg; ++b) {
        const double* v = bg + b * nvals;
        o.sum_unbalanced += v[3]; ke += v[5];
        if (v[4] >= 0 && bad_grain < 0) bad_grain = v[4];
    }
    if constexpr (stepping) {
        if (ts->ahead)
            for (std::size_t b = 0; b < nbg; ++b) {
                const double* v = bg + b * nvals;
                KIN[3 * b] = v[0], KIN[3 * b + 1] = v[1], KIN[3 * b + 2] = v[2];
                ts->max_disp2 = std::max(ts->max_disp2, v[6]);
            }
    } else {
        double kxx = 0, kyy = 0, kxy = 0;
        for (std::size_t b = 0; b < nbg; ++b) {
            const double* v = bg + b * nvals;
            kxx += v[0]; kyy += v[1]; kxy += v[2];
        }
        o.sxx = o.sxx_c + kxx / area;
        o.syy = o.syy_c + kyy / area;
        o.sxy = o.sxy_c + kxy / area;
    }
    if (bad_grain >= 0) {
        std::size_t i = static_cast<std::size_t>(bad_grain);
        fail_instability("the force on grain " + std::to_string(m_id[i]) + " is not finite");
    }
    if (bad_pair >= 0) {
        // Positions were already corrected in the fused pass: report the overlap as measured.
        std::size_t k = static_cast<std::size_t>(bad_pair);
        fail_instability("grains " + std::to_string(m_id[PI[k]]) + " and " + std::to_string(m_id[PJ[k]]) +
                         " overlap by " + number(bad_ratio) + " of the smaller radius (limit " + number(lim) + ")");
    }
    o.ke = stepping ? ke : m_obs.ke;
    m_obs = o;
}

void System::set_params(const Params& p)
{
    settled("set_params()");
    const bool switch_integrator = p.integrator != m_p.integrator;
    m_p = p;
    if (switch_integrator) {
        // The accelerations carry over; Gear's third derivatives start at zero.
        Derivatives d = std::visit([](const auto& integ) { return integ.save(); }, m_integ);
        std::fill(d.jx.begin(), d.jx.end(), 0.0);
        std::fill(d.jy.begin(), d.jy.end(), 0.0);
        std::fill(d.jw.begin(), d.jw.end(), 0.0);
        use_integrator(std::move(d));
    }
    refresh_damping();
}

void System::use_integrator(Derivatives&& d)
{
    // The one place that chooses the integrator's type; every step then dispatches once on it.
    if (m_p.integrator == Integrator::gear) m_integ = GearPC3{};
    else m_integ = VelocityVerlet{};
    std::visit([&](auto& integ) { integ.restore(std::move(d)); }, m_integ);
}

void System::initial_forces()
{
    settled("initial_forces()");
    m_nt = omp_get_max_threads();
    compute_forces<std::nullptr_t>(nullptr);
    const std::size_t n = size();
    std::visit([&](auto& integ) {
        for (std::size_t i = 0; i < n; ++i) {
            const Grain& g = m_g[i];
            integ.start(i, m_fx[i] * g.inv_m, m_fy[i] * g.inv_m, m_tq[i] * g.inv_I);
        }
    }, m_integ);
    double ke = 0;
    for (const Grain& g : m_g) ke += 0.5 * ((g.vx * g.vx + g.vy * g.vy) / g.inv_m + g.w * g.w / g.inv_I);
    m_obs.ke = ke;
    auto init_axis = [&](CellAxis& c, const CellAxis& other, double sigma) {
        if (c.mode == CellAxis::Mode::stress_mass) c.L2 = other.L * (sigma - c.target) / c.mass;
        else c.L2 = 0;
        c.L3 = 0;
    };
    init_axis(cx, cy, m_obs.sxx);
    init_axis(cy, cx, m_obs.syy);
}

// ------------------------------------------------------------------ time step

void System::advance(const StepObserver& grains_read_after)
{
    // Threads: all that were asked for, or whichever of one and all is faster right now
    // (dem/threads.hpp). The results do not depend on it.
    m_nt = m_threads.begin(size(), m_nt);
    const std::int64_t rebuilds = m_list.rebuilds();
    std::visit([&](auto& integ) { step_with(integ, grains_read_after); }, m_integ);
    m_threads.end(m_list.rebuilds() == rebuilds); // a rebuild's step is not a sample of the step time
}

template <class Integ> double System::predict_grains(Integ& integ, const StepConstants& k)
{
    const std::size_t n = size(), nbg = (n + grain_block - 1) / grain_block;
    m_kin.assign(3 * nbg, 0.0);
    double max_disp2 = 0;
    Grain* G = m_g.data();
    const double *BX = m_list.build_x().data(), *BY = m_list.build_y().data(), *MM = m_mass.data();
    double* KIN = m_kin.data();
    const double Lx = cx.L, Ly = cy.L;
#pragma omp parallel for schedule(static) reduction(max : max_disp2) num_threads(m_nt) if (n >= parallel_min_grains)
    for (long b = 0; b < static_cast<long>(nbg); ++b) {
        const std::size_t i0 = b * grain_block, i1 = std::min(n, i0 + grain_block);
        for (std::size_t c0 = i0; c0 < i1; c0 += chunk) {
            // A chunk in structure-of-arrays form (see GrainChunk): the predictor vectorises.
            const int m = static_cast<int>(std::min<std::size_t>(chunk, i1 - c0));
            GrainChunk c;
            load_chunk(G + c0, m, c);
            integ.predict(motion_of(c), c0, m, k);
            max_disp2 = std::max(max_disp2, max_displacement2(c, BX + c0, BY + c0, m, Lx, Ly));
            KineticTerms kt;
            kinetic_terms(c, MM + c0, m, kt);
            add_kinetic(kt, m, KIN + 3 * b);
            store_chunk(G + c0, m, c);
        }
    }
    return max_disp2;
}

void System::kinetic_blocks()
{
    const std::size_t n = size(), nbg = (n + grain_block - 1) / grain_block;
    m_kin.assign(3 * nbg, 0.0);
    for (std::size_t b = 0; b < nbg; ++b) {
        const std::size_t i0 = b * grain_block, i1 = std::min(n, i0 + grain_block);
        for (std::size_t c0 = i0; c0 < i1; c0 += chunk) {
            const int m = static_cast<int>(std::min<std::size_t>(chunk, i1 - c0));
            GrainChunk c;
            load_chunk(m_g.data() + c0, m, c);
            KineticTerms kt;
            kinetic_terms(c, m_mass.data() + c0, m, kt);
            add_kinetic(kt, m, m_kin.data() + 3 * b);
        }
    }
}

template <class Integ> void System::step_with(Integ& integ, const StepObserver& grains_read_after)
{
    const std::size_t n = size();
    TimeStep<Integ> ts{integ, step_constants(m_p.dt, 1.0, 1.0), grains_read_after};
    cell::predict<Integ>(cx, m_obs.sxx, step + 1, ts.k);
    cell::predict<Integ>(cy, m_obs.syy, step + 1, ts.k);
    ts.k.ilx = 1.0 / cx.L;
    ts.k.ily = 1.0 / cy.L;
    if (m_ahead) {
        // The last step's grain pass predicted the grains (and checked the list) for this one,
        // for the cell just predicted again from the same state, which nothing may have changed.
        auto same = [](const CellAxis& a, const CellAxis& b) {
            return a.L == b.L && a.L1 == b.L1 && a.L2 == b.L2 && a.L3 == b.L3;
        };
        if (!same(cx, m_ahead_x) || !same(cy, m_ahead_y))
            throw std::logic_error("the cell changed between a step and the next one, which that step had predicted");
        m_ahead = false;
    } else if (check_rebuild(predict_grains(integ, ts.k), cx.L, cy.L)) {
        kinetic_blocks();
    }
    compute_forces(&ts);
    const double ke = m_obs.ke;
    if (!std::isfinite(ke) || ke > m_p.max_ke * m_p.k_n * 4 * m_amin * m_amin * static_cast<double>(n)) {
        // Name the fastest grain.
        std::size_t worst = 0;
        double vmax = -1;
        for (std::size_t i = 0; i < n; ++i) {
            double v2 = m_g[i].vx * m_g[i].vx + m_g[i].vy * m_g[i].vy;
            if (!(v2 <= vmax)) { vmax = v2; worst = i; }
            if (!std::isfinite(v2)) break;
        }
        fail_instability("kinetic energy blew up (" + number(ke) + "), fastest grain " + std::to_string(m_id[worst]));
    }
    time += ts.k.dt;
    ++step;
    if (ts.ahead) {
        m_ahead_x = ts.next_x;
        m_ahead_y = ts.next_y;
        if (check_rebuild(ts.max_disp2, ts.next_x.L, ts.next_y.L)) kinetic_blocks();
        m_ahead = true;
    }
}

} // namespace gran::dem
