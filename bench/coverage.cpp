// Coverage of the collapse errors (issue 13): planted families y = L^-rho H(L/L*),
// L* = xi0 Delta^-nu, 7 curves of 11 scales a factor 2 apart, Gaussian noise on ln y
// with the matching error column, at several noise levels, with homoscedastic and
// heteroscedastic errors, ec fixed and fitted; for each, the fraction of ensembles whose
// true rho, nu, ec lie within 1 and 2 reported errors, and the mean pull
// (estimate - truth) / error, which shows a bias, and how many of these good collapses
// the verdict rejected (judge_fit: the false-rejection rate).
// Usage: coverage [--seeds N] [--first-seed K] [--method hh|hh-profile|line|bayes]
//                 [--normalize none|mesh] [--quick] [--only fixed|fitted]
//                 [--dump] [--intervals]
// Table on standard output; --dump: every fit on standard error, with the profile's rise
// at the true ec in sigma^2; --intervals: the truth inside the reported one- and
// two-sigma intervals (gran-collapse's # interval lines, lopsided where the profile is)
// instead of within 1 and 2 errors of the estimate.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "scaling/bayes.hpp"
#include "scaling/collapse.hpp"
#include "scaling/curves.hpp"
#include "scaling/synthetic.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

constexpr double rho0 = 0.6, nu0 = 1.2, ec0 = 0.05, xi0 = 8;

struct Config {
    double noise;
    bool hetero, fit_ec;
};

struct Tally {
    int n = 0, failed = 0, rejected = 0, in1[3] = {}, in2[3] = {};
    double pull[3] = {}, seconds = 0;
};

SyntheticFamily family(const Config& c)
{
    SyntheticFamily f;
    f.rho = rho0;
    f.nu = nu0;
    f.ec = ec0;
    f.eps1 = {0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04}; // Delta = 0.8 ... 0.2
    f.L0 = 1;
    f.ratio = 2;
    f.levels = 11;
    // A small-scale power law L^-rho meeting a plateau at L*: y L^rho = H(L Delta^nu).
    f.H = [](double x) { return std::pow(1 + (x / xi0) * (x / xi0), rho0 / 2); };
    f.rel_err = c.noise;
    // Heteroscedastic: fewer cells at large scales, so larger errors there (0.5 to 2 times).
    if (c.hetero) f.err_factor = [](int k) { return 0.5 * std::pow(4.0, k / 10.0); };
    return f;
}

} // namespace

int main(int argc, char** argv)
{
    int seeds = 20, first_seed = 1;
    std::string method = "hh", normalize = "none", only;
    bool dump = false, intervals = false;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--seeds" && a + 1 < argc) seeds = std::atoi(argv[++a]);
        else if (arg == "--method" && a + 1 < argc) method = argv[++a];
        else if (arg == "--normalize" && a + 1 < argc) normalize = argv[++a];
        else if (arg == "--quick") seeds = 5;
        else if (arg == "--only" && a + 1 < argc) only = argv[++a];
        else if (arg == "--dump") dump = true;
        else if (arg == "--intervals") intervals = true;
        else if (arg == "--first-seed" && a + 1 < argc) first_seed = std::atoi(argv[++a]);
        else {
            std::fprintf(stderr, "usage: coverage [--seeds N] [--first-seed K] [--method hh|hh-profile|line|bayes] [--normalize none|mesh] [--quick] [--only fixed|fitted] [--dump] [--intervals]\n");
            return 2;
        }
    }
    std::vector<Config> configs;
    for (bool fit_ec : {false, true})
        if (only.empty() || only == (fit_ec ? "fitted" : "fixed"))
        for (bool hetero : {false, true})
            for (double noise : {0.01, 0.03, 0.1}) configs.push_back({noise, hetero, fit_ec});

    std::printf("# method %s normalize %s seeds %d..%d coverage %s\n", method.c_str(), normalize.c_str(), first_seed,
                first_seed + seeds - 1, intervals ? "intervals" : "errors");
    std::printf("# truth rho %g nu %g ec %g; 7 curves (Delta 0.8 ... 0.2) x 11 scales, ratio 2\n", rho0, nu0, ec0);
    std::printf("# noise errors ec n failed rho_1s rho_2s rho_pull nu_1s nu_2s nu_pull ec_1s ec_2s ec_pull rejected cpu_s\n");
    Tally total[2];
    for (const Config& c : configs) {
        Tally t;
        for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
            Random random(static_cast<std::uint64_t>(seed) * 7919 + static_cast<std::uint64_t>(c.noise * 1000) +
                          (c.hetero ? 100000 : 0) + (c.fit_ec ? 1000000 : 0));
            Preparation how;
            how.normalize = normalize == "mesh";
            Prepared prep = prepare_curves(make_family(family(c), &random), how);
            const auto start = std::chrono::steady_clock::now();
            CollapseParams p, e, lo[2], hi[2];
            std::string flags;
            double quality = 0, truth_rise = 0;
            try {
                FitSettings s;
                s.fit_ec = c.fit_ec;
                s.ec = ec0;
                s.profile_errors = method == "hh-profile";
                if (method == "bayes") {
                    BayesSettings b;
                    b.fit = s;
                    const BayesResult r = bayes_collapse(prep.fit, {}, b);
                    p = r.p;
                    e = r.err;
                    for (int k = 0; k < 2; ++k) {
                        lo[k] = {p.rho - (k + 1) * e.rho, p.nu - (k + 1) * e.nu, p.ec - (k + 1) * e.ec};
                        hi[k] = {p.rho + (k + 1) * e.rho, p.nu + (k + 1) * e.nu, p.ec + (k + 1) * e.ec};
                    }
                } else {
                    CollapseOptions o;
                    if (method == "line") o.interpolant = Interpolant::line;
                    CollapseProblem problem(prep.fit, o);
                    FitResult r = fit_collapse(problem, s);
                    p = r.p;
                    e = r.err;
                    flags = r.unconstrained;
                    quality = r.q.S;
                    if (r.rejected) ++t.rejected;
                    for (int k = 0; k < 2; ++k) lo[k] = r.interval_lo[k], hi[k] = r.interval_hi[k];
                    if (dump && c.fit_ec) {
                        // Profile chi2 at the true ec (rho, nu refitted), in units of the rise of 1 sigma.
                        FitSettings t = s;
                        t.fit_ec = false;
                        t.errors = false;
                        const FitResult at = fit_collapse(problem, t);
                        truth_rise = r.q.weight * (at.q.S - r.q.S) / (2 * r.birge * r.birge);
                    }
                }
            } catch (const Failure&) {
                ++t.failed;
                continue;
            }
            t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double truth[3] = {rho0, nu0, ec0}, est[3] = {p.rho, p.nu, p.ec}, err[3] = {e.rho, e.nu, e.ec};
            if (dump)
                std::fprintf(stderr, "fit %g %s %s %d S %.3f rho %.4f %.4f nu %.4f %.4f ec %.5f %.5f u [%s] truth_dchi2 %.2f\n", c.noise,
                             c.hetero ? "hetero" : "homo", c.fit_ec ? "fitted" : "fixed", seed, quality, p.rho, e.rho,
                             p.nu, e.nu, p.ec, e.ec, flags.c_str(), truth_rise);
            ++t.n;
            for (int d = 0; d < (c.fit_ec ? 3 : 2); ++d) {
                const double dev = std::abs(est[d] - truth[d]);
                if (intervals) {
                    auto inside = [&](int k) {
                        const double l[3] = {lo[k].rho, lo[k].nu, lo[k].ec}, h[3] = {hi[k].rho, hi[k].nu, hi[k].ec};
                        return l[d] <= truth[d] && truth[d] <= h[d];
                    };
                    t.in1[d] += inside(0);
                    t.in2[d] += inside(1);
                } else {
                    t.in1[d] += dev <= err[d];
                    t.in2[d] += dev <= 2 * err[d];
                }
                t.pull[d] += err[d] > 0 ? (est[d] - truth[d]) / err[d] : 0;
            }
        }
        auto frac = [](int k, int n) { return n ? 100.0 * k / n : 0.0; };
        std::printf("%g %s %s %d %d", c.noise, c.hetero ? "hetero" : "homo", c.fit_ec ? "fitted" : "fixed", t.n,
                    t.failed);
        for (int d = 0; d < 3; ++d) {
            if (d == 2 && !c.fit_ec) std::printf(" - - -");
            else std::printf(" %.1f %.1f %+.2f", frac(t.in1[d], t.n), frac(t.in2[d], t.n), t.n ? t.pull[d] / t.n : 0);
        }
        std::printf(" %d %.1f\n", t.rejected, t.seconds);
        std::fflush(stdout);
        Tally& all = total[c.fit_ec];
        all.n += t.n;
        all.failed += t.failed;
        all.rejected += t.rejected;
        all.seconds += t.seconds;
        for (int d = 0; d < 3; ++d) {
            all.in1[d] += t.in1[d];
            all.in2[d] += t.in2[d];
            all.pull[d] += t.pull[d];
        }
    }
    for (int f = 0; f < 2; ++f) {
        const Tally& t = total[f];
        if (t.n == 0) continue;
        std::printf("all all %s %d %d", f ? "fitted" : "fixed", t.n, t.failed);
        for (int d = 0; d < 3; ++d) {
            if (d == 2 && !f) std::printf(" - - -");
            else std::printf(" %.1f %.1f %+.2f", 100.0 * t.in1[d] / t.n, 100.0 * t.in2[d] / t.n, t.pull[d] / t.n);
        }
        std::printf(" %d %.1f\n", t.rejected, t.seconds);
    }
    return 0;
}
