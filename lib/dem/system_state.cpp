// The System's state in and out: a configuration loaded and written, the momentum, and
// the checkpoint's arrays saved and restored (the engine's internal order, bit for bit).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "dem/system.hpp"

namespace gran::dem {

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
    m_id = c.id;
    m_type = c.type;
    m_imx = c.ix;
    m_imy = c.iy;
    m_g.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        Grain& g = m_g[i];
        g.a = c.radius[i];
        const double m = M_PI * g.a * g.a; // rho = 1 per unit area
        g.inv_m = 1.0 / m;
        g.inv_I = 2.0 / (m * g.a * g.a); // I = m a^2 / 2
        g.sx = (c.x[i] - xlo) / cx.L;
        g.sy = (c.y[i] - ylo) / cy.L;
        g.vx = c.has_velocities ? c.vx[i] : 0.0;
        g.vy = c.has_velocities ? c.vy[i] : 0.0;
        g.w = c.has_velocities ? c.omega[i] : 0.0;
    }
    Derivatives zero;
    for (auto* v : {&zero.ax, &zero.ay, &zero.aw, &zero.jx, &zero.jy, &zero.jw}) v->assign(n, 0.0);
    use_integrator(std::move(zero));
    m_list = NeighbourList{};
    m_ahead = false;
    m_nt = omp_get_max_threads();
    rebuild();
    initial_forces();
}

io::Configuration System::configuration() const
{
    settled("configuration()");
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
    std::sort(order.begin(), order.end(), [&](std::int32_t u, std::int32_t v) { return m_id[u] < m_id[v]; });
    const double Lx = cx.L, Ly = cy.L;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = order[k];
        const Grain& g = m_g[i];
        c.id[k] = m_id[i];
        c.type[k] = m_type[i];
        c.radius[k] = g.a;
        double fx = std::floor(g.sx), fy = std::floor(g.sy);
        double ux = g.sx - fx, uy = g.sy - fy;
        std::int32_t mx = m_imx[i] + static_cast<std::int32_t>(fx), my = m_imy[i] + static_cast<std::int32_t>(fy);
        double x = xlo + ux * Lx, y = ylo + uy * Ly;
        wrap_coordinate(x, mx, xlo, Lx);
        wrap_coordinate(y, my, ylo, Ly);
        c.x[k] = x;
        c.y[k] = y;
        c.ix[k] = mx;
        c.iy[k] = my;
        // Total velocity: fluctuation plus the affine field h' h^-1 (r - lo) of the primary image.
        c.vx[k] = g.vx + cx.L1 * (x - xlo) / Lx;
        c.vy[k] = g.vy + cy.L1 * (y - ylo) / Ly;
        c.omega[k] = g.w;
    }
    return c;
}

void System::momentum(double& px, double& py) const
{
    settled("momentum()");
    px = py = 0;
    for (const Grain& g : m_g) {
        px += g.vx / g.inv_m;
        py += g.vy / g.inv_m;
    }
}

SystemArrays System::save_arrays() const
{
    settled("save_arrays()");
    SystemArrays s;
    const std::size_t n = size();
    s.id = m_id;
    s.type = m_type;
    s.imx = m_imx;
    s.imy = m_imy;
    for (auto* v : {&s.a, &s.inv_m, &s.inv_I, &s.sx, &s.sy, &s.vx, &s.vy, &s.w}) v->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Grain& g = m_g[i];
        s.a[i] = g.a; s.inv_m[i] = g.inv_m; s.inv_I[i] = g.inv_I;
        s.sx[i] = g.sx; s.sy[i] = g.sy; s.vx[i] = g.vx; s.vy[i] = g.vy; s.w[i] = g.w;
    }
    s.d = std::visit([](const auto& integ) { return integ.save(); }, m_integ);
    s.bsx = m_list.build_x();
    s.bsy = m_list.build_y();
    s.build_Lx = m_list.build_Lx();
    s.build_Ly = m_list.build_Ly();
    s.pi = m_list.first();
    s.pj = m_list.second();
    s.pft = m_list.springs();
    s.rebuilds = m_list.rebuilds();
    return s;
}

void System::restore_arrays(SystemArrays&& s)
{
    const std::size_t n = s.id.size(), np = s.pi.size();
    for (std::size_t len : {s.type.size(), s.imx.size(), s.imy.size(), s.a.size(), s.inv_m.size(), s.inv_I.size(),
                            s.sx.size(), s.sy.size(), s.vx.size(), s.vy.size(), s.w.size(), s.d.ax.size(),
                            s.bsx.size(), s.bsy.size()})
        if (len != n) throw Failure("grain arrays differ in length");
    if (s.pj.size() != np || s.pft.size() != np) throw Failure("pair arrays differ in length");
    m_id = std::move(s.id);
    m_type = std::move(s.type);
    m_imx = std::move(s.imx);
    m_imy = std::move(s.imy);
    m_g.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        Grain& g = m_g[i];
        g.a = s.a[i]; g.inv_m = s.inv_m[i]; g.inv_I = s.inv_I[i];
        g.sx = s.sx[i]; g.sy = s.sy[i]; g.vx = s.vx[i]; g.vy = s.vy[i]; g.w = s.w[i];
    }
    use_integrator(std::move(s.d));
    m_ahead = false;
    m_list.restore(m_g, std::move(s.pi), std::move(s.pj), std::move(s.pft), std::move(s.bsx), std::move(s.bsy),
                   s.build_Lx, s.build_Ly, s.rebuilds);
    pairs_changed();
}

} // namespace gran::dem
