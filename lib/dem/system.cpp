#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.hpp"

namespace gran::dem {

namespace {

// Fixed block sizes for reductions: partial sums over blocks of pairs or grains
// are combined serially in block order, so the result does not depend on the
// number of threads.
constexpr std::size_t pair_block = 2048;
constexpr std::size_t grain_block = 1024;
constexpr int nvals = 10;
constexpr int lanes = 8; // partial sums per pair block (fixed: part of the summation order)
// Below this many grains the threads cost more than they bring (and spin-waiting threads
// on a busy machine cost a lot): run serially. Results are the same either way.
constexpr std::size_t parallel_threshold = 2048;

template <class T> void permute(std::vector<T>& v, const std::vector<std::int32_t>& order, std::vector<T>& tmp)
{
    if (v.empty()) return;
    tmp.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
    v.swap(tmp);
}

inline double wrap_half(double d)
{
    // Reduced separations stay within (-1.5, 1.5) because positions are wrapped at every rebuild.
    if (d > 0.5) d -= 1.0;
    else if (d < -0.5) d += 1.0;
    return d;
}

std::string number(double v)
{
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

} // namespace

void set_threads(int t)
{
    if (t < 1) throw UsageError("--threads must be at least 1");
    omp_set_num_threads(t);
}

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

void System::load(const io::Configuration& c)
{
    const std::size_t n = c.size();
    xlo = c.box.xlo;
    ylo = c.box.ylo;
    cx = CellAxis{};
    cy = CellAxis{};
    cx.L = c.box.lx();
    cy.L = c.box.ly();
    reference = c.has_reference ? c.reference : c.box;
    step = c.timestep;
    time = c.time;
    id = c.id;
    type = c.type;
    imx = c.ix;
    imy = c.iy;
    a = c.radius;
    inv_m.resize(n);
    inv_I.resize(n);
    sx.resize(n);
    sy.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double m = M_PI * a[i] * a[i]; // rho = 1 per unit area
        inv_m[i] = 1.0 / m;
        inv_I[i] = 2.0 / (m * a[i] * a[i]); // I = m a^2 / 2
        sx[i] = (c.x[i] - xlo) / cx.L;
        sy[i] = (c.y[i] - ylo) / cy.L;
    }
    if (c.has_velocities) {
        vx = c.vx;
        vy = c.vy;
        w = c.omega;
    } else {
        vx.assign(n, 0);
        vy.assign(n, 0);
        w.assign(n, 0);
    }
    ax.assign(n, 0); ay.assign(n, 0); aw.assign(n, 0);
    jx.assign(n, 0); jy.assign(n, 0); jw.assign(n, 0);
    pi.clear();
    pj.clear();
    pft.clear();
    rebuild();
    initial_forces();
}

io::Configuration System::configuration() const
{
    io::Configuration c;
    const std::size_t n = size();
    c.has_images = true;
    c.has_velocities = true;
    c.has_reference = true;
    c.box = box();
    c.reference = reference;
    c.timestep = step;
    c.time = time;
    c.resize(n);
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::int32_t u, std::int32_t v) { return id[u] < id[v]; });
    const double Lx = cx.L, Ly = cy.L;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = order[k];
        c.id[k] = id[i];
        c.type[k] = type[i];
        c.radius[k] = a[i];
        double fx = std::floor(sx[i]), fy = std::floor(sy[i]);
        double ux = sx[i] - fx, uy = sy[i] - fy;
        std::int32_t mx = imx[i] + static_cast<std::int32_t>(fx), my = imy[i] + static_cast<std::int32_t>(fy);
        double x = xlo + ux * Lx, y = ylo + uy * Ly;
        wrap_coordinate(x, mx, xlo, Lx);
        wrap_coordinate(y, my, ylo, Ly);
        c.x[k] = x;
        c.y[k] = y;
        c.ix[k] = mx;
        c.iy[k] = my;
        // Total velocity: fluctuation plus the affine field h' h^-1 (r - lo) of the primary image.
        c.vx[k] = vx[i] + cx.L1 * (x - xlo) / Lx;
        c.vy[k] = vy[i] + cy.L1 * (y - ylo) / Ly;
        c.omega[k] = w[i];
    }
    return c;
}

void System::momentum(double& px, double& py) const
{
    px = py = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        px += vx[i] / inv_m[i];
        py += vy[i] / inv_m[i];
    }
}

void System::fail_instability(const std::string& what) const
{
    throw Failure("instability at step " + std::to_string(step + 1) + ": " + what +
                  " (time step too large? try a smaller --dt-factor)");
}

// ------------------------------------------------------------------ neighbour list

void System::rebuild()
{
    const std::size_t n = size();
    ++rebuilds;
    m_amax = 0;
    m_amin = n ? a[0] : 0;
    for (double r : a) {
        m_amax = std::max(m_amax, r);
        m_amin = std::min(m_amin, r);
    }
    const double Lx = cx.L, Ly = cy.L;
    const double rc = 2 * m_amax + p.skin;
    if (n > 1 && (Lx <= 2 * rc || Ly <= 2 * rc))
        throw Failure("the cell (" + number(Lx) + " x " + number(Ly) +
                      ") is too small for the largest grains: each edge must exceed 2 (d_max + skin) = " +
                      number(2 * rc));
    // Wrap reduced positions into [0, 1), counting images.
    for (std::size_t i = 0; i < n; ++i) {
        double f = std::floor(sx[i]);
        if (f != 0) { sx[i] -= f; imx[i] += static_cast<std::int32_t>(f); }
        if (sx[i] >= 1) { sx[i] -= 1; imx[i] += 1; }
        f = std::floor(sy[i]);
        if (f != 0) { sy[i] -= f; imy[i] += static_cast<std::int32_t>(f); }
        if (sy[i] >= 1) { sy[i] -= 1; imy[i] += 1; }
    }
    const int nbx = std::max(1, static_cast<int>(Lx / rc)), nby = std::max(1, static_cast<int>(Ly / rc));
    const bool cells = nbx >= 3 && nby >= 3;
    const std::size_t nbins = cells ? static_cast<std::size_t>(nbx) * nby : 1;
    std::vector<std::int32_t> bin(n), bin_start(nbins + 1, 0), order(n);
    for (std::size_t i = 0; i < n; ++i) {
        int bx = cells ? std::min(nbx - 1, static_cast<int>(sx[i] * nbx)) : 0;
        int by = cells ? std::min(nby - 1, static_cast<int>(sy[i] * nby)) : 0;
        bin[i] = by * (cells ? nbx : 1) + bx;
        bin_start[bin[i] + 1]++;
    }
    for (std::size_t b = 0; b < nbins; ++b) bin_start[b + 1] += bin_start[b];
    {
        std::vector<std::int32_t> fill(bin_start.begin(), bin_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order[fill[bin[i]]++] = static_cast<std::int32_t>(i);
    }
    // Old contacts with history, as (i, j) keys in the new numbering.
    std::vector<std::int32_t> newindex(n);
    if (p.sort) {
        for (std::size_t k = 0; k < n; ++k) newindex[order[k]] = static_cast<std::int32_t>(k);
        std::vector<double> td;
        std::vector<std::int32_t> ti;
        std::vector<std::int64_t> tl;
        permute(id, order, tl);
        for (auto* v : {&type, &imx, &imy}) permute(*v, order, ti);
        for (auto* v : {&a, &inv_m, &inv_I, &sx, &sy, &vx, &vy, &w, &ax, &ay, &aw, &jx, &jy, &jw})
            permute(*v, order, td);
        std::vector<std::int32_t> tb;
        permute(bin, order, tb);
        std::iota(order.begin(), order.end(), 0);
    } else {
        std::iota(newindex.begin(), newindex.end(), 0);
    }
    std::vector<std::pair<std::uint64_t, double>> history;
    for (std::size_t k = 0; k < pi.size(); ++k) {
        if (pft[k] == 0) continue;
        std::uint32_t u = newindex[pi[k]], v = newindex[pj[k]];
        if (u > v) std::swap(u, v);
        history.emplace_back((static_cast<std::uint64_t>(u) << 32) | v, pft[k]);
    }
    std::sort(history.begin(), history.end());

    // Search: per grain, partners j > i within a_i + a_j + skin; two passes (count, fill).
    const double skin = p.skin;
    std::vector<std::int32_t> count(n + 1, 0);
    std::vector<std::int32_t> new_pi, new_pj;
    auto scan = [&](std::size_t i, auto&& emit) {
        const double xi = sx[i], yi = sy[i], ai = a[i];
        auto test = [&](std::size_t j) {
            if (j <= i) return;
            double dx = wrap_half(sx[j] - xi) * Lx, dy = wrap_half(sy[j] - yi) * Ly;
            double cut = ai + a[j] + skin;
            if (dx * dx + dy * dy < cut * cut) emit(static_cast<std::int32_t>(j));
        };
        if (!cells) {
            for (std::size_t j = i + 1; j < n; ++j) test(j);
            return;
        }
        const int bx = bin[i] % nbx, by = bin[i] / nbx;
        for (int oy = -1; oy <= 1; ++oy) {
            int yy = (by + oy + nby) % nby;
            for (int ox = -1; ox <= 1; ++ox) {
                int xx = (bx + ox + nbx) % nbx;
                int b = yy * nbx + xx;
                for (std::int32_t q = bin_start[b]; q < bin_start[b + 1]; ++q) test(order[q]);
            }
        }
    };
    const long nl = static_cast<long>(n);
    const bool par = n >= parallel_threshold;
#pragma omp parallel for schedule(static) if (par)
    for (long i = 0; i < nl; ++i) {
        std::int32_t c = 0;
        scan(i, [&](std::int32_t) { ++c; });
        count[i + 1] = c;
    }
    for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
    const std::size_t np = count[n];
    new_pi.resize(np);
    new_pj.resize(np);
    std::vector<double> new_ft(np, 0.0);
#pragma omp parallel for schedule(static) if (par)
    for (long i = 0; i < nl; ++i) {
        std::int32_t k = count[i];
        scan(i, [&](std::int32_t j) { new_pj[k++] = j; });
        std::sort(new_pj.begin() + count[i], new_pj.begin() + count[i + 1]);
        for (std::int32_t q = count[i]; q < count[i + 1]; ++q) {
            new_pi[q] = static_cast<std::int32_t>(i);
            if (history.empty()) continue;
            std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(new_pj[q]);
            auto it = std::lower_bound(history.begin(), history.end(), key,
                                       [](const std::pair<std::uint64_t, double>& h, std::uint64_t k) { return h.first < k; });
            if (it != history.end() && it->first == key) new_ft[q] = it->second;
        }
    }
    pi.swap(new_pi);
    pj.swap(new_pj);
    pft.swap(new_ft);
    bsx = sx;
    bsy = sy;
    build_Lx = Lx;
    build_Ly = Ly;
    index_pairs();
}

void System::index_pairs()
{
    const std::size_t n = size(), np = pi.size();
    m_amax = 0;
    m_amin = n ? a[0] : 0;
    for (double r : a) {
        m_amax = std::max(m_amax, r);
        m_amin = std::min(m_amin, r);
    }
    m_first.assign(n + 1, 0);
    m_second_begin.assign(n + 1, 0);
    for (std::size_t k = 0; k < np; ++k) {
        m_first[pi[k] + 1]++;
        m_second_begin[pj[k] + 1]++;
    }
    for (std::size_t i = 0; i < n; ++i) {
        m_first[i + 1] += m_first[i];
        m_second_begin[i + 1] += m_second_begin[i];
    }
    m_second.resize(np);
    std::vector<std::int32_t> fill(m_second_begin.begin(), m_second_begin.end() - 1);
    for (std::size_t k = 0; k < np; ++k) m_second[fill[pj[k]]++] = static_cast<std::int32_t>(k);
    m_pfx.assign(np, 0);
    m_pfy.assign(np, 0);
    m_pflag.assign(np, 0);
    m_peta.resize(np);
    m_mass.resize(n);
    m_inertia.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m_mass[i] = 1.0 / inv_m[i];
        m_inertia[i] = 1.0 / inv_I[i];
    }
    const double eta0 = 2 * p.zeta * std::sqrt(p.k_n);
    for (std::size_t k = 0; k < np; ++k) m_peta[k] = eta0 * std::sqrt(1.0 / (inv_m[pi[k]] + inv_m[pj[k]]));
    m_fx.resize(n);
    m_fy.resize(n);
    m_tq.resize(n);
}

void System::check_rebuild(double max_disp2)
{
    // A pair outside the list was at least R + skin apart (R <= 2 a_max) at the build; now its
    // separation is at least lambda (R + skin) - 2 d_max, lambda the smallest edge ratio.
    const double lambda = std::min(cx.L / build_Lx, cy.L / build_Ly);
    const double R = 2 * m_amax;
    if (2 * std::sqrt(max_disp2) + (1 - lambda) * R >= p.skin * lambda) rebuild();
}

void System::refresh_forces()
{
    // The largest displacement since the build (a max: the same for any thread count).
    const double Lx = cx.L, Ly = cy.L;
    double max_disp2 = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        const double ux = (sx[i] - bsx[i]) * Lx, uy = (sy[i] - bsy[i]) * Ly;
        max_disp2 = std::max(max_disp2, ux * ux + uy * uy);
    }
    check_rebuild(max_disp2);
    initial_forces();
}

// ------------------------------------------------------------------ forces

void System::compute_forces(int stage)
{
    const bool advance_history = stage != 0;
    const std::size_t n = size(), np = pi.size();
    const double Lx = cx.L, Ly = cy.L;
    // Affine rate h' h^-1 of the cell: enters every relative velocity, across the boundary or not.
    const double ex = cx.L1 / Lx, ey = cy.L1 / Ly;
    const double k_n = p.k_n, k_t = p.k_n * p.kt_ratio, mu = p.mu;
    const double dt = advance_history ? p.dt : 0.0;
    const double lim = p.max_overlap;
    const std::size_t nbp = (np + pair_block - 1) / pair_block, nbg = (n + grain_block - 1) / grain_block;
    m_block.assign((nbp + nbg) * nvals, 0.0);
    double* bp = m_block.data();
    double* bg = m_block.data() + nbp * nvals;
    const std::int32_t* PI = pi.data();
    const std::int32_t* PJ = pj.data();
    double* FT = pft.data();
    double* PFX = m_pfx.data();
    double* PFY = m_pfy.data();
    std::uint8_t* FLAG = m_pflag.data();
    const double *SX = sx.data(), *SY = sy.data(), *VX = vx.data(), *VY = vy.data(), *W = w.data();
    const double *A = a.data(), *IM = inv_m.data(), *II = inv_I.data();
    const double* ETA = m_peta.data();
    const double *MM = m_mass.data(), *MI = m_inertia.data();
    // integrator state for the fused correction
    double *MSX = sx.data(), *MSY = sy.data(), *MVX = vx.data(), *MVY = vy.data(), *MW = w.data();
    double *AX = ax.data(), *AY = ay.data(), *AW = aw.data(), *JX = jx.data(), *JY = jy.data(), *JW = jw.data();
    const double dtc = p.dt, dt2h = 0.5 * dtc * dtc;
    const double cr = gear_c0 * dt2h, cv = gear_c1 * 0.5 * dtc, cj = gear_c3 * 3.0 / dtc;
    const double ilx = 1.0 / Lx, ily = 1.0 / Ly;

#pragma omp parallel if (n >= parallel_threshold)
    {
#pragma omp for schedule(static)
        for (long b = 0; b < static_cast<long>(nbp); ++b) {
            const std::size_t k0 = b * pair_block, k1 = std::min(np, k0 + pair_block);
            // Groups of `lanes` pairs: their grain data is gathered with scalar loads into short
            // arrays (hardware gathers are slow), then a branch-free body runs as vectors. Each
            // lane keeps its own partial sums, so the order of every addition is fixed by the
            // source: the same result for any vector width and any thread count.
            alignas(64) double acc_xx[lanes] = {}, acc_yy[lanes] = {}, acc_xy[lanes] = {}, acc_el[lanes] = {},
                               acc_fn[lanes] = {}, acc_nc[lanes] = {}, acc_ns[lanes] = {}, acc_ov[lanes] = {};
            for (std::size_t g = k0; g < k1; g += lanes) {
                const int m = static_cast<int>(std::min<std::size_t>(lanes, k1 - g));
                alignas(64) double gdx[lanes], gdy[lanes], gdvx[lanes], gdvy[lanes], gai[lanes], gaj[lanes],
                    gwi[lanes], gwj[lanes], gft[lanes], geta[lanes];
                for (int l = 0; l < m; ++l) {
                    const std::size_t k = g + l;
                    const std::int32_t i = PI[k], j = PJ[k];
                    gdx[l] = SX[j] - SX[i];
                    gdy[l] = SY[j] - SY[i];
                    gdvx[l] = VX[j] - VX[i];
                    gdvy[l] = VY[j] - VY[i];
                    gai[l] = A[i];
                    gaj[l] = A[j];
                    gwi[l] = W[i];
                    gwj[l] = W[j];
                    gft[l] = FT[k];
                    geta[l] = ETA[k];
                }
                for (int l = m; l < lanes; ++l) { // padding lanes: apart, no contact
                    gdx[l] = gdy[l] = 0.25;
                    gdvx[l] = gdvy[l] = gwi[l] = gwj[l] = gft[l] = geta[l] = 0;
                    gai[l] = gaj[l] = 1e-6;
                }
                alignas(64) double oft[lanes], ofx[lanes], ofy[lanes], ofl[lanes];
                for (int l = 0; l < lanes; ++l) {
                    const double sdx = gdx[l], sdy = gdy[l];
                    const double dx = (sdx > 0.5 ? sdx - 1.0 : (sdx < -0.5 ? sdx + 1.0 : sdx)) * Lx;
                    const double dy = (sdy > 0.5 ? sdy - 1.0 : (sdy < -0.5 ? sdy + 1.0 : sdy)) * Ly;
                    const double R = gai[l] + gaj[l];
                    const double r2 = dx * dx + dy * dy;
                    const double c = r2 < R * R ? 1.0 : 0.0;       // contact
                    const double r = std::sqrt(c > 0 ? r2 : R * R + 1.0);
                    const double inv_r = 1.0 / r;
                    const double nx = dx * inv_r, ny = dy * inv_r; // unit normal from i to j
                    const double delta = c > 0 ? R - r : 0.0;      // overlap
                    // Relative velocity of j with respect to i: fluctuations plus the affine part.
                    const double vrx = gdvx[l] + ex * dx;
                    const double vry = gdvy[l] + ey * dy;
                    const double v_n = vrx * nx + vry * ny;                                        // > 0 separating
                    const double v_t = -vrx * ny + vry * nx - (gai[l] * gwi[l] + gaj[l] * gwj[l]); // along t = (-n_y, n_x)
                    const double fn0 = k_n * delta - geta[l] * v_n; // eta = 2 zeta sqrt(m_ij k_n)
                    const double f_n = (c > 0 && fn0 > 0) ? fn0 : 0.0; // never attractive, 0 when open
                    const double ft0 = c > 0 ? gft[l] + k_t * v_t * dt : 0.0; // history reset when open
                    const double f_max = mu * f_n;
                    const double sl = std::abs(ft0) > f_max ? 1.0 : 0.0;
                    const double f_t = sl > 0 ? std::copysign(f_max, ft0) : ft0; // Coulomb slip
                    oft[l] = f_t;
                    ofl[l] = c + 2 * sl;
                    // Force on i: -f_n n + f_t t; on j the opposite.
                    const double Fx = -f_n * nx - f_t * ny;
                    const double Fy = -f_n * ny + f_t * nx;
                    ofx[l] = Fx;
                    ofy[l] = Fy;
                    // sigma_ab = (1/A) sum f_a l_b with f the force on j and l = r_j - r_i.
                    acc_xx[l] -= Fx * dx;
                    acc_yy[l] -= Fy * dy;
                    acc_xy[l] -= 0.5 * (Fx * dy + Fy * dx);
                    acc_el[l] += 0.5 * k_n * delta * delta;
                    acc_fn[l] += f_n;
                    acc_nc[l] += c;
                    acc_ns[l] += sl;
                    const double ov = delta / (gai[l] < gaj[l] ? gai[l] : gaj[l]);
                    acc_ov[l] = acc_ov[l] > ov ? acc_ov[l] : ov;
                }
                for (int l = 0; l < m; ++l) {
                    const std::size_t k = g + l;
                    FT[k] = oft[l];
                    PFX[k] = ofx[l];
                    PFY[k] = ofy[l];
                    FLAG[k] = static_cast<std::uint8_t>(ofl[l]);
                }
            }
            double sxx = 0, syy = 0, sxy = 0, el = 0, sfn = 0, bad = -1, ovmax = 0, bad_ratio = 0;
            double nc = 0, ns = 0;
            for (int l = 0; l < lanes; ++l) {
                sxx += acc_xx[l]; syy += acc_yy[l]; sxy += acc_xy[l]; el += acc_el[l]; sfn += acc_fn[l];
                nc += acc_nc[l]; ns += acc_ns[l];
                ovmax = std::max(ovmax, acc_ov[l]);
            }
            if (!(ovmax <= lim)) // rare: find the first offending pair of the block
                for (std::size_t k = k0; k < k1 && bad < 0; ++k) {
                    const std::int32_t i = PI[k], j = PJ[k];
                    const double dx = wrap_half(SX[j] - SX[i]) * Lx, dy = wrap_half(SY[j] - SY[i]) * Ly;
                    const double d = A[i] + A[j] - std::sqrt(dx * dx + dy * dy);
                    if (!(d <= lim * std::min(A[i], A[j]))) {
                        bad = static_cast<double>(k);
                        bad_ratio = d / std::min(A[i], A[j]);
                    }
                }
            double* o = bp + b * nvals;
            o[0] = sxx; o[1] = syy; o[2] = sxy; o[3] = el; o[4] = sfn;
            o[5] = nc; o[6] = ns; o[7] = bad; o[8] = bad_ratio;
        }
        // Per grain, in a fixed order: pairs where it is first (contiguous), then where it is second.
        const std::int32_t* FIRST = m_first.data();
        const std::int32_t* SB = m_second_begin.data();
        const std::int32_t* SE = m_second.data();
        double *FX = m_fx.data(), *FY = m_fy.data(), *TQ = m_tq.data();
#pragma omp for schedule(static)
        for (long b = 0; b < static_cast<long>(nbg); ++b) {
            const std::size_t i0 = b * grain_block, i1 = std::min(n, i0 + grain_block);
            double kxx = 0, kyy = 0, kxy = 0, unb = 0, bad = -1, ke = 0;
            for (std::size_t i = i0; i < i1; ++i) {
                double fx = 0, fy = 0, t = 0;
                for (std::int32_t k = FIRST[i]; k < FIRST[i + 1]; ++k) {
                    fx += PFX[k];
                    fy += PFY[k];
                    t += FT[k];
                }
                for (std::int32_t q = SB[i]; q < SB[i + 1]; ++q) {
                    const std::int32_t k = SE[q];
                    fx -= PFX[k];
                    fy -= PFY[k];
                    t += FT[k];
                }
                FX[i] = fx;
                FY[i] = fy;
                TQ[i] = A[i] * t; // torque of f_t t at lever arm a_i (same sign on both grains)
                if (!std::isfinite(fx + fy + t) && bad < 0) bad = static_cast<double>(i);
                const double m = MM[i];
                kxx += m * VX[i] * VX[i];
                kyy += m * VY[i] * VY[i];
                kxy += m * VX[i] * VY[i];
                unb += std::sqrt(fx * fx + fy * fy);
                if (stage == 0) continue;
                // Integrator correction, fused here to stream through the grains once.
                const double gx = fx * IM[i], gy = fy * IM[i], gw = TQ[i] * II[i];
                if (stage == 1) { // Gear corrector with Delta a = F/m - a_predicted
                    const double dx = gx - AX[i], dy = gy - AY[i], dw = gw - AW[i];
                    MSX[i] += cr * dx * ilx;
                    MSY[i] += cr * dy * ily;
                    MVX[i] += cv * dx;
                    MVY[i] += cv * dy;
                    MW[i] += cv * dw;
                    JX[i] += cj * dx;
                    JY[i] += cj * dy;
                    JW[i] += cj * dw;
                } else { // Verlet second half kick
                    MVX[i] += 0.5 * dtc * gx;
                    MVY[i] += 0.5 * dtc * gy;
                    MW[i] += 0.5 * dtc * gw;
                }
                AX[i] = gx;
                AY[i] = gy;
                AW[i] = gw;
                ke += 0.5 * ((MVX[i] * MVX[i] + MVY[i] * MVY[i]) * m + MW[i] * MW[i] * MI[i]);
            }
            double* o = bg + b * nvals;
            o[0] = kxx; o[1] = kyy; o[2] = kxy; o[3] = unb; o[4] = bad; o[5] = ke;
        }
    }
    Observables o;
    double bad_pair = -1, bad_grain = -1, bad_ratio = 0;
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
    double kxx = 0, kyy = 0, kxy = 0, ke = 0;
    for (std::size_t b = 0; b < nbg; ++b) {
        const double* v = bg + b * nvals;
        kxx += v[0]; kyy += v[1]; kxy += v[2]; o.sum_unbalanced += v[3]; ke += v[5];
        if (v[4] >= 0 && bad_grain < 0) bad_grain = v[4];
    }
    if (bad_grain >= 0) {
        std::size_t i = static_cast<std::size_t>(bad_grain);
        fail_instability("the force on grain " + std::to_string(id[i]) + " is not finite");
    }
    if (bad_pair >= 0) {
        // Positions were already corrected in the fused pass: report the overlap as measured.
        std::size_t k = static_cast<std::size_t>(bad_pair);
        fail_instability("grains " + std::to_string(id[pi[k]]) + " and " + std::to_string(id[pj[k]]) +
                         " overlap by " + number(bad_ratio) + " of the smaller radius (limit " + number(lim) + ")");
    }
    const double area = Lx * Ly;
    o.sxx_c /= area;
    o.syy_c /= area;
    o.sxy_c /= area;
    o.sxx = o.sxx_c + kxx / area;
    o.syy = o.syy_c + kyy / area;
    o.sxy = o.sxy_c + kxy / area;
    o.ke = stage == 0 ? obs.ke : ke;
    obs = o;
}

void System::initial_forces()
{
    compute_forces(0);
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i) {
        ax[i] = m_fx[i] * inv_m[i];
        ay[i] = m_fy[i] * inv_m[i];
        aw[i] = m_tq[i] * inv_I[i];
        jx[i] = jy[i] = jw[i] = 0;
    }
    double ke = 0;
    for (std::size_t i = 0; i < n; ++i)
        ke += 0.5 * ((vx[i] * vx[i] + vy[i] * vy[i]) / inv_m[i] + w[i] * w[i] / inv_I[i]);
    obs.ke = ke;
    auto init_axis = [&](CellAxis& c, const CellAxis& other, double sigma) {
        if (c.mode == CellAxis::Mode::stress_mass) c.L2 = other.L * (sigma - c.target) / c.mass;
        else c.L2 = 0;
        c.L3 = 0;
    };
    init_axis(cx, cy, obs.sxx);
    init_axis(cy, cx, obs.syy);
}

// ------------------------------------------------------------------ time step

void System::advance()
{
    const std::size_t n = size();
    const double dt = p.dt, dt2h = 0.5 * dt * dt, dt3s = dt * dt * dt / 6.0;
    const bool gear = p.integrator == Integrator::gear;

    // Cell: predictor (Gear) or first half kick and drift (Verlet).
    auto predict_axis = [&](CellAxis& c, const CellAxis& other, double sigma) {
        switch (c.mode) {
        case CellAxis::Mode::fixed: break;
        case CellAxis::Mode::strain_rate:
            // Exact schedule from the step counter: no accumulated rounding, restart-safe.
            c.L = c.L_ref * (1.0 - (c.e0 + static_cast<double>(step + 1 - c.step0) * c.de));
            c.L1 = -c.L_ref * c.de / dt;
            break;
        case CellAxis::Mode::stress_mass:
            if (gear) {
                c.L += c.L1 * dt + c.L2 * dt2h + c.L3 * dt3s;
                c.L1 += c.L2 * dt + c.L3 * dt2h;
                c.L2 += c.L3 * dt;
            } else {
                c.L1 += 0.5 * dt * c.L2;
                c.L += dt * c.L1;
            }
            break;
        case CellAxis::Mode::stress_rate: {
            double e = (c.target - sigma) / c.target;
            e = std::clamp(e, -1.0, 1.0);
            c.L1 = -c.gain * c.L * e;
            c.L += dt * c.L1;
            (void)other;
            break;
        }
        }
    };
    predict_axis(cx, cy, obs.sxx);
    predict_axis(cy, cx, obs.syy);
    const double Lx = cx.L, Ly = cy.L, ilx = 1.0 / Lx, ily = 1.0 / Ly;

    double max_disp2 = 0;
    const long nl = static_cast<long>(n);
    double *SX = sx.data(), *SY = sy.data(), *VX = vx.data(), *VY = vy.data(), *W = w.data();
    double *AX = ax.data(), *AY = ay.data(), *AW = aw.data(), *JX = jx.data(), *JY = jy.data(), *JW = jw.data();
    const double *BX = bsx.data(), *BY = bsy.data();
    if (gear) {
#pragma omp parallel for schedule(static) reduction(max : max_disp2) if (n >= parallel_threshold)
        for (long i = 0; i < nl; ++i) {
            SX[i] += (VX[i] * dt + AX[i] * dt2h + JX[i] * dt3s) * ilx;
            SY[i] += (VY[i] * dt + AY[i] * dt2h + JY[i] * dt3s) * ily;
            VX[i] += AX[i] * dt + JX[i] * dt2h;
            VY[i] += AY[i] * dt + JY[i] * dt2h;
            W[i] += AW[i] * dt + JW[i] * dt2h;
            AX[i] += JX[i] * dt;
            AY[i] += JY[i] * dt;
            AW[i] += JW[i] * dt;
            const double ux = (SX[i] - BX[i]) * Lx, uy = (SY[i] - BY[i]) * Ly;
            max_disp2 = std::max(max_disp2, ux * ux + uy * uy);
        }
    } else {
#pragma omp parallel for schedule(static) reduction(max : max_disp2) if (n >= parallel_threshold)
        for (long i = 0; i < nl; ++i) {
            VX[i] += 0.5 * dt * AX[i];
            VY[i] += 0.5 * dt * AY[i];
            W[i] += 0.5 * dt * AW[i];
            SX[i] += dt * VX[i] * ilx;
            SY[i] += dt * VY[i] * ily;
            const double ux = (SX[i] - BX[i]) * Lx, uy = (SY[i] - BY[i]) * Ly;
            max_disp2 = std::max(max_disp2, ux * ux + uy * uy);
        }
    }
    check_rebuild(max_disp2);
    compute_forces(gear ? 1 : 2);
    const double ke = obs.ke;
    const double cr = gear_c0 * dt2h, cv = gear_c1 * 0.5 * dt, cj = gear_c3 * 3.0 / dt;

    auto correct_axis = [&](CellAxis& c, const CellAxis& other, double sigma) {
        if (c.mode != CellAxis::Mode::stress_mass) return;
        // M L'' = L_other (sigma - target): the stress on the face times its length.
        const double acc = other.L * (sigma - c.target) / c.mass;
        if (gear) {
            const double d = acc - c.L2;
            c.L += cr * d;
            c.L1 += cv * d;
            c.L2 = acc;
            c.L3 += cj * d;
        } else {
            c.L2 = acc;
            c.L1 += 0.5 * dt * acc;
        }
    };
    // Both axes use the stresses of this evaluation; the y edge is corrected with the
    // x edge's predicted length (the predicted state is where the stress was measured).
    correct_axis(cx, cy, obs.sxx);
    correct_axis(cy, cx, obs.syy);

    if (!std::isfinite(ke) || ke > p.max_ke * p.k_n * 4 * m_amin * m_amin * static_cast<double>(n)) {
        // Name the fastest grain.
        std::size_t worst = 0;
        double vmax = -1;
        for (std::size_t i = 0; i < n; ++i) {
            double v2 = vx[i] * vx[i] + vy[i] * vy[i];
            if (!(v2 <= vmax)) { vmax = v2; worst = i; }
            if (!std::isfinite(v2)) break;
        }
        fail_instability("kinetic energy blew up (" + number(ke) + "), fastest grain " + std::to_string(id[worst]));
    }
    time += dt;
    ++step;
}

} // namespace gran::dem
