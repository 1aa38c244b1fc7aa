// Numerical stability measurements on the engine itself (issue 7):
//   energy  : relative energy drift with mu = 0 and no damping against the time step,
//             for both integrators, and the observed order of each;
//   momentum: a long frictional biaxial run keeping total momentum zero, grains
//             inside the cell and reduced coordinates in range.
//   extreme : preparation and a short biaxial run at size ratio 10 and at stiffness
//             levels 100 and 100 000;
//   tile K OUT: K x K copies of SAMPLE (a large equilibrated sample without a long preparation).
// Usage: stability SAMPLE.gran energy|momentum|extreme|tile K OUT
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "dem/biaxial.hpp"
#include "dem/prepare.hpp"
#include "dem/system.hpp"
#include "io/config.hpp"

using namespace gran;

namespace {

double total_energy(const dem::System& s) { return s.observables().ke + s.observables().elastic; }

/// Max relative energy error over a run of duration T (in units of the contact time scale).
double energy_drift(const io::Configuration& c0, dem::Integrator integ, double dt_factor, double duration)
{
    dem::System s;
    {
        auto pq = s.params();
        pq.mu = 0;
        pq.zeta = 0;
        pq.integrator = integ;
        s.set_params(pq);
    }
    double rmin = *std::min_element(c0.radius.begin(), c0.radius.end());
    {
        auto pq = s.params();
        pq.dt = dem::time_step_from_factor(dt_factor, rmin, pq.k_n);
        s.set_params(pq);
    }
    io::Configuration c = c0;
    // Agitate the packing so that contacts open and close: random velocities of a
    // size that gives overlaps of a few per cent of a radius.
    c.has_velocities = true;
    c.vx.assign(c.size(), 0);
    c.vy.assign(c.size(), 0);
    c.omega.assign(c.size(), 0);
    Random rng(5);
    double px = 0, py = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        c.vx[i] = rng.uniform(-1, 1) * 0.5;
        c.vy[i] = rng.uniform(-1, 1) * 0.5;
        double m = M_PI * c.radius[i] * c.radius[i];
        px += m * c.vx[i];
        py += m * c.vy[i];
    }
    double mt = 0;
    for (double r : c.radius) mt += M_PI * r * r;
    for (std::size_t i = 0; i < c.size(); ++i) { c.vx[i] -= px / mt; c.vy[i] -= py / mt; }
    s.load(c);
    const double e0 = total_energy(s);
    const auto steps = static_cast<std::int64_t>(std::ceil(duration / s.params().dt));
    double worst = 0;
    for (std::int64_t k = 0; k < steps; ++k) {
        s.advance();
        worst = std::max(worst, std::abs(total_energy(s) - e0) / e0);
    }
    return worst;
}

} // namespace

int main(int argc, char** argv)
{
    try {
        if (argc < 3) {
            std::fprintf(stderr, "usage: stability SAMPLE.gran energy|momentum|extreme|tile K OUT\n");
            return 2;
        }
        auto c = io::read_configuration(argv[1]);
        std::string what = argv[2];
        if (what == "energy") {
            const double duration = 20; // about 20 contact durations (pi sqrt(m/2k) ~ 0.06 at d = 1)
            std::printf("# energy drift, mu = 0, zeta = 0, fixed cell, N %zu, duration %g\n", c.size(), duration);
            std::printf("# integrator dt_factor max_rel_energy_error observed_order\n");
            for (auto integ : {dem::Integrator::gear, dem::Integrator::verlet}) {
                double prev = 0, prev_dt = 0;
                for (double f : {0.4, 0.2, 0.1, 0.05, 0.025}) {
                    double e = energy_drift(c, integ, f, duration);
                    if (prev > 0)
                        std::printf("%s %g %.4g %.3g\n", dem::integrator_name(integ), f, e,
                                    std::log(prev / e) / std::log(prev_dt / f));
                    else
                        std::printf("%s %g %.4g -\n", dem::integrator_name(integ), f, e);
                    prev = e;
                    prev_dt = f;
                    std::fflush(stdout);
                }
            }
        } else if (what == "momentum") {
            dem::BiaxialRun run;
            run.start(c, {});
            dem::BiaxialOutputs out;
            double worst_p = 0, worst_s = 0, mass = 0;
            for (std::size_t i = 0; i < run.sys.size(); ++i) mass += run.sys.mass_of(i);
            std::printf("# long biaxial run, default settings, N %zu\n# eps1 max_abs_momentum_per_mass max_reduced_excursion outside\n",
                        c.size());
            for (double e = 0.005; e <= 0.03 + 1e-12; e += 0.005) {
                out.until = e;
                run.run(out);
                double px, py;
                run.sys.momentum(px, py);
                worst_p = std::max(worst_p, std::hypot(px, py) / mass);
                int outside = 0;
                for (std::size_t i = 0; i < run.sys.size(); ++i) {
                    // Between rebuilds reduced coordinates drift by at most the skin.
                    double ex = std::max(-run.sys.grain(i).sx, run.sys.grain(i).sx - 1);
                    double ey = std::max(-run.sys.grain(i).sy, run.sys.grain(i).sy - 1);
                    worst_s = std::max({worst_s, ex, ey});
                    outside += (ex > 0.1 || ey > 0.1);
                }
                auto cfg = run.sys.configuration();
                for (std::size_t i = 0; i < cfg.size(); ++i)
                    outside += !(cfg.x[i] >= cfg.box.xlo && cfg.x[i] < cfg.box.xhi && cfg.y[i] >= cfg.box.ylo &&
                                 cfg.y[i] < cfg.box.yhi);
                std::printf("%g %.3g %.3g %d\n", run.eps1(), worst_p, worst_s, outside);
                std::fflush(stdout);
            }
        } else if (what == "extreme") {
            std::printf("# extreme inputs: preparation (N 300) then biaxial to eps1 = 0.002\n");
            std::printf("# case d_max_over_d_min kn_level prep_steps packing_fraction coordination tau_at_end status\n");
            struct Case { const char* name; double ratio, kappa; };
            for (Case k : {Case{"size-ratio-10", 10, 1000}, Case{"stiffness-100", 3, 100}, Case{"stiffness-1e5", 3, 1e5}}) {
                try {
                    dem::PrepareOptions o;
                    o.n = 300;
                    o.seed = 11;
                    o.d_max = k.ratio;
                    o.params.k_n = k.kappa;
                    auto prep = dem::prepare(o);
                    dem::BiaxialRun run;
                    dem::BiaxialPhysics phys;
                    phys.k_n = k.kappa;
                    run.start(prep.config, phys);
                    dem::BiaxialOutputs out;
                    out.until = 0.002;
                    run.run(out);
                    std::printf("%s %g %g %lld %.4f %.3f %.4f ok\n", k.name, k.ratio, k.kappa,
                                static_cast<long long>(prep.steps), prep.packing_fraction, prep.coordination,
                                run.row()[7]);
                } catch (const std::exception& e) {
                    std::printf("%s %g %g - - - - failed: %s\n", k.name, k.ratio, k.kappa, e.what());
                }
                std::fflush(stdout);
            }
        } else if (what == "tile" && argc == 5) {
            int k = std::atoi(argv[3]);
            const std::size_t n = c.size();
            io::Configuration t = c;
            t.has_velocities = c.has_velocities;
            t.box.xhi = c.box.xlo + k * c.box.lx();
            t.box.yhi = c.box.ylo + k * c.box.ly();
            t.reference = t.box;
            t.has_reference = true;
            t.resize(n * k * k);
            std::int64_t maxid = *std::max_element(c.id.begin(), c.id.end());
            for (int a = 0; a < k; ++a)
                for (int b = 0; b < k; ++b)
                    for (std::size_t i = 0; i < n; ++i) {
                        std::size_t j = (static_cast<std::size_t>(a) * k + b) * n + i;
                        t.id[j] = c.id[i] + (a * k + b) * maxid;
                        t.type[j] = c.type[i];
                        t.radius[j] = c.radius[i];
                        t.x[j] = c.x[i] + a * c.box.lx();
                        t.y[j] = c.y[i] + b * c.box.ly();
                        t.ix[j] = t.iy[j] = 0;
                        if (c.has_velocities) { t.vx[j] = c.vx[i]; t.vy[j] = c.vy[i]; t.omega[j] = c.omega[i]; }
                    }
            io::write_configuration(argv[4], t, io::ConfigFormat::binary);
        } else {
            std::fprintf(stderr, "stability: unknown measurement '%s'\n", what.c_str());
            return 2;
        }
        return 0;
    } catch (const gran::InputError& e) {
        std::fprintf(stderr, "stability: %s\n", e.located().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "stability: %s\n", e.what());
    }
    return 1;
}
