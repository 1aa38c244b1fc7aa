// The preparation by FIRE minimisation of the enthalpy: the tolerances are reached,
// the stress recomputed independently from the pair geometry is sigma3, a hexagonal
// crystal relaxes to its analytic spacing, threads do not change a bit.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "core/error.hpp"
#include "core/random.hpp"
#include "dem/fire.hpp"
#include "dem/prepare.hpp"
#include "dem/system.hpp"

using namespace gran;
using namespace gran::dem;

namespace {

PrepareOptions fire_preparation(std::size_t n, std::uint64_t seed)
{
    PrepareOptions o;
    o.method = PrepareMethod::fire;
    o.n = n;
    o.seed = seed;
    return o;
}

/// Contact stress, net forces and overlaps of a configuration, recomputed by brute force over
/// all pairs (minimum image) with the linear normal law f_n = k_n delta: nothing of the engine.
struct Recomputed {
    double sxx = 0, syy = 0, sxy = 0;
    double mean_unbalanced = 0, mean_fn = 0, max_overlap = 0; // max_overlap: delta / smaller radius
    std::size_t contacts = 0;
};

Recomputed recompute(const io::Configuration& c, double k_n)
{
    const std::size_t n = c.size();
    const double Lx = c.box.lx(), Ly = c.box.ly();
    std::vector<double> fx(n, 0), fy(n, 0);
    Recomputed r;
    double sum_fn = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i];
            dx -= Lx * std::nearbyint(dx / Lx);
            dy -= Ly * std::nearbyint(dy / Ly);
            const double d = std::hypot(dx, dy), R = c.radius[i] + c.radius[j];
            if (d >= R) continue;
            const double f = k_n * (R - d); // on j, along l = r_j - r_i
            const double fjx = f * dx / d, fjy = f * dy / d;
            r.sxx += fjx * dx;
            r.syy += fjy * dy;
            r.sxy += fjx * dy;
            fx[j] += fjx;
            fy[j] += fjy;
            fx[i] -= fjx;
            fy[i] -= fjy;
            sum_fn += f;
            ++r.contacts;
            r.max_overlap = std::max(r.max_overlap, (R - d) / std::min(c.radius[i], c.radius[j]));
        }
    const double A = Lx * Ly;
    r.sxx /= A;
    r.syy /= A;
    r.sxy /= A;
    double unb = 0;
    for (std::size_t i = 0; i < n; ++i) unb += std::hypot(fx[i], fy[i]);
    r.mean_unbalanced = unb / static_cast<double>(n);
    r.mean_fn = r.contacts ? sum_fn / static_cast<double>(r.contacts) : 0;
    return r;
}

} // namespace

TEST_CASE("FIRE brings a small gas to sigma3 with the unbalanced forces below the tolerance", "[dem][prepare][fire]")
{
    PrepareOptions o = fire_preparation(300, 7);
    PrepareResult r = prepare(o);
    CHECK(std::abs(r.sxx - 1) < o.tol_stress);
    CHECK(std::abs(r.syy - 1) < o.tol_stress);
    CHECK(r.force_ratio < o.tol_force);
    CHECK(r.steps > 100); // it did iterate: a gas at 0.4 is not an equilibrium
    CHECK(r.packing_fraction > 0.80); // a jammed frictionless packing
    CHECK(r.packing_fraction < 0.88);
    CHECK(r.coordination > 3.5);

    // The written configuration is what gran-biaxial expects.
    const io::Configuration& c = r.config;
    CHECK(std::is_sorted(c.id.begin(), c.id.end()));
    CHECK(std::all_of(c.ix.begin(), c.ix.end(), [](std::int32_t m) { return m == 0; }));
    CHECK(std::all_of(c.iy.begin(), c.iy.end(), [](std::int32_t m) { return m == 0; }));
    CHECK(c.reference.lx() == c.box.lx());
    CHECK(c.reference.ly() == c.box.ly());
    CHECK(c.timestep == 0);
    CHECK(c.time == 0);
    for (std::size_t i = 0; i < c.size(); ++i) {
        CHECK(c.vx[i] == 0);
        CHECK(c.vy[i] == 0);
        CHECK(c.omega[i] == 0);
    }
}

TEST_CASE("the stress of a minimised packing recomputed from its pair forces and branch vectors is sigma3", "[dem][prepare][fire]")
{
    PrepareOptions o = fire_preparation(400, 11);
    PrepareResult r = prepare(o);
    Recomputed q = recompute(r.config, o.params.k_n);
    // Written positions are rounded to doubles after wrapping: a relative 1e-9 slack is ample.
    CHECK(std::abs(q.sxx - 1) < o.tol_stress + 1e-9);
    CHECK(std::abs(q.syy - 1) < o.tol_stress + 1e-9);
    CHECK(std::abs(q.sxy) < 0.05); // isotropic on average; a 400-grain sample is noisy
    CHECK(q.mean_unbalanced / q.mean_fn < o.tol_force * (1 + 1e-6));
    CHECK(2.0 * static_cast<double>(q.contacts) / 400 == Approx(r.coordination).epsilon(1e-12));
    // sigma3 / k_n = 1e-3: mean overlaps of that order; nothing anywhere near the engine's 0.2.
    CHECK(q.max_overlap < 0.03);
}

TEST_CASE("FIRE relaxes a perturbed hexagonal crystal to the analytic lattice spacing under sigma3", "[dem][prepare][fire]")
{
    // Equal disks of radius a on a triangular lattice of spacing l: six contacts per grain with
    // f = k_n (2a - l), and sigma_xx = sigma_yy = sqrt(3) f / l. Setting it to sigma3 gives
    // l = 2a / (1 + sigma3 / (sqrt(3) k_n)), cell nx l by ny l sqrt(3)/2.
    const int nx = 8, ny = 8;
    const double a = 0.5, k_n = 1000, sigma3 = 1;
    const double l0 = 2 * a * 1.02; // start 2 % loose: no contact
    io::Configuration c;
    c.resize(nx * ny);
    c.box = {0, nx * l0, 0, ny * l0 * std::sqrt(3.0) / 2};
    c.reference = c.box;
    Random rng(5);
    for (int jy = 0; jy < ny; ++jy)
        for (int jx = 0; jx < nx; ++jx) {
            const int k = jy * nx + jx;
            c.id[k] = k + 1;
            c.type[k] = 1;
            c.radius[k] = a;
            c.x[k] = (jx + 0.5 * (jy % 2) + 0.25) * l0 + rng.uniform(-0.004, 0.004);
            c.y[k] = (jy + 0.5) * l0 * std::sqrt(3.0) / 2 + rng.uniform(-0.004, 0.004);
        }
    System s;
    {
        auto pq = s.params();
        pq.k_n = k_n;
        pq.mu = 0;
        pq.zeta = 0;
        s.set_params(pq);
    }
    s.load(c);
    FireGoal goal;
    goal.sigma3 = sigma3;
    goal.tol_stress = 1e-9;
    goal.tol_force = 1e-9;
    FireStatus st = fire_minimise(s, FireParams{}, goal);
    const double l = 2 * a / (1 + sigma3 / (std::sqrt(3.0) * k_n));
    INFO("iterations " << st.iterations);
    CHECK(s.observables().contacts == 3 * nx * ny);
    // Stress within 1e-9 of sigma3 fixes the spacing to about 1e-9 * (2a - l) / l, far below 1e-8.
    CHECK(s.cx.L / nx == Approx(l).epsilon(1e-8));
    CHECK(s.cy.L / (ny * std::sqrt(3.0) / 2) == Approx(l).epsilon(1e-8));
    CHECK(s.observables().sxx == Approx(sigma3).epsilon(1e-8));
    CHECK(std::abs(s.observables().sxy) < 1e-8);
}

TEST_CASE("FIRE iterations are bit-identical for any number of threads", "[dem][prepare][fire][determinism]")
{
    // 2 500 grains: above the engine's serial threshold, so the threads really share the work.
    // 600 iterations take the gas through its collapse (many rebuilds and re-sorts) into the
    // jammed regime; the budget then runs out on purpose.
    PrepareOptions o = fire_preparation(2500, 3);
    const io::Configuration gas = random_gas(o);
    FireParams p;
    p.max_iterations = 600;
    const int saved = omp_get_max_threads();
    auto run = [&](int threads) {
        omp_set_num_threads(threads);
        System s;
        {
            auto pq = s.params();
            pq.mu = 0;
            pq.zeta = 0;
            s.set_params(pq);
        }
        s.load(gas);
        CHECK_THROWS_AS(fire_minimise(s, p, FireGoal{}), Failure);
        return s;
    };
    System a = run(1), b = run(2);
    omp_set_num_threads(saved);
    CHECK(a.rebuilds() > 5);
    CHECK(a.observables().contacts > 2000);
    const SystemArrays u = a.save_arrays(), v = b.save_arrays();
    CHECK(u.id == v.id);
    CHECK(u.sx == v.sx);
    CHECK(u.sy == v.sy);
    CHECK(u.vx == v.vx);
    CHECK(u.vy == v.vy);
    CHECK(a.cx.L == b.cx.L);
    CHECK(a.cy.L == b.cy.L);
    CHECK(a.observables().sxx == b.observables().sxx);
    CHECK(a.observables().sum_unbalanced == b.observables().sum_unbalanced);
}

TEST_CASE("FIRE fails cleanly when the iteration budget is too small, and stops on a signal", "[dem][prepare][fire]")
{
    PrepareOptions o = fire_preparation(200, 2);
    o.fire.max_iterations = 50;
    CHECK_THROWS_AS(prepare(o), Failure);
    CHECK_THROWS_WITH(prepare(o), Catch::Contains("no equilibrium after 50 FIRE iterations") &&
                                      Catch::Contains("--max-iterations"));
    o.fire.max_iterations = 1000000;
    volatile std::sig_atomic_t stop = SIGTERM;
    CHECK_THROWS_AS(prepare(o, {}, &stop), Interrupted);
}

TEST_CASE("the preparation method is chosen by name", "[dem][prepare]")
{
    CHECK(prepare_method_from_name("fire") == PrepareMethod::fire);
    CHECK(prepare_method_from_name("md") == PrepareMethod::md);
    CHECK_THROWS_AS(prepare_method_from_name("lbfgs"), UsageError);
    // The default stays md: FIRE's packings are measurably looser (bench/results/prepare.txt).
    CHECK(PrepareOptions{}.method == PrepareMethod::md);
}
