#include "dem/prepare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"

namespace gran::dem {

double time_step_from_factor(double c, double r_min, double k_n)
{
    const double m_min = M_PI * r_min * r_min;
    return c * std::sqrt(m_min / k_n);
}

io::Configuration random_gas(const PrepareOptions& o)
{
    if (o.n == 0) throw UsageError("-n must be positive");
    Random rng(o.seed);
    io::Configuration c;
    c.resize(o.n);
    double area = 0;
    for (std::size_t i = 0; i < o.n; ++i) {
        c.id[i] = static_cast<std::int64_t>(i + 1);
        c.type[i] = 1;
        c.radius[i] = 0.5 * rng.uniform(o.d_min, o.d_max);
        area += M_PI * c.radius[i] * c.radius[i];
    }
    const double L = std::sqrt(area / o.phi0);
    c.box = {0, L, 0, L};
    c.reference = c.box;
    const double dmax = 2 * *std::max_element(c.radius.begin(), c.radius.end());
    const int nb = std::max(1, static_cast<int>(L / dmax));
    std::vector<std::vector<std::int32_t>> bins(static_cast<std::size_t>(nb) * nb);
    std::vector<std::int32_t> order(o.n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::int32_t u, std::int32_t v) { return c.radius[u] > c.radius[v]; });
    const Box box = c.box;
    auto bin_of = [&](double x) { return std::min(nb - 1, static_cast<int>(x / L * nb)); };
    for (std::int32_t i : order) {
        bool placed = false;
        for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
            const double x = rng.uniform(0, L), y = rng.uniform(0, L);
            const int bx = bin_of(x), by = bin_of(y);
            bool ok = true;
            auto check = [&](const std::vector<std::int32_t>& members) {
                for (std::int32_t j : members) {
                    Vec2 d = box.minimum_image({c.x[j] - x, c.y[j] - y});
                    const double R = c.radius[i] + c.radius[j];
                    if (norm2(d) < R * R) return false;
                }
                return true;
            };
            if (nb < 3) {
                for (const auto& b : bins) ok = ok && check(b);
            } else {
                for (int oy = -1; oy <= 1 && ok; ++oy)
                    for (int ox = -1; ox <= 1 && ok; ++ox)
                        ok = check(bins[((by + oy + nb) % nb) * nb + (bx + ox + nb) % nb]);
            }
            if (ok) {
                c.x[i] = x;
                c.y[i] = y;
                bins[by * nb + bx].push_back(i);
                placed = true;
            }
        }
        if (!placed) throw Failure("could not place grain " + std::to_string(c.id[i]) + " in the initial gas");
    }
    c.has_reference = true;
    c.has_images = true;
    return c;
}

PrepareMethod prepare_method_from_name(const std::string& name)
{
    if (name == "fire") return PrepareMethod::fire;
    if (name == "md") return PrepareMethod::md;
    throw UsageError("--method must be 'fire' or 'md' (got '" + name + "')");
}

const char* prepare_method_name(PrepareMethod m) { return m == PrepareMethod::fire ? "fire" : "md"; }

namespace {

double grain_area(const System& s)
{
    double area = 0;
    for (const Grain& g : s.grains()) area += M_PI * g.a * g.a;
    return area;
}

/// Status lines at most every half second.
class Throttle {
public:
    bool due()
    {
        const auto now = std::chrono::steady_clock::now();
        if (now - m_last < std::chrono::milliseconds(500)) return false;
        m_last = now;
        return true;
    }

private:
    std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};

/// Damped dynamics: both edges under overdamped stress control until static equilibrium.
void prepare_md(System& s, const PrepareOptions& o, double dmean, PrepareResult& res,
                const std::function<void(const std::string&)>& progress, const volatile std::sig_atomic_t* stop)
{
    const std::size_t n = s.size();
    for (CellAxis* c : {&s.cx, &s.cy}) {
        c->mode = CellAxis::Mode::stress_rate;
        c->target = o.sigma3;
        c->gain = o.rate_inertial / dmean; // I = rate <d> sqrt(rho / sigma3)
    }
    Throttle throttle;
    double serr = 0, ke_ratio = 0, f_ratio = 0;
    std::int64_t steps = 0;
    // The grains are read only after a step that checks the criteria (the last one is such a
    // step): the others predict the next step in their grain pass (System::advance).
    const StepObserver checks_next = [&](const System&) { return (steps + 1) % o.check_every == 0; };
    for (;;) {
        s.advance(checks_next);
        ++steps;
        if (stop && *stop) throw Interrupted(*stop, "interrupted at preparation step " + std::to_string(steps));
        if (steps % o.check_every) continue;
        const Observables& ob = s.observables();
        serr = std::max(std::abs(ob.sxx / o.sigma3 - 1), std::abs(ob.syy / o.sigma3 - 1));
        ke_ratio = ob.ke / (static_cast<double>(n) * o.sigma3 * dmean * dmean);
        f_ratio = ob.contacts ? (ob.sum_unbalanced / static_cast<double>(n)) / (ob.sum_fn / static_cast<double>(ob.contacts)) : 1.0;
        if (serr < o.tol_stress && ke_ratio < o.tol_ke && f_ratio < o.tol_force) break;
        if (progress && throttle.due()) {
            std::ostringstream line;
            line.precision(4);
            // Each criterion against its tolerance: the run ends when all three are below.
            line << "step " << steps << "  phi " << grain_area(s) / (s.cx.L * s.cy.L) << "  stress error " << serr
                 << " (tol " << o.tol_stress << ")  ke " << ke_ratio << " (tol " << o.tol_ke << ")  force ratio "
                 << f_ratio << " (tol " << o.tol_force << ")";
            progress(line.str());
        }
        if (steps >= o.max_steps) {
            std::ostringstream m;
            m.precision(3);
            m << "no equilibrium after " << steps << " steps (stress error " << serr << ", kinetic energy "
              << ke_ratio << ", force ratio " << f_ratio << "); raise --max-steps or loosen the tolerances";
            throw Failure(m.str());
        }
    }
    s.cx.L1 = s.cy.L1 = 0;
    res.steps = steps;
    res.ke_ratio = ke_ratio;
    res.force_ratio = f_ratio;
}

/// FIRE minimisation of U + sigma3 A over the positions and both cell lengths.
void prepare_fire(System& s, const PrepareOptions& o, PrepareResult& res,
                  const std::function<void(const std::string&)>& progress, const volatile std::sig_atomic_t* stop)
{
    FireGoal goal;
    goal.sigma3 = o.sigma3;
    goal.tol_stress = o.tol_stress;
    goal.tol_force = o.tol_force;
    Throttle throttle;
    const double grains = grain_area(s);
    auto report = [&](const FireStatus& st) {
        if (!progress || !throttle.due()) return;
        std::ostringstream line;
        line.precision(3);
        line << "iteration " << st.iterations << "  phi " << grains / (s.cx.L * s.cy.L) << "  stress error "
             << st.stress_error << " (tol " << o.tol_stress << ")  force ratio " << st.force_ratio << " (tol "
             << o.tol_force << ")";
        progress(line.str());
    };
    FireStatus st = fire_minimise(s, o.fire, goal, report, stop);
    res.steps = st.iterations;
    res.ke_ratio = 0;
    res.force_ratio = st.force_ratio;
}

} // namespace

PrepareResult prepare(const PrepareOptions& o, const std::function<void(const std::string&)>& progress,
                      const volatile std::sig_atomic_t* stop)
{
    io::Configuration gas = random_gas(o);
    const std::size_t n = gas.size();
    double dsum = 0, rmin = INFINITY;
    for (double r : gas.radius) {
        dsum += 2 * r;
        rmin = std::min(rmin, r);
    }
    const double dmean = dsum / static_cast<double>(n);
    System s;
    Params p = o.params;
    p.mu = 0;
    if (o.method == PrepareMethod::fire) p.zeta = 0; // a minimiser has no dynamics to damp
    p.dt = time_step_from_factor(o.dt_factor, rmin, p.k_n);
    s.set_params(p);
    s.load(gas);
    PrepareResult res;
    if (o.method == PrepareMethod::fire) prepare_fire(s, o, res, progress, stop);
    else prepare_md(s, o, dmean, res, progress, stop);
    res.config = s.configuration();
    auto& c = res.config;
    std::fill(c.ix.begin(), c.ix.end(), 0);
    std::fill(c.iy.begin(), c.iy.end(), 0);
    c.reference = c.box;
    c.has_reference = true;
    c.timestep = 0;
    c.time = 0;
    res.packing_fraction = grain_area(s) / c.box.area();
    res.coordination = 2.0 * static_cast<double>(s.observables().contacts) / static_cast<double>(n);
    res.sxx = s.observables().sxx;
    res.syy = s.observables().syy;
    return res;
}

} // namespace gran::dem
