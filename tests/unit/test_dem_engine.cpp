// Engine invariants: energy, momentum, integrator convergence, neighbour list
// against brute force, determinism across thread counts and exact resume.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "core/random.hpp"
#include "dem/biaxial.hpp"
#include "dem/checkpoint.hpp"
#include "dem/prepare.hpp"
#include "dem/system.hpp"

using namespace gran;
using namespace gran::dem;

namespace {

/// A random gas with random velocities (speed ~ v), contacts happen as it moves.
io::Configuration moving_gas(std::size_t n, std::uint64_t seed, double phi, double v)
{
    PrepareOptions o;
    o.n = n;
    o.seed = seed;
    o.phi0 = phi;
    io::Configuration c = random_gas(o);
    c.has_velocities = true;
    c.vx.resize(n);
    c.vy.resize(n);
    c.omega.assign(n, 0);
    Random rng(seed + 99);
    double px = 0, py = 0, m = 0;
    for (std::size_t i = 0; i < n; ++i) {
        c.vx[i] = rng.uniform(-v, v);
        c.vy[i] = rng.uniform(-v, v);
        const double mi = M_PI * c.radius[i] * c.radius[i];
        px += mi * c.vx[i];
        py += mi * c.vy[i];
        m += mi;
    }
    for (std::size_t i = 0; i < n; ++i) { // zero total momentum
        c.vx[i] -= px / m;
        c.vy[i] -= py / m;
    }
    return c;
}

double total_energy(const System& s) { return s.observables().ke + s.observables().elastic; }

/// Bitwise equality of the full state.
bool same_state(const System& a, const System& b)
{
    const SystemArrays u = a.save_arrays(), v = b.save_arrays();
    return u.id == v.id && u.sx == v.sx && u.sy == v.sy && u.vx == v.vx && u.vy == v.vy && u.w == v.w &&
           u.d.ax == v.d.ax && u.d.jx == v.d.jx && u.d.jw == v.d.jw && u.pi == v.pi && u.pj == v.pj &&
           u.pft == v.pft && u.imx == v.imx && u.bsx == v.bsx && a.cx.L == b.cx.L && a.cx.L1 == b.cx.L1 &&
           a.cy.L == b.cy.L && a.step == b.step && a.observables().sxx == b.observables().sxx;
}

/// A loaded, compressed, frictional system driven like the biaxial test.
System driven(Integrator integ, std::size_t n = 3000)
{
    System s;
    {
        auto pq = s.params();
        pq.mu = 0.5;
        pq.zeta = 0.3;
        pq.integrator = integ;
        pq.dt = 2e-3;
        s.set_params(pq);
    }
    s.load(moving_gas(n, 11, 0.5, 0.5));
    s.cy.mode = CellAxis::Mode::strain_rate;
    s.cy.L_ref = s.cy.L;
    s.cy.de = 2e-6;
    s.cx.mode = CellAxis::Mode::stress_mass;
    s.cx.target = 0.5;
    s.cx.mass = 50;
    s.initial_forces();
    return s;
}

} // namespace

TEST_CASE("the cell list finds exactly the pairs a brute-force search finds", "[dem][neighbours]")
{
    System s;
    s.load(moving_gas(2000, 5, 0.5, 0));
    std::set<std::pair<std::int64_t, std::int64_t>> found, brute;
    for (std::size_t k = 0; k < s.pair_i().size(); ++k)
        found.insert(std::minmax(s.ids()[s.pair_i()[k]], s.ids()[s.pair_j()[k]]));
    const double Lx = s.cx.L, Ly = s.cy.L;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            double dx = (s.grain(j).sx - s.grain(i).sx) * Lx, dy = (s.grain(j).sy - s.grain(i).sy) * Ly;
            dx -= Lx * std::nearbyint(dx / Lx);
            dy -= Ly * std::nearbyint(dy / Ly);
            const double cut = s.grain(i).a + s.grain(j).a + s.params().skin;
            if (dx * dx + dy * dy < cut * cut) brute.insert(std::minmax(s.ids()[i], s.ids()[j]));
        }
    CHECK(found.size() == s.pair_i().size()); // no pair listed twice
    CHECK(found == brute);
}

TEST_CASE("without friction and damping the total energy is conserved, with a drift bound per integrator", "[dem][energy]")
{
    for (Integrator integ : {Integrator::verlet, Integrator::gear}) {
        System s;
        {
            auto pq = s.params();
            pq.zeta = 0;
            pq.mu = 0;
            pq.integrator = integ;
            pq.dt = 0.02 * std::sqrt(M_PI * 0.25 / 1000);
            s.set_params(pq);
        }
        s.load(moving_gas(400, 3, 0.6, 0.5));
        const double e0 = total_energy(s);
        double worst = 0;
        std::int64_t contacts = 0;
        for (int k = 0; k < 20000; ++k) {
            s.advance();
            worst = std::max(worst, std::abs(total_energy(s) / e0 - 1));
            contacts += s.observables().contacts;
        }
        INFO(integrator_name(integ) << ": worst relative energy error " << worst);
        CHECK(contacts > 20000); // collisions did happen
        // Verlet is symplectic (bounded error ~ dt^2); Gear is not, but at this step still tight.
        CHECK(worst < (integ == Integrator::verlet ? 1e-3 : 5e-3));
        CHECK(worst > 0); // the measure is alive
    }
}

TEST_CASE("total momentum stays zero in a driven frictional system", "[dem][momentum]")
{
    for (Integrator integ : {Integrator::verlet, Integrator::gear}) {
        System s = driven(integ, 800);
        double p_scale = 0;
        for (std::size_t i = 0; i < s.size(); ++i) p_scale += std::hypot(s.grain(i).vx, s.grain(i).vy) / s.grain(i).inv_m;
        for (int k = 0; k < 3000; ++k) s.advance();
        double px, py;
        s.momentum(px, py);
        INFO(integrator_name(integ));
        // pair forces are applied as exact opposites; only summation rounding remains
        CHECK(std::abs(px) < 1e-12 * p_scale);
        CHECK(std::abs(py) < 1e-12 * p_scale);
    }
}

TEST_CASE("Gear and Verlet converge to each other as the time step shrinks", "[dem][integrators]")
{
    // A few frictional, damped oblique collisions over a fixed time.
    auto final_state = [](Integrator integ, double dt) {
        io::Configuration c;
        c.box = {0, 20, 0, 20};
        c.has_velocities = true;
        c.resize(3);
        c.id = {1, 2, 3};
        c.x = {5, 6.2, 5.6};
        c.y = {5, 5.3, 6.4};
        c.radius = {0.5, 0.6, 0.7};
        c.vx = {0.2, -0.2, 0};
        c.vy = {0.05, 0, -0.2};
        c.omega = {0, 0.1, 0};
        System s;
        {
            auto pq = s.params();
            pq.mu = 0.4;
            pq.zeta = 0.3;
            pq.integrator = integ;
            pq.dt = dt;
            s.set_params(pq);
        }
        s.load(c);
        const int steps = static_cast<int>(std::lround(3.0 / dt));
        for (int k = 0; k < steps; ++k) s.advance();
        return s.configuration();
    };
    auto distance = [&](double dt) {
        auto g = final_state(Integrator::gear, dt), v = final_state(Integrator::verlet, dt);
        double d = 0;
        for (std::size_t i = 0; i < 3; ++i)
            d = std::max({d, std::abs(g.x[i] - v.x[i]), std::abs(g.y[i] - v.y[i]), std::abs(g.vx[i] - v.vx[i])});
        return d;
    };
    const double d1 = distance(2e-3), d2 = distance(1e-3), d3 = distance(5e-4);
    INFO("differences " << d1 << " " << d2 << " " << d3);
    CHECK(d1 > 0);
    // both are at least first-order accurate here (contact onsets fall between steps): the gap must shrink
    CHECK(d2 < 0.7 * d1);
    CHECK(d3 < 0.7 * d2);
}

TEST_CASE("results are bit-identical from run to run and for any number of threads", "[dem][determinism]")
{
    set_adaptive_threads(false); // every step on the threads asked for
    for (Integrator integ : {Integrator::gear, Integrator::verlet}) {
        const int saved = omp_get_max_threads();
        auto run = [&](int threads) {
            omp_set_num_threads(threads);
            System s = driven(integ);
            for (int k = 0; k < 300; ++k) s.advance();
            return s;
        };
        // 4 and 7 threads: more threads than blocks of pairs (a scheduling of the pair loop
        // finer than its blocks must keep each block's sums in order)
        System a = run(1), b = run(2), c = run(2), d = run(3), e = run(4), f = run(7);
        omp_set_num_threads(saved);
        INFO(integrator_name(integ));
        CHECK(a.rebuilds() > 2); // the run exercised rebuilds, sorting and history transfer
        CHECK(a.observables().contacts > 100);
        CHECK(same_state(a, b));
        CHECK(same_state(b, c));
        CHECK(same_state(a, d));
        CHECK(same_state(a, e));
        CHECK(same_state(a, f));
        for (const System* s : {&b, &d, &e, &f}) { // every sum of the pair loop
            const Observables &x = a.observables(), &y = s->observables();
            CHECK((x.sxx_c == y.sxx_c && x.syy_c == y.syy_c && x.sxy_c == y.sxy_c && x.elastic == y.elastic &&
                   x.sum_fn == y.sum_fn && x.contacts == y.contacts && x.sliding == y.sliding &&
                   x.sum_unbalanced == y.sum_unbalanced && x.ke == y.ke));
        }
    }
    { // several blocks of pairs on 3 threads
        const int saved = omp_get_max_threads();
        auto run = [&](int threads) {
            omp_set_num_threads(threads);
            System s = driven(Integrator::gear, 14000);
            for (int k = 0; k < 60; ++k) s.advance();
            return s;
        };
        System a = run(1), b = run(3);
        omp_set_num_threads(saved);
        CHECK(a.pair_i().size() > 2048); // more than one block of pairs, whatever the block size
        CHECK(same_state(a, b));
        CHECK((a.observables().sxy_c == b.observables().sxy_c && a.observables().elastic == b.observables().elastic));
    }
    set_adaptive_threads(true);
}

TEST_CASE("with adaptive threads the results are those of one thread whatever the governor chose", "[dem][determinism][threads]")
{
    const int saved = omp_get_max_threads();
    auto run = [&](int threads, bool adaptive) {
        omp_set_num_threads(threads);
        set_adaptive_threads(adaptive);
        System s = driven(Integrator::gear);
        for (int k = 0; k < 400; ++k) s.advance();
        return s;
    };
    System fixed1 = run(1, false), adaptive2 = run(2, true);
    omp_set_num_threads(saved);
    set_adaptive_threads(true);
    // the governor probed one thread (48 steps), then two, before choosing; or, when the
    // machine is busy (make -j2 test), found every core taken and stayed on one
    const ThreadGovernor& gov = adaptive2.thread_governor();
    CHECK(gov.steps_single() >= 48);
    CHECK((gov.steps_multi() >= 1 || gov.busy_probes() >= 1));
    CHECK(same_state(fixed1, adaptive2));
}

TEST_CASE("a run resumed from a checkpoint continues bit-identically", "[dem][checkpoint]")
{
    for (Integrator integ : {Integrator::gear, Integrator::verlet}) {
        System full = driven(integ, 1500);
        for (int k = 0; k < 400; ++k) full.advance();

        System half = driven(integ, 1500);
        for (int k = 0; k < 170; ++k) half.advance();
        BiaxialState st;
        st.inertial = 1e-3; st.sigma3 = 1; st.strain_rate = 1e-5;   // a valid protocol (the writer checks it)
        st.rows = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
        st.targets.push_back({"0.01", 0.01, true, false, 0.0101});
        const std::string bytes = encode_checkpoint(half, st);
        System resumed;
        BiaxialState st2;
        decode_checkpoint(bytes, "mem", resumed, st2);
        CHECK(st2.rows == st.rows);
        REQUIRE(st2.targets.size() == 1);
        CHECK(st2.targets[0].text == "0.01");
        CHECK(st2.targets[0].eps1_a == 0.0101);
        for (int k = 170; k < 400; ++k) resumed.advance();
        INFO(integrator_name(integ));
        CHECK(same_state(full, resumed));
    }
}

TEST_CASE("a step whose grain pass also predicts the next step gives the same bits", "[dem][determinism][ahead]")
{
    const int saved = omp_get_max_threads();
    for (Integrator integ : {Integrator::gear, Integrator::verlet})
        for (int threads : {1, 3}) {
            omp_set_num_threads(threads);
            set_adaptive_threads(false);
            System plain = driven(integ), fused = driven(integ);
            const std::int64_t rebuilds0 = plain.rebuilds();
            // the grains are read after every 37th step only (and stress-rate cells are covered below)
            const StepObserver every37 = [](const System& s) { return (s.step + 1) % 37 == 0; };
            int ahead = 0;
            for (int k = 0; k < 400; ++k) {
                plain.advance();
                fused.advance(every37);
                ahead += fused.ahead();
                if (!fused.ahead()) REQUIRE(same_state(plain, fused));
                CHECK(fused.observables().sxx == plain.observables().sxx);
                CHECK(fused.observables().ke == plain.observables().ke);
                CHECK(fused.observables().sum_unbalanced == plain.observables().sum_unbalanced);
                CHECK(fused.cx.L == plain.cx.L);
            }
            INFO(integrator_name(integ) << ", " << threads << " threads");
            CHECK(ahead == 400 - 400 / 37);
            CHECK(plain.rebuilds() - rebuilds0 >= 3); // rebuilds happened inside fused passes too
            CHECK(fused.rebuilds() == plain.rebuilds());
            // ahead, the grains are not readable; the cell and the observables are
            while (!fused.ahead()) fused.advance(every37);
            CHECK_THROWS_AS(fused.configuration(), std::logic_error);
            CHECK_THROWS_AS(fused.save_arrays(), std::logic_error);
            CHECK_THROWS_AS(fused.set_params(fused.params()), std::logic_error);
            CHECK_THROWS_AS(fused.grains(), std::logic_error);
            CHECK_NOTHROW(fused.observables());
            fused.cx.target *= 1.0; // unchanged: the next step runs
            fused.advance();
            CHECK_FALSE(fused.ahead());
            CHECK_NOTHROW(fused.configuration());
        }
    omp_set_num_threads(saved);
    set_adaptive_threads(true);
}

TEST_CASE("a cell changed while the grains hold the next step's prediction is refused", "[dem][ahead]")
{
    System s = driven(Integrator::gear, 500);
    s.advance([](const System&) { return false; });
    REQUIRE(s.ahead());
    s.cx.L1 *= 1.5; // the prediction was made for the other cell
    CHECK_THROWS_AS(s.advance(), std::logic_error);
}

TEST_CASE("overdamped stress-rate cells (the preparation's) are predicted ahead with the same bits", "[dem][determinism][ahead]")
{
    auto make = [] {
        System s;
        auto pq = s.params();
        pq.zeta = 0.7;
        s.set_params(pq);
        s.load(moving_gas(2500, 3, 0.7, 0.1));
        for (CellAxis* c : {&s.cx, &s.cy}) {
            c->mode = CellAxis::Mode::stress_rate;
            c->target = 1;
            c->gain = 1e-2;
        }
        return s;
    };
    System plain = make(), fused = make();
    for (int k = 0; k < 300; ++k) {
        plain.advance();
        fused.advance([](const System& s) { return s.step % 50 == 49; });
    }
    REQUIRE_FALSE(fused.ahead());
    CHECK(same_state(plain, fused));
}

TEST_CASE("a corrupt or truncated checkpoint is rejected", "[dem][checkpoint]")
{
    System s = driven(Integrator::gear, 200);
    BiaxialState st;
    st.inertial = 1e-3; st.sigma3 = 1; st.strain_rate = 1e-5;   // a valid protocol (the writer checks it)
    std::string bytes = encode_checkpoint(s, st);
    System r;
    BiaxialState b;
    std::string cut = bytes.substr(0, bytes.size() / 2);
    CHECK_THROWS_WITH(decode_checkpoint(cut, "x", r, b), Catch::Contains("size mismatch"));
    std::string flipped = bytes;
    flipped[bytes.size() / 3] ^= 1;
    CHECK_THROWS_WITH(decode_checkpoint(flipped, "x", r, b), Catch::Contains("checksum"));
    CHECK_THROWS_WITH(decode_checkpoint("GRANCONF....", "x", r, b), Catch::Contains("magic"));
}

namespace {
/// A small preparation with tolerances loose enough for a unit test.
PrepareOptions small_preparation()
{
    PrepareOptions o;
    o.n = 150;
    o.seed = 4;
    o.tol_stress = 2e-3;
    o.tol_ke = 1e-7;
    o.tol_force = 3e-3;
    return o;
}
} // namespace

TEST_CASE("isotropic stress control (--method md) brings a gas to sigma3 in static equilibrium", "[dem][prepare]")
{
    PrepareOptions o = small_preparation();
    o.method = PrepareMethod::md;
    PrepareResult r = prepare(o);
    CHECK(r.sxx == Approx(1.0).margin(2e-3));
    CHECK(r.syy == Approx(1.0).margin(2e-3));
    CHECK(r.packing_fraction > 0.80); // a jammed frictionless packing
    CHECK(r.packing_fraction < 0.88);
    CHECK(r.coordination > 3.5); // near isostatic (4) minus rattlers
    CHECK(r.config.has_reference);
    CHECK(r.config.reference.lx() == r.config.box.lx());
}

TEST_CASE("the biaxial protocol holds sigma_xx at sigma3 and compresses at the set strain rate", "[dem][biaxial]")
{
    io::Configuration c = prepare(small_preparation()).config;
    BiaxialRun run;
    BiaxialPhysics ph;
    ph.inertial = 1e-3; // fast, for a short test
    run.start(c, ph);
    BiaxialOutputs out;
    out.until = 0.01;
    out.curve_every = 1e-3;
    run.run(out);
    const auto& rows = run.curve();
    REQUIRE(rows.size() >= 11 * 11);
    double mean_sxx = 0;
    int count = 0;
    for (std::size_t k = 11 * 3; k < rows.size(); k += 11) {
        mean_sxx += rows[k + 6];
        ++count;
    }
    // the lateral stress fluctuates about sigma3 (a 150-grain sample is noisy)
    CHECK(mean_sxx / count == Approx(1.0).margin(0.1));
    // eps1 advances by exactly the strain rate times the time
    const std::size_t last = rows.size() - 11;
    CHECK(rows[last + 2] == Approx(run.st.strain_rate * rows[last + 1]).epsilon(1e-9));
    CHECK(rows[last + 2] >= 0.01);
    CHECK(rows[last + 7] > 0.1); // deviator built up
}

TEST_CASE("--damping-mode rate takes by default the mean per-pair damping rate over the loaded contacts", "[dem][biaxial][damping]")
{
    io::Configuration c = prepare(small_preparation()).config;
    // Brute force over all pairs (minimum image), independent of the neighbour list.
    const double zeta = 0.7, k_n = 1000, Lx = c.box.lx(), Ly = c.box.ly();
    double sum = 0;
    int contacts = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = i + 1; j < c.size(); ++j) {
            double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i];
            dx -= Lx * std::round(dx / Lx);
            dy -= Ly * std::round(dy / Ly);
            if (std::hypot(dx, dy) >= c.radius[i] + c.radius[j]) continue;
            const double mi = M_PI * c.radius[i] * c.radius[i], mj = M_PI * c.radius[j] * c.radius[j];
            sum += 2 * zeta * std::sqrt(k_n * (mi + mj) / (mi * mj));
            ++contacts;
        }
    REQUIRE(contacts > 100);
    BiaxialPhysics ph;
    ph.damping = Damping::rate;
    BiaxialRun run;
    run.start(c, ph);
    CHECK(run.sys.params().damping == Damping::rate);
    // the same sum in another order: rounding only
    CHECK(run.sys.params().gamma_n == Approx(sum / contacts).epsilon(1e-12));
    // an explicit rate is taken as given; per-pair mode (the default) keeps gamma_n = 0
    ph.gamma_n = 17.25;
    run.start(c, ph);
    CHECK(run.sys.params().gamma_n == 17.25);
    BiaxialRun per_pair;
    per_pair.start(c, BiaxialPhysics{});
    CHECK(per_pair.sys.params().damping == Damping::per_pair);
    CHECK(per_pair.sys.params().gamma_n == 0);
    // and rejects a rate without the mode, or a negative one
    BiaxialPhysics bad;
    bad.gamma_n = 3;
    CHECK_THROWS_WITH(run.start(c, bad), Catch::Contains("--gamma-n needs --damping-mode rate"));
    bad.damping = Damping::rate;
    bad.gamma_n = -1;
    CHECK_THROWS_WITH(run.start(c, bad), Catch::Contains("--gamma-n must not be negative"));
}

TEST_CASE("a rate-damped run differs from the per-pair one and resumes from a checkpoint bit-identically", "[dem][checkpoint][damping]")
{
    auto rate = [](System s) {
        {
            auto pq = s.params();
            pq.damping = Damping::rate;
            pq.gamma_n = 15;
            s.set_params(pq);
        }
        s.initial_forces();
        return s;
    };
    BiaxialState st;
    st.inertial = 1e-3; st.sigma3 = 1; st.strain_rate = 1e-5;
    for (Integrator integ : {Integrator::gear, Integrator::verlet}) {
        System full = rate(driven(integ, 1500)), per_pair = driven(integ, 1500);
        for (int k = 0; k < 400; ++k) {
            full.advance();
            per_pair.advance();
        }
        System half = rate(driven(integ, 1500));
        for (int k = 0; k < 170; ++k) half.advance();
        System resumed;
        decode_checkpoint(encode_checkpoint(half, st), "mem", resumed, st);
        CHECK(resumed.params().damping == Damping::rate);
        CHECK(resumed.params().gamma_n == 15);
        for (int k = 170; k < 400; ++k) resumed.advance();
        INFO(integrator_name(integ));
        CHECK(same_state(full, resumed));
        CHECK_FALSE(same_state(full, per_pair));
    }
}

TEST_CASE("the checkpoint writer and reader refuse an unknown damping mode or a bad gamma_n, naming the field", "[dem][checkpoint][damping]")
{
    System s = driven(Integrator::gear, 200);
    BiaxialState st;
    st.inertial = 1e-3; st.sigma3 = 1; st.strain_rate = 1e-5;
    System bad = s;
    {
        auto pq = bad.params();
        pq.gamma_n = -1;
        bad.set_params(pq);
    }
    CHECK_THROWS_WITH(encode_checkpoint(bad, st), Catch::Contains("checkpoint field 'gamma_n' must be non-negative"));
    {
        auto pq = bad.params();
        pq.gamma_n = std::nan("");
        bad.set_params(pq);
    }
    CHECK_THROWS_WITH(encode_checkpoint(bad, st), Catch::Contains("checkpoint field 'gamma_n'"));
    {
        auto pq = bad.params();
        pq.gamma_n = 1;
        pq.damping = static_cast<Damping>(7);
        bad.set_params(pq);
    }
    CHECK_THROWS_WITH(encode_checkpoint(bad, st), Catch::Contains("checkpoint field 'damping' is not a known damping mode"));
    // the version is 2; 1 is still read (per-pair), 3 is not
    std::string bytes = encode_checkpoint(s, st);
    std::uint32_t ver;
    std::memcpy(&ver, bytes.data() + 8, 4);
    CHECK(ver == 2);
    ver = 3;
    std::memcpy(bytes.data() + 8, &ver, 4);
    System r;
    CHECK_THROWS_WITH(decode_checkpoint(bytes, "x", r, st), Catch::Contains("unsupported checkpoint version 3"));
}
