#include "scaling/collapse.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <nlopt.hpp>

#include "core/cli.hpp"
#include "core/error.hpp"

namespace gran::scaling {

using cli::format_number;

namespace {
/// What the minimisers see where the overlap safeguard fails.
constexpr double rejected = 1e30;
/// Variance factor of the curvature rule (see curvature_errors in collapse.hpp): the HH
/// sum compares every pair of overlapping points twice (each against the other's curve),
/// so N S counts the information in the data about twice.
constexpr double curvature_calibration = 2;
/// The verdict's level: a collapse is rejected when its chi2 per degree of freedom lies
/// this many standard deviations, sqrt(2 / dof), above 1.
constexpr double reject_sigmas = 3;
} // namespace

namespace {
/// C1 smoothstep: 0 for z <= 0, 1 for z >= 1.
double smooth_step(double z)
{
    if (z <= 0) return 0;
    if (z >= 1) return 1;
    return z * z * (3 - 2 * z);
}
} // namespace

CollapseProblem::CollapseProblem(const CurveSet& set, CollapseOptions options) : m_options(options)
{
    for (const auto& c : set.curves) {
        LogCurve lc;
        lc.eps1 = c.eps1;
        const bool normalised = c.norm_err > 0;
        lc.norm_var = c.norm_err * c.norm_err;
        for (const auto& p : c.points) {
            lc.lnL.push_back(std::log(p.L));
            lc.lny.push_back(std::log(p.y));
            lc.s.push_back(p.yerr / p.y);
            // ln(y_j / y_mesh): y_j's noise plus the mesh value's; the mesh point is 0 exactly.
            const bool reference = normalised && p.mesh;
            lc.own_var.push_back(reference ? 0.0 : lc.s.back() * lc.s.back());
            lc.tied.push_back(normalised && !p.mesh);
        }
        const std::size_t n = lc.lnL.size();
        if (n == 0) continue;
        // The slope of the interpolant at each point: the derivative of the parabola through
        // the point and its two neighbours (one-sided at the ends), a fixed linear combination
        // of three consecutive Y (the spacing in ln x is that in ln L, whatever nu and ec).
        lc.slope_base.assign(n, 0);
        lc.slope_coef.assign(n, {0, 0, 0});
        if (n == 2) {
            const double h = lc.lnL[1] - lc.lnL[0];
            lc.slope_coef[0] = lc.slope_coef[1] = {-1 / h, 1 / h, 0};
        } else if (n >= 3) {
            // Derivative at X_a of the parabola through (X_b, X_b+1, X_b+2): Lagrange weights.
            auto parabola = [&](std::size_t b, std::size_t a) {
                const double x0 = lc.lnL[b], x1 = lc.lnL[b + 1], x2 = lc.lnL[b + 2], x = lc.lnL[a];
                return std::array<double, 3>{((x - x1) + (x - x2)) / ((x0 - x1) * (x0 - x2)),
                                             ((x - x0) + (x - x2)) / ((x1 - x0) * (x1 - x2)),
                                             ((x - x0) + (x - x1)) / ((x2 - x0) * (x2 - x1))};
            };
            for (std::size_t a = 0; a < n; ++a) {
                const std::size_t b = a == 0 ? 0 : a == n - 1 ? n - 3 : a - 1;
                lc.slope_base[a] = b;
                lc.slope_coef[a] = parabola(b, a);
            }
        }
        lc.mean_step = n > 1 ? (lc.lnL.back() - lc.lnL.front()) / static_cast<double>(n - 1) : 0;
        m_normalised = m_normalised || normalised;
        m_curves.push_back(std::move(lc));
    }
}

double CollapseProblem::max_eps1() const
{
    double e = -INFINITY;
    for (const auto& c : m_curves) e = std::max(e, c.eps1);
    return e;
}

Quality CollapseProblem::quality(const CollapseParams& p) const
{
    const std::size_t nc = m_curves.size();
    std::vector<char> in(nc, 0);
    std::vector<std::vector<double>> X(nc), Y(nc), win(nc);
    const double ln_xmin = m_options.x_min > 0 ? std::log(m_options.x_min) : -INFINITY;
    const double ln_xmax = std::log(m_options.x_max);
    Quality q;
    bool every_curve_compared = true;
    for (std::size_t i = 0; i < nc; ++i) {
        const auto& c = m_curves[i];
        const double delta = (p.ec - c.eps1) / p.ec;
        if (!(delta > 0) || delta < m_options.min_delta) continue;
        in[i] = 1;
        const double shift = p.nu * std::log(delta);
        const std::size_t n = c.lnL.size();
        X[i].resize(n);
        Y[i].resize(n);
        win[i].resize(n);
        std::size_t inside = 0;
        for (std::size_t j = 0; j < n; ++j) {
            X[i][j] = c.lnL[j] + shift;
            Y[i][j] = c.lny[j] + p.rho * c.lnL[j];
            // The x window, its edges softened over one mean step of the curve so that a
            // point leaves it continuously.
            double w = 1;
            const double h = c.mean_step > 0 ? c.mean_step : 1;
            if (std::isfinite(ln_xmin)) w *= smooth_step((X[i][j] - ln_xmin) / h);
            if (std::isfinite(ln_xmax)) w *= smooth_step((ln_xmax - X[i][j]) / h);
            win[i][j] = w;
            q.admitted += w;
            inside += w > 0;
        }
        ++q.curves;
        // A curve that passes min_delta must keep two points in the x window, so that
        // no curve can be slid out of the window.
        if (inside < 2) every_curve_compared = false;
    }
    const bool cubic = m_options.interpolant == Interpolant::cubic;
    // Offsets of normalised curves (see the header): sum W (r + b.delta)^2 / var.
    Eigen::MatrixXd A;
    Eigen::VectorXd g;
    if (m_normalised) {
        A = Eigen::MatrixXd::Zero(nc, nc);
        g = Eigen::VectorXd::Zero(nc);
    }
    std::vector<double> b;
    struct Term {
        std::size_t k;
        double a, y, v_full, v_own, tied; // weight, value, variances, sum of tied coefficients
    };
    std::vector<Term> terms;
    double sum = 0;
    for (std::size_t i = 0; i < nc; ++i) {
        if (!in[i]) continue;
        const auto& ci = m_curves[i];
        double compared = 0;
        for (std::size_t j = 0; j < X[i].size(); ++j) {
            if (!(win[i][j] > 0)) continue;
            const double x0 = X[i][j];
            terms.clear();
            double reach = 0; // sum of the other curves' taper weights at x0
            for (std::size_t k = 0; k < nc; ++k) {
                if (k == i || !in[k]) continue;
                const auto& ck = m_curves[k];
                const std::size_t n = ck.lnL.size();
                if (n < 2) continue;
                const auto& Xk = X[k];
                if (!(x0 > Xk.front() && x0 < Xk.back())) continue;
                // Weight of curve k at x0: rises smoothly from 0 over its first interval and
                // falls to 0 over its last, so that a point enters and leaves the comparison
                // continuously as the exponents change.
                const double wk = smooth_step((x0 - Xk[0]) / (Xk[1] - Xk[0])) *
                                  smooth_step((Xk[n - 1] - x0) / (Xk[n - 1] - Xk[n - 2]));
                if (!(wk > 0)) continue;
                const std::size_t t = static_cast<std::size_t>(std::upper_bound(Xk.begin(), Xk.end(), x0) - Xk.begin()) - 1;
                const double h = Xk[t + 1] - Xk[t], u = (x0 - Xk[t]) / h;
                // The interpolant's coefficients on points first .. first + 5 (at most five
                // consecutive points: the segment's two and their slopes' neighbours).
                double coef[6] = {0, 0, 0, 0, 0, 0};
                std::size_t first = t;
                if (cubic) {
                    // Cubic Hermite with the parabolic slopes: C1, exact for parabolas.
                    first = std::min(t, ck.slope_base[t]);
                    const double u2 = u * u, u3 = u2 * u;
                    coef[t - first] += 2 * u3 - 3 * u2 + 1;
                    coef[t + 1 - first] += -2 * u3 + 3 * u2;
                    const double m0 = h * (u3 - 2 * u2 + u), m1 = h * (u3 - u2);
                    for (std::size_t e = 0; e < 3; ++e) {
                        if (ck.slope_base[t] + e < n) coef[ck.slope_base[t] + e - first] += m0 * ck.slope_coef[t][e];
                        if (ck.slope_base[t + 1] + e < n) coef[ck.slope_base[t + 1] + e - first] += m1 * ck.slope_coef[t + 1][e];
                    }
                } else {
                    coef[0] = 1 - u;
                    coef[1] = u;
                }
                Term term{k, 0, 0, 0, 0, 0};
                for (std::size_t e = 0; e < 6 && first + e < n; ++e) {
                    const double c = coef[e];
                    if (c == 0) continue;
                    const std::size_t sidx = first + e;
                    term.y += c * Y[k][sidx];
                    term.v_full += c * c * ck.s[sidx] * ck.s[sidx];
                    term.v_own += c * c * ck.own_var[sidx];
                    if (ck.tied[sidx]) term.tied += c;
                }
                if (!(term.v_full > 0)) continue;
                term.a = wk / term.v_full;
                reach += wk;
                terms.push_back(term);
            }
            if (terms.empty()) continue;
            // The other curves' interpolants, averaged with weights taper / variance.
            double asum = 0, y_fit = 0;
            for (const auto& t : terms) asum += t.a, y_fit += t.a * t.y;
            y_fit /= asum;
            double v_fit = 0;
            for (const auto& t : terms) v_fit += t.a * t.a * t.v_own;
            v_fit /= asum * asum;
            const double W = win[i][j] * std::min(reach, 1.0);
            const double var = ci.own_var[j] + v_fit;
            if (!(var > 0)) continue; // a mesh point against other mesh points only: no information
            const double r = Y[i][j] - y_fit;
            if (m_normalised) {
                // r depends on the offsets: +1 for the point's own curve (unless it is its
                // mesh point), -(weight of curve k) * (sum of its tied coefficients) for each k.
                b.assign(nc, 0.0);
                if (ci.tied[j]) b[i] = 1;
                for (const auto& t : terms) b[t.k] -= t.a * t.tied / asum;
                for (std::size_t a = 0; a < nc; ++a) {
                    if (b[a] == 0) continue;
                    g(a) += W * b[a] * r / var;
                    for (std::size_t c = 0; c < nc; ++c) A(a, c) += W * b[a] * b[c] / var;
                }
            }
            sum += W * r * r / var;
            compared += W;
            q.weight += W;
            ++q.npoints;
        }
        if (compared == 0) every_curve_compared = false;
    }
    if (m_normalised) {
        // Profile out the offsets: sum W (r + b.delta)^2 / var + c sum delta_k^2 / norm_var_k
        // is quadratic in delta, its minimum is sum W r^2 / var - g^T A^-1 g. The prior term has
        // HH's factor c, since N S counts each comparison twice; a curve not normalised keeps
        // delta = 0 (its row of A is empty, g_k = 0).
        for (std::size_t k = 0; k < nc; ++k)
            A(k, k) += m_curves[k].norm_var > 0 ? curvature_calibration / m_curves[k].norm_var : 1.0;
        const Eigen::LLT<Eigen::MatrixXd> llt(A);
        if (llt.info() == Eigen::Success) sum -= g.dot(llt.solve(g));
        sum = std::max(sum, 0.0);
    }
    q.ok = q.curves >= 2 && q.weight > 0 && every_curve_compared && q.weight >= m_options.min_overlap * q.admitted;
    q.S = q.weight > 0 ? sum / q.weight : INFINITY;
    return q;
}
void resolve_ec_range(const CollapseProblem& problem, FitSettings& s)
{
    const double emax = problem.max_eps1();
    if (!s.fit_ec) {
        if (!(s.ec > emax))
            throw Failure("ec " + format_number(s.ec) + " is not above the largest eps1 in the fit (" +
                          format_number(emax) + "); leave such curves out with --max-eps or --exclude-eps");
        return;
    }
    const double floor = emax + 1e-9 * std::max(std::abs(emax), 1e-12);
    if (s.ec_min == 0) s.ec_min = floor;
    if (s.ec_max == 0) {
        if (!(emax > 0)) throw Failure("cannot choose an ec range when every eps1 is <= 0; give --ec-min and --ec-max");
        s.ec_max = 2 * emax;
    }
    if (s.ec_min < floor)
        throw Failure("--ec-min " + format_number(s.ec_min) + " is not above the largest eps1 in the fit (" +
                      format_number(emax) + ")");
    if (!(s.ec_max > s.ec_min))
        throw Failure("the ec range is empty (" + format_number(s.ec_min) + " to " + format_number(s.ec_max) + ")");
}

namespace {

std::vector<double> to_vector(const CollapseParams& p, bool fit_ec)
{
    if (fit_ec) return {p.rho, p.nu, p.ec};
    return {p.rho, p.nu};
}

CollapseParams from_vector(const std::vector<double>& x, const FitSettings& s)
{
    return {x[0], x[1], s.fit_ec ? x[2] : s.ec};
}

struct Objective {
    const CollapseProblem* problem;
    const FitSettings* settings;
};

double objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data)
{
    const auto* o = static_cast<const Objective*>(data);
    Quality q = o->problem->quality(from_vector(x, *o->settings));
    return q.ok ? q.S : rejected;
}

double grid_value(double lo, double hi, int n, int k)
{
    return n <= 1 ? (lo + hi) / 2 : lo + (hi - lo) * k / (n - 1);
}

/// ec grid: denser near the data, where Delta changes fastest.
double ec_grid_value(const FitSettings& s, int k)
{
    const double t = (k + 0.5) / s.grid_ec;
    return s.ec_min + (s.ec_max - s.ec_min) * t * t;
}

} // namespace

CollapseParams refine_collapse(const CollapseProblem& problem, const FitSettings& s, const CollapseParams& start,
                               Quality* quality)
{
    const unsigned dim = s.fit_ec ? 3 : 2;
    nlopt::opt opt(nlopt::LN_SBPLX, dim);
    std::vector<double> lower{s.rho_min, s.nu_min}, upper{s.rho_max, s.nu_max};
    std::vector<double> step{(s.rho_max - s.rho_min) / std::max(s.grid_rho - 1, 1),
                             (s.nu_max - s.nu_min) / std::max(s.grid_nu - 1, 1)};
    if (s.fit_ec) {
        lower.push_back(s.ec_min);
        upper.push_back(s.ec_max);
        step.push_back((s.ec_max - s.ec_min) / std::max(s.grid_ec, 1));
    }
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    Objective o{&problem, &s};
    opt.set_min_objective(objective, &o);
    opt.set_xtol_rel(1e-9);
    opt.set_ftol_abs(1e-12);
    opt.set_maxeval(3000);
    std::vector<double> x = to_vector(start, s.fit_ec);
    for (unsigned d = 0; d < dim; ++d) {
        x[d] = std::clamp(x[d], lower[d], upper[d]);
        // Subplex needs a first step that stays inside the box.
        step[d] = std::min(step[d] / 2, std::max(upper[d] - x[d], x[d] - lower[d]));
    }
    opt.set_initial_step(step);
    double f = 0;
    try {
        opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
        // The best point so far is in x: good enough at round-off level.
    } catch (const std::runtime_error& e) {
        throw Failure(std::string("local minimiser failed: ") + e.what());
    }
    CollapseParams p = from_vector(x, s);
    Quality q = problem.quality(p);
    Quality q0 = problem.quality(start);
    if (!(q.ok && (!q0.ok || q.S <= q0.S))) { // never return worse than the start
        p = start;
        q = q0;
    }
    if (quality) *quality = q;
    return p;
}

FitResult fit_collapse(const CollapseProblem& problem, FitSettings s)
{
    if (problem.curve_count() < 2)
        throw Failure("a collapse needs at least two curves (got " + std::to_string(problem.curve_count()) + ")");
    resolve_ec_range(problem, s);
    const int ne = s.fit_ec ? s.grid_ec : 1;
    const long total = static_cast<long>(s.grid_rho) * s.grid_nu * ne;
    std::vector<double> values(total);
#pragma omp parallel for schedule(dynamic, 16) num_threads(std::max(s.threads, 1))
    for (long g = 0; g < total; ++g) {
        const int a = static_cast<int>(g % s.grid_rho), b = static_cast<int>((g / s.grid_rho) % s.grid_nu),
                  e = static_cast<int>(g / (static_cast<long>(s.grid_rho) * s.grid_nu));
        CollapseParams p{grid_value(s.rho_min, s.rho_max, s.grid_rho, a),
                         grid_value(s.nu_min, s.nu_max, s.grid_nu, b), s.fit_ec ? ec_grid_value(s, e) : s.ec};
        Quality q = problem.quality(p);
        values[g] = q.ok ? q.S : rejected;
    }
    std::vector<long> order(total);
    for (long g = 0; g < total; ++g) order[g] = g;
    const long keep = std::min<long>(std::max(s.starts, 1), total);
    std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                      [&](long a, long b) { return values[a] != values[b] ? values[a] < values[b] : a < b; });
    if (!(values[order[0]] < rejected))
        throw Failure("no parameter values in the search box make the curves overlap (fewer than " +
                      format_number(100 * problem.options().min_overlap) +
                      "% of the points compared); check the curves, the x window and --min-delta");
    FitResult best;
    for (long r = 0; r < keep && values[order[r]] < rejected; ++r) {
        const long g = order[r];
        const int a = static_cast<int>(g % s.grid_rho), b = static_cast<int>((g / s.grid_rho) % s.grid_nu),
                  e = static_cast<int>(g / (static_cast<long>(s.grid_rho) * s.grid_nu));
        CollapseParams start{grid_value(s.rho_min, s.rho_max, s.grid_rho, a),
                             grid_value(s.nu_min, s.nu_max, s.grid_nu, b), s.fit_ec ? ec_grid_value(s, e) : s.ec};
        Quality q;
        CollapseParams p = refine_collapse(problem, s, start, &q);
        if (q.ok && q.S < best.q.S) {
            best.p = p;
            best.q = q;
        }
    }
    const char* names[3] = {"rho", "nu", "ec"};
    const std::vector<double> x = to_vector(best.p, s.fit_ec);
    const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
    for (std::size_t d = 0; d < x.size(); ++d) {
        const double tol = 1e-6 * (upper[d] - lower[d]);
        if (x[d] <= lower[d] + tol || x[d] >= upper[d] - tol) {
            if (!best.at_bound.empty()) best.at_bound += ' ';
            best.at_bound.append(names[d]);
        }
    }
    if (s.errors) curvature_errors(problem, s, best);
    return best;
}

namespace {

/// Points per free parameter of the coarse grid each profile value also starts from.
constexpr int profile_grid = 15;

struct ProfileObjective {
    const CollapseProblem* problem;
    const FitSettings* settings;
    int fixed;
    double value;
};

double profile_objective(const std::vector<double>& free, std::vector<double>& /*grad*/, void* data)
{
    const auto* o = static_cast<const ProfileObjective*>(data);
    std::vector<double> x;
    for (std::size_t k = 0, f = 0; k < free.size() + 1; ++k) x.push_back(static_cast<int>(k) == o->fixed ? o->value : free[f++]);
    Quality q = o->problem->quality(from_vector(x, *o->settings));
    return q.ok ? q.S : rejected;
}

struct ProfileReach {
    double below1, above1; ///< distances to where the profile reaches 1 sigma^2 (rise)
    double below2, above2; ///< ... and 4 sigma^2 (4 rise)
    bool closed_below = true, closed_above = true; ///< the 4 sigma^2 level is reached inside the box
};

/// The profile of S over parameter d: S minimised over the other parameters at a fixed
/// value of d. h: the curvature steps (where chi2 rises by about 4 max(1, S_min)).
class Profiler {
public:
    Profiler(const CollapseProblem& problem, const FitSettings& s, int d, const double* h)
        : problem(problem), s(s), d(d), h(h), dim(s.fit_ec ? 3 : 2) {}

    /// The minimum of S at `value` (rejected where nothing passes the safeguard); `free`
    /// holds the other parameters: the start on entry, the optimum found on return.
    double at(double value, std::vector<double>& free) const
    {
        const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
        // Local minimisation of the free parameters at a fixed value of parameter d, from x
        // with initial steps `step`; returns S (rejected when nothing passes the safeguard).
        auto refine = [&](double value, std::vector<double>& x, const std::vector<double>& step) {
            ProfileObjective o{&problem, &s, d, value};
            nlopt::opt opt(nlopt::LN_SBPLX, dim - 1);
            std::vector<double> lo, hi;
            for (int k = 0; k < dim; ++k)
                if (k != d) lo.push_back(lower[k]), hi.push_back(upper[k]);
            opt.set_lower_bounds(lo);
            opt.set_upper_bounds(hi);
            opt.set_initial_step(step);
            opt.set_min_objective(profile_objective, &o);
            opt.set_xtol_rel(1e-7);
            opt.set_maxeval(1500);
            double f = rejected;
            try {
                opt.optimize(x, f);
            } catch (const std::exception&) {
                // Keep the best value seen (NLopt leaves it in x / f).
            }
            return f;
        };
        // The profile at `value`: the better of a refinement from the previous value's optimum
        // (free; walking along the valley) and refinements from the best points of a coarse
        // grid of the free parameters over the box. The walk alone lost the (nu, ec) valley
        // where it bends fast (ec just above the largest eps1): it overstated the profile there
        // and ended the interval early, leaving the truth at -3 to -9 errors (bench-coverage).
        std::vector<double> step, wide;
        for (int k = 0, f = 0; k < dim; ++k) {
            if (k == d) continue;
            free[f] = std::clamp(free[f], lower[k], upper[k]);
            step.push_back(std::max(std::min(h[k] / 2, std::max(upper[k] - free[f], free[f] - lower[k])), 1e-12));
            wide.push_back((upper[k] - lower[k]) / profile_grid);
            ++f;
        }
        double best = refine(value, free, step);
        // Grid cell g's centre in the free parameters.
        std::vector<double> x(dim - 1), unused;
        auto cell_centre = [&](int g) {
            for (int k = 0, f = 0; k < dim; ++k) {
                if (k == d) continue;
                x[f++] = lower[k] + (upper[k] - lower[k]) * (g % profile_grid + 0.5) / profile_grid;
                g /= profile_grid;
            }
        };
        int cells = 1;
        for (int k = 1; k < dim; ++k) cells *= profile_grid;
        std::vector<std::pair<double, int>> grid;
        ProfileObjective o{&problem, &s, d, value};
        for (int g = 0; g < cells; ++g) {
            cell_centre(g);
            grid.emplace_back(profile_objective(x, unused, &o), g);
        }
        const int starts = std::min(2, cells);
        std::partial_sort(grid.begin(), grid.begin() + starts, grid.end());
        for (int r = 0; r < starts && grid[r].first < rejected; ++r) {
            cell_centre(grid[r].second);
            const double f = refine(value, x, wide);
            if (f < best) best = f, free = x;
        }
        return best;
    }

private:
    const CollapseProblem& problem;
    const FitSettings& s;
    int d;
    const double* h;
    int dim;
};

/// Distances from x0 to the ends of the intervals where the profile of chi2 = N (S - S_min)
/// over parameter d (the other parameters minimised at each value) stays below `rise`
/// (one sigma) and 4 rise (two sigma), bounded by the search box. h: the curvature steps
/// (where chi2 rises by about 4 max(1, S_min)). Each side is walked outwards from x0,
/// every minimisation starting from the previous value's optimum with steps h: along a
/// curved valley (nu against ec) the others move far, and restarting from x0 with small
/// steps stuck on S's jumps and overstated chi2.
ProfileReach profile_interval(const CollapseProblem& problem, const FitSettings& s, const std::vector<double>& x0,
                              int d, const double* h, double N, double S0, double rise)
{
    const int dim = static_cast<int>(x0.size());
    const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
    const Profiler profiler(problem, s, d, h);
    auto profile = [&](double value, std::vector<double>& free) {
        const double best = profiler.at(value, free);
        return best < rejected ? N * (best - S0) : INFINITY;
    };
    // width[side][k]: the distance to where the profile first reaches (k + 1)^2 rise.
    double width[2][2];
    bool closed[2] = {false, false};
    for (int side = 0; side < 2; ++side) {
        const double dir = side ? 1 : -1, edge = side ? upper[d] : lower[d];
        double prev = x0[d], prev_f = 0, step = h[d] / 4;
        std::vector<double> free;
        for (int k = 0; k < dim; ++k)
            if (k != d) free.push_back(x0[k]);
        width[side][0] = width[side][1] = std::abs(edge - x0[d]);
        int reached = 0; // levels crossed so far
        bool wall = false;  // the overlap safeguard failed before the two-sigma level
        for (int it = 0; it < 60 && reached < 2; ++it) {
            double v = prev + dir * step;
            const bool last = dir > 0 ? v >= edge : v <= edge;
            if (last) v = edge;
            std::vector<double> tried = free;
            const double f = profile(v, tried);
            if (!std::isfinite(f)) {
                // No parameters at v make the curves overlap: the edge of what can be
                // compared, like the box's edge, not a rise of chi2. A minimum against it
                // is no determination (the safeguard's edge depends on the scales and
                // stages alone, not on the values), so this side stays open.
                for (; reached < 2; ++reached) width[side][reached] = std::abs(prev - x0[d]);
                wall = true;
                break;
            }
            free = tried; // continue along the valley
            for (; reached < 2; ++reached) {
                const double level = (reached + 1) * (reached + 1) * rise;
                if (f < level) break;
                const double t = std::isfinite(f) ? std::clamp((level - prev_f) / (f - prev_f), 0.0, 1.0) : 0;
                width[side][reached] = std::abs(prev + (v - prev) * t - x0[d]);
            }
            if (last) break;
            prev = v, prev_f = std::max(f, 0.0);
            step *= 1.5;
        }
        closed[side] = reached == 2 && !wall;
    }
    return {width[0][0], width[1][0], width[0][1], width[1][1], closed[0], closed[1]};
}

} // namespace

void curvature_errors(const CollapseProblem& problem, const FitSettings& s, FitResult& fit)
{
    const int dim = s.fit_ec ? 3 : 2;
    const std::vector<double> x0 = to_vector(fit.p, s.fit_ec);
    judge_fit(fit, dim);
    const double N = fit.q.weight;
    const double S0 = fit.q.S;
    const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
    // chi2 relative to the minimum; a point that fails the safeguard counts as very far.
    auto chi2 = [&](const std::vector<double>& x) {
        Quality q = problem.quality(from_vector(x, s));
        return q.ok ? N * (q.S - S0) : INFINITY;
    };
    // S jumps where a bracketing pair changes (the line through the other curves' points
    // is a least-squares fit, not an interpolation), so derivatives at the minimum itself
    // mean little. Instead: per parameter, the step h where chi2 rises by about
    // `reach` = 4 max(1, S_min) on average over both sides (the two-sigma contour of the
    // inflated errors), then a least-squares quadratic through chi2 on a grid of offsets
    // {-1, -1/2, 0, 1/2, 1} h in every direction; its Hessian is H.
    // The Birge factor: S per degree of freedom where it exceeds 1 (a misfit widens the errors).
    const double scale = fit.birge * fit.birge;
    const double reach = 4 * scale;
    double h[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
        const double room = std::min(x0[d] - lower[d], upper[d] - x0[d]);
        double step = std::max(1e-6 * std::abs(x0[d]), 1e-9);
        if (room > 0) step = std::min(step, room / 2);
        for (int it = 0; it < 80; ++it) {
            std::vector<double> xp = x0, xm = x0;
            xp[d] += step;
            xm[d] -= step;
            const double rise = (chi2(xp) + chi2(xm)) / 2;
            if (rise >= reach || (room > 0 && 1.5 * step > room)) break;
            step *= 1.5;
        }
        if (room > 0) step = std::min(step, room);
        h[d] = step;
    }
    // Quadratic model in t = offset / h: c + sum g_a t_a + 1/2 sum_ab A_ab t_a t_b, fitted
    // by least squares (normal equations, Cholesky).
    const int nq = 1 + dim + dim * (dim + 1) / 2;
    Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(nq, nq);
    Eigen::VectorXd Atb = Eigen::VectorXd::Zero(nq), basis(nq);
    const double grid[5] = {-1, -0.5, 0, 0.5, 1};
    int count = 1;
    for (int d = 0; d < dim; ++d) count *= 5;
    int used = 0;
    for (int g = 0; g < count; ++g) {
        double t[3] = {0, 0, 0};
        for (int d = 0, r = g; d < dim; ++d, r /= 5) t[d] = grid[r % 5];
        std::vector<double> x = x0;
        for (int d = 0; d < dim; ++d) x[d] += t[d] * h[d];
        const double f = chi2(x);
        if (!std::isfinite(f)) continue;
        int k = 0;
        basis(k++) = 1;
        for (int a = 0; a < dim; ++a) basis(k++) = t[a];
        for (int a = 0; a < dim; ++a)
            for (int b = 0; b <= a; ++b) basis(k++) = a == b ? t[a] * t[a] / 2 : t[a] * t[b];
        AtA.noalias() += basis * basis.transpose();
        Atb.noalias() += f * basis;
        ++used;
    }
    bool solved = false;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
    if (used >= 2 * nq) {
        const Eigen::LLT<Eigen::MatrixXd> normal(AtA);
        if (normal.info() == Eigen::Success) {
            const Eigen::VectorXd coef = normal.solve(Atb);
            solved = coef.allFinite();
            int k = 1 + dim;
            for (int a = 0; a < dim; ++a)
                for (int b = 0; b <= a; ++b) // back from t to parameter units
                    H(a, b) = H(b, a) = coef(k++) / (h[a] * h[b]);
        }
    }
    // The covariance needs H positive definite: its Cholesky factor must exist.
    Eigen::MatrixXd inv;
    if (solved && H.allFinite()) {
        const Eigen::LLT<Eigen::MatrixXd> llt(H);
        if (llt.info() == Eigen::Success) {
            inv = llt.solve(Eigen::MatrixXd::Identity(dim, dim));
            solved = inv.allFinite() && (inv.diagonal().array() > 0).all();
        } else {
            solved = false;
        }
    } else {
        solved = false;
    }
    // With ec fitted the (nu, ec) valley is curved (L* = xi0 Delta^-nu trades nu against ec),
    // so the local quadratic understates how far it reaches: the profile instead. Its
    // intervals are lopsided where the optimum lies near an edge of the box (ec just above
    // the largest eps1), and it may flatten beyond one sigma (a shelf reaching the truth):
    // on make bench-coverage's planted families the one-sigma half width left the truth at
    // -3 to -9 errors in such fits, while the profile at the truth had risen by only
    // 1.4-4.7 sigma^2 (docs/scaling.md).
    fit.hessian = solved && !s.profile_errors && !s.fit_ec;
    std::vector<double> err(dim);
    for (int k = 0; k < 2; ++k) fit.interval_lo[k] = fit.interval_hi[k] = {0, 0, 0};
    auto set_interval = [&fit](int k, int d, double lo, double hi) {
        constexpr double CollapseParams::*field[3] = {&CollapseParams::rho, &CollapseParams::nu, &CollapseParams::ec};
        fit.interval_lo[k].*field[d] = lo;
        fit.interval_hi[k].*field[d] = hi;
    };
    std::vector<ProfileReach> reach_of(dim);
    std::vector<char> profiled(dim, 0);
    for (int d = 0; d < dim; ++d) {
        if (fit.hessian) {
            err[d] = std::sqrt(curvature_calibration * 2 * scale * inv(d, d));
            for (int k = 0; k < 2; ++k) set_interval(k, d, x0[d] - (k + 1) * err[d], x0[d] + (k + 1) * err[d]);
        } else { // no usable curvature (a curved or flat valley): the profile of chi2
            const ProfileReach r = profile_interval(problem, s, x0, d, h, N, S0, scale * curvature_calibration);
            reach_of[d] = r;
            profiled[d] = 1;
            // A Gaussian-equivalent error: the half width of the one-sigma interval, or half
            // that of the two-sigma interval where the profile is flatter than a parabola
            // beyond one sigma (a shelf), so that two errors reach the two-sigma interval.
            err[d] = std::max((r.below1 + r.above1) / 2, (r.below2 + r.above2) / 4);
            set_interval(0, d, x0[d] - r.below1, x0[d] + r.above1);
            set_interval(1, d, x0[d] - r.below2, x0[d] + r.above2);
        }
    }
    // Which sides of each parameter the data bound. A side is open when the minimum lies on
    // that edge of the box, when chi2 at that edge (the other parameters at the optimum) has
    // not risen beyond what the noise of S alone gives (on curves without a crossover S is
    // a random function of nu whose values scatter by sqrt(2/N), so chi2 by sqrt(2N): a rise
    // below c B (1 + 3 sqrt(2N)), B the Birge factor squared, does not tell the edge from the
    // optimum), or when the profile of chi2 does not reach the two-sigma level 4 c B before
    // the edge. One side open: a one-sided two-sigma limit from the other side's profile
    // (FitResult::bound); both open: not determined at all (fit.unconstrained).
    const char* names[3] = {"rho", "nu", "ec"};
    const double flat = curvature_calibration * scale * (1 + 3 * std::sqrt(2 * N));
    fit.unconstrained.clear();
    for (int d = 0; d < dim; ++d) {
        const bool pinned = (" " + fit.at_bound + " ").find(std::string(" ") + names[d] + " ") != std::string::npos;
        const double tol = 1e-6 * (upper[d] - lower[d]);
        bool open[2];
        for (int side = 0; side < 2; ++side) {
            const double edge = side ? upper[d] : lower[d];
            open[side] = pinned && std::abs(x0[d] - edge) <= tol;
            std::vector<double> x = x0;
            x[d] = edge;
            if (std::abs(x0[d] - edge) > tol && chi2(x) < flat) open[side] = true;
        }
        // The overlap safeguard failing within two errors of the optimum (the others
        // there): the minimum may lean on the edge of what can be compared; the profile
        // (the others free) tells.
        bool near_wall = false;
        for (double sgn : {-1.0, 1.0}) {
            std::vector<double> x = x0;
            x[d] = std::clamp(x0[d] + sgn * 2 * err[d], lower[d], upper[d]);
            if (!std::isfinite(chi2(x))) near_wall = true;
        }
        if ((open[0] || open[1] || pinned || near_wall) && !profiled[d]) {
            // The curvature's two-sigma interval is no evidence near an edge: the profile.
            reach_of[d] = profile_interval(problem, s, x0, d, h, N, S0, scale * curvature_calibration);
            profiled[d] = 1;
        }
        if (profiled[d]) {
            open[0] = open[0] || !reach_of[d].closed_below;
            open[1] = open[1] || !reach_of[d].closed_above;
        } else {
            open[0] = open[0] || x0[d] - 2 * err[d] < lower[d];
            open[1] = open[1] || x0[d] + 2 * err[d] > upper[d];
        }
        Bound& bd = fit.bound[d];
        bd = {};
        if (open[0] && open[1]) {
            bd.side = Bound::none;
            if (!fit.unconstrained.empty()) fit.unconstrained += ' ';
            fit.unconstrained += names[d];
        } else if (open[1]) {
            bd.side = Bound::lower;
            bd.value = x0[d] - (profiled[d] ? reach_of[d].below2 : 2 * err[d]);
        } else if (open[0]) {
            bd.side = Bound::upper;
            bd.value = x0[d] + (profiled[d] ? reach_of[d].above2 : 2 * err[d]);
        }
    }
    fit.err = {err[0], err[1], s.fit_ec ? err[2] : 0.0};
    widen_unconstrained(fit, s);
}

void judge_fit(FitResult& fit, int parameters)
{
    // N S counts each comparison about twice (c = 2): N S / c is the chi2 of N / c
    // independent terms, of which the fit used `parameters`.
    const double chi2 = fit.q.weight * fit.q.S / curvature_calibration;
    fit.dof = fit.q.weight / curvature_calibration - parameters;
    if (!(fit.dof > 0)) { // as many parameters as comparisons: nothing to judge by (verdict "none")
        fit.dof = fit.quality_per_dof = fit.reject_level = 0;
        fit.rejected = false;
        fit.birge = 1;
        return;
    }
    fit.quality_per_dof = chi2 / fit.dof;
    fit.reject_level = 1 + reject_sigmas * std::sqrt(2 / fit.dof);
    fit.rejected = !(fit.quality_per_dof <= fit.reject_level);
    fit.birge = std::sqrt(std::max(1.0, fit.quality_per_dof));
}

void widen_unconstrained(FitResult& fit, const FitSettings& s)
{
    // An unconstrained parameter may lie anywhere in the box: so do its intervals.
    auto widen = [&](const char* name, double CollapseParams::*field, double lo, double hi) {
        const std::string& u = fit.unconstrained;
        const std::string n = name;
        for (std::size_t at = u.find(n); at != std::string::npos; at = u.find(n, at + 1))
            if ((at == 0 || u[at - 1] == ' ') && (at + n.size() == u.size() || u[at + n.size()] == ' ')) {
                fit.err.*field = std::max(fit.err.*field, (hi - lo) / std::sqrt(12.0));
                for (int k = 0; k < 2; ++k) fit.interval_lo[k].*field = lo, fit.interval_hi[k].*field = hi;
            }
    };
    widen("rho", &CollapseParams::rho, s.rho_min, s.rho_max);
    widen("nu", &CollapseParams::nu, s.nu_min, s.nu_max);
    if (s.fit_ec) widen("ec", &CollapseParams::ec, s.ec_min, s.ec_max);
    // A one-sided limit: the interval runs from the bound to the open edge, and the error
    // is half the distance from the optimum to the bound (the bound is a two-sigma one).
    constexpr double CollapseParams::*field[3] = {&CollapseParams::rho, &CollapseParams::nu, &CollapseParams::ec};
    const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
    for (int d = 0; d < (s.fit_ec ? 3 : 2); ++d) {
        const Bound& b = fit.bound[d];
        if (b.side != Bound::lower && b.side != Bound::upper) continue;
        const double x0 = fit.p.*field[d], half = std::abs(x0 - b.value) / 2;
        fit.err.*field[d] = half;
        if (b.side == Bound::lower) {
            fit.interval_lo[1].*field[d] = b.value, fit.interval_hi[1].*field[d] = upper[d];
            fit.interval_lo[0].*field[d] = x0 - half, fit.interval_hi[0].*field[d] = upper[d];
        } else {
            fit.interval_lo[1].*field[d] = lower[d], fit.interval_hi[1].*field[d] = b.value;
            fit.interval_lo[0].*field[d] = lower[d], fit.interval_hi[0].*field[d] = x0 + half;
        }
    }
}

std::vector<ProfileRow> profile_scan(const CollapseProblem& problem, const FitSettings& s, const FitResult& fit, int d,
                                     std::vector<double> values)
{
    const int dim = s.fit_ec ? 3 : 2;
    const double lower[3] = {s.rho_min, s.nu_min, s.ec_min}, upper[3] = {s.rho_max, s.nu_max, s.ec_max};
    const double h[3] = {(upper[0] - lower[0]) / std::max(s.grid_rho - 1, 1),
                         (upper[1] - lower[1]) / std::max(s.grid_nu - 1, 1),
                         (upper[2] - lower[2]) / std::max(s.grid_ec, 1)};
    const Profiler profiler(problem, s, d, h);
    const std::vector<double> x0 = to_vector(fit.p, s.fit_ec);
    std::sort(values.begin(), values.end());
    const int points = static_cast<int>(values.size());
    std::vector<ProfileRow> rows(points);
    // From the value nearest the optimum outwards on each side, every minimisation
    // starting from its neighbour's optimum (following the valley).
    const int centre = static_cast<int>(std::lower_bound(values.begin(), values.end(), x0[d]) - values.begin());
    for (int dir : {-1, 1}) {
        std::vector<double> free;
        for (int k = 0; k < dim; ++k)
            if (k != d) free.push_back(x0[k]);
        for (int i = dir < 0 ? centre - 1 : centre; i >= 0 && i < points; i += dir) {
            const double v = values[i];
            std::vector<double> tried = free;
            const double S = profiler.at(v, tried);
            ProfileRow& r = rows[i];
            r.value = v;
            r.ok = S < rejected;
            r.S = r.ok ? S : INFINITY;
            std::vector<double> x;
            for (int k = 0, f = 0; k < dim; ++k) x.push_back(k == d ? v : tried[f++]);
            r.p = from_vector(x, s);
            if (r.ok) free = tried;
        }
    }
    return rows;
}

std::vector<CollapsedPoint> collapsed_points(const CurveSet& fitted, const std::vector<Curve>& excluded,
                                             const CollapseParams& p, const CollapseOptions& options)
{
    std::vector<CollapsedPoint> out;
    auto add = [&](const Curve& c, bool in_fit) {
        const double delta = (p.ec - c.eps1) / p.ec;
        if (!(delta > 0)) return;
        const bool curve_used = in_fit && delta >= options.min_delta;
        for (const auto& pt : c.points) {
            const double x = pt.L * std::pow(delta, p.nu), f = std::pow(pt.L, p.rho);
            const bool used = curve_used && x >= options.x_min && x <= options.x_max;
            out.push_back({c.eps1, delta, x, pt.y * f, pt.yerr * f, used});
        }
    };
    for (const auto& c : fitted.curves) add(c, true);
    for (const auto& c : excluded) add(c, false);
    std::stable_sort(out.begin(), out.end(), [](const CollapsedPoint& a, const CollapsedPoint& b) {
        return a.eps1 != b.eps1 ? a.eps1 < b.eps1 : a.x < b.x;
    });
    return out;
}

} // namespace gran::scaling

#include "io/numbers.hpp"
#include "io/table.hpp"

namespace gran::scaling {

std::string append_determination(std::vector<std::pair<std::string, std::string>>& meta, const FitResult& fit,
                                 bool fit_ec, bool intervals, bool bounds)
{
    const char* names[3] = {"rho", "nu", "ec"};
    const int np = fit_ec ? 3 : 2;
    if (intervals)
        // Lopsided where the valley is (the err column is their Gaussian equivalent).
        for (int k = 0; k < 2; ++k) {
            std::string text;
            const double lo[3] = {fit.interval_lo[k].rho, fit.interval_lo[k].nu, fit.interval_lo[k].ec};
            const double hi[3] = {fit.interval_hi[k].rho, fit.interval_hi[k].nu, fit.interval_hi[k].ec};
            for (int d = 0; d < np; ++d)
                text += std::string(text.empty() ? "" : " ") + names[d] + " " + cli::format_number(lo[d]) + " " +
                        cli::format_number(hi[d]);
            meta.emplace_back(k == 0 ? "interval-1sigma" : "interval-2sigma", text);
        }
    // A minimum on the edge of the search box is no minimum: say so in the output.
    if (!fit.at_bound.empty()) meta.emplace_back("at-bound", fit.at_bound);
    // A parameter the data bound on one side only is a limit, never a value with an error.
    std::string bounded;
    if (bounds)
        for (int d = 0; d < np; ++d) {
            const Bound& b = fit.bound[d];
            if (b.side == Bound::determined) continue;
            std::string text = std::string(names[d]) + " ";
            if (b.side == Bound::none) text += "none";
            else text += std::string(b.side == Bound::lower ? "lower " : "upper ") + cli::format_number(b.value);
            meta.emplace_back("bound", text);
            if (b.side != Bound::none) bounded += std::string(bounded.empty() ? "" : " ") + names[d];
        }
    // An exponent the data do not bound is reported as such, never as a small error.
    if (!fit.unconstrained.empty()) meta.emplace_back("unconstrained", fit.unconstrained);
    return bounded;
}

void write_collapse_report(std::ostream& out, const FitResult& fit, bool fit_ec,
                           const std::vector<std::pair<std::string, std::string>>& meta)
{
    std::string text;
    for (const auto& [k, v] : meta) text += "# " + k + " " + v + "\n";
    text += "# param value err\n";
    auto row = [&](const char* name, double value, double err) {
        if (!std::isfinite(value) || !std::isfinite(err))
            throw Failure(std::string("the ") + name + " estimate is not finite");
        text += name;
        text += ' ';
        io::append_number(text, value);
        text += ' ';
        io::append_number(text, err);
        text += '\n';
    };
    const double N = fit.q.weight;
    row("rho", fit.p.rho, fit.err.rho);
    row("nu", fit.p.nu, fit.err.nu);
    row("ec", fit.p.ec, fit_ec ? fit.err.ec : 0.0);
    row("quality", fit.q.S, std::sqrt(2 / N));
    row("npoints", static_cast<double>(fit.q.npoints), 0);
    row("ncurves", static_cast<double>(fit.q.curves), 0);
    // The verdict's numbers: chi2 / dof and its standard deviation for a good collapse.
    row("dof", fit.dof, 0);
    row("quality_per_dof", fit.quality_per_dof, fit.dof > 0 ? std::sqrt(2 / fit.dof) : 0.0);
    out << text;
}

void write_collapsed(std::ostream& out, const std::vector<CollapsedPoint>& points)
{
    io::TableWriter w(out, {"eps1", "delta", "x", "y", "yerr", "used"});
    for (const auto& p : points) w.row({p.eps1, p.delta, p.x, p.y, p.yerr, p.used ? 1.0 : 0.0});
    w.finish();
}

void write_profiles(std::ostream& out, const CollapseProblem& problem, const FitSettings& settings,
                    const FitResult& fit)
{
    const char* names[3] = {"rho", "nu", "ec"};
    const double unit = 2 * fit.birge * fit.birge;
    std::string text = "# quality_min " + cli::format_number(fit.q.S) + " weight " +
                       cli::format_number(fit.q.weight) + " unit " + cli::format_number(unit) + "\n";
    for (int d = 0; d < (settings.fit_ec ? 3 : 2); ++d) {
        if (d > 0) text += "\n\n";
        text += std::string("# profile ") + names[d] + "\n# value quality chi2 rho nu ec\n";
        const double lo[3] = {settings.rho_min, settings.nu_min, settings.ec_min},
                     hi[3] = {settings.rho_max, settings.nu_max, settings.ec_max};
        const double x0[3] = {fit.p.rho, fit.p.nu, fit.p.ec}, err[3] = {fit.err.rho, fit.err.nu, fit.err.ec};
        std::vector<double> values;
        for (int i = 0; i <= 100; ++i) values.push_back(lo[d] + (hi[d] - lo[d]) * i / 100);
        for (int i = 0; i < 80; ++i) {
            const double v = x0[d] + err[d] * 8 * (2 * (i + 0.5) / 80 - 1);
            if (v > lo[d] && v < hi[d]) values.push_back(v);
        }
        for (const auto& r : profile_scan(problem, settings, fit, d, values)) {
            if (!r.ok) continue;
            const double chi2 = std::max(fit.q.weight * (r.S - fit.q.S) / unit, 0.0);
            for (double v : {r.value, r.S, chi2, r.p.rho, r.p.nu, r.p.ec}) {
                io::append_number(text, v);
                text += ' ';
            }
            text.back() = '\n';
        }
    }
    out << text;
}

} // namespace gran::scaling
