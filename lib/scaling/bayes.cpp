#include "scaling/bayes.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <nlopt.hpp>
#include <vector>

#include "core/error.hpp"

namespace gran::scaling {

namespace {

struct Scaled {
    std::vector<double> X, Y, s2;
    std::size_t curves = 0;
};

Scaled scale_points(const CurveSet& set, const CollapseOptions& o, const CollapseParams& p)
{
    Scaled out;
    const double ln_xmin = o.x_min > 0 ? std::log(o.x_min) : -INFINITY, ln_xmax = std::log(o.x_max);
    for (const auto& c : set.curves) {
        const double delta = (p.ec - c.eps1) / p.ec;
        if (!(delta > 0) || delta < o.min_delta) continue;
        std::size_t kept = 0;
        for (const auto& pt : c.points) {
            const double X = std::log(pt.L) + p.nu * std::log(delta);
            if (X < ln_xmin || X > ln_xmax) continue;
            const double s = pt.yerr / pt.y;
            out.X.push_back(X);
            out.Y.push_back(std::log(pt.y) + p.rho * std::log(pt.L));
            out.s2.push_back(s * s);
            ++kept;
        }
        if (kept > 0) ++out.curves;
    }
    return out;
}

/// -log p of the points under the Gaussian process (see bayes.hpp).
double nll_of(const Scaled& d, const double ln_theta[3])
{
    const std::size_t n = d.X.size();
    if (d.curves < 2 || n < 3) return INFINITY;
    const double a = std::exp(ln_theta[0]), l = std::exp(ln_theta[1]), c = std::exp(ln_theta[2]);
    Eigen::MatrixXd C(n, n);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            const double u = (d.X[i] - d.X[j]) / l;
            C(i, j) = C(j, i) = a * std::exp(-0.5 * u * u) + c;
        }
        C(i, i) = a + c + d.s2[i];
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(C);
    if (llt.info() != Eigen::Success) return INFINITY;
    const Eigen::Map<const Eigen::VectorXd> Y(d.Y.data(), static_cast<Eigen::Index>(n));
    const Eigen::VectorXd z = llt.matrixL().solve(Y);
    const double log_det = 2 * llt.matrixLLT().diagonal().array().log().sum();
    const double v = 0.5 * z.squaredNorm() + 0.5 * log_det + 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
    return std::isfinite(v) ? v : INFINITY;
}

/// The parameter vector: rho, nu, [ec], ln theta0..2.
struct Layout {
    bool fit_ec;
    int dim() const { return fit_ec ? 6 : 5; }
    int ne() const { return fit_ec ? 3 : 2; }
    CollapseParams params(const std::vector<double>& x, double ec) const { return {x[0], x[1], fit_ec ? x[2] : ec}; }
    const double* theta(const std::vector<double>& x) const { return x.data() + ne(); }
};

struct Problem {
    const CurveSet* set;
    const CollapseOptions* options;
    const FitSettings* s;
    Layout layout;
    double operator()(const std::vector<double>& x) const
    {
        const CollapseParams p = layout.params(x, s->ec);
        if (!(p.ec > 0)) return INFINITY;
        return nll_of(scale_points(*set, *options, p), layout.theta(x));
    }
};

constexpr double rejected = 1e30;

double objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data)
{
    const double v = (*static_cast<const Problem*>(data))(x);
    return std::isfinite(v) ? v : rejected;
}

} // namespace

double bayes_nll(const CurveSet& set, const CollapseOptions& options, const CollapseParams& p, const double ln_theta[3])
{
    return nll_of(scale_points(set, options, p), ln_theta);
}

BayesResult bayes_collapse(const CurveSet& set, const CollapseOptions& options, BayesSettings settings)
{
    FitSettings& s = settings.fit;
    // The Houdayer-Hartmann fit: a start for the exponents, and its checks of the input.
    CollapseProblem hh(set, options);
    resolve_ec_range(hh, s);
    const FitResult start = fit_collapse(hh, s);

    const Layout layout{s.fit_ec};
    const int dim = layout.dim(), ne = layout.ne();
    Problem problem{&set, &options, &s, layout};
    std::vector<double> x{start.p.rho, start.p.nu};
    if (s.fit_ec) x.push_back(start.p.ec);
    // Kernel start: the variance of Y about its mean, a length of a quarter of the X range,
    // and a constant term of the squared mean (the master curve's level).
    {
        const Scaled d = scale_points(set, options, start.p);
        double m = 0, v = 0;
        for (double y : d.Y) m += y;
        m /= static_cast<double>(d.Y.size());
        for (double y : d.Y) v += (y - m) * (y - m);
        v /= static_cast<double>(d.Y.size());
        const auto [lo, hi] = std::minmax_element(d.X.begin(), d.X.end());
        x.push_back(std::log(std::max(v, 1e-6)));
        x.push_back(std::log(std::max((*hi - *lo) / 4, 1e-3)));
        x.push_back(std::log(std::max(m * m + v, 1e-6)));
    }
    std::vector<double> lower{s.rho_min, s.nu_min}, upper{s.rho_max, s.nu_max};
    if (s.fit_ec) lower.push_back(s.ec_min), upper.push_back(s.ec_max);
    for (int k = 0; k < 3; ++k) lower.push_back(-25), upper.push_back(15);
    std::vector<double> step{0.02 * (s.rho_max - s.rho_min), 0.02 * (s.nu_max - s.nu_min)};
    if (s.fit_ec) step.push_back(0.05 * (s.ec_max - s.ec_min));
    for (int k = 0; k < 3; ++k) step.push_back(0.5);
    for (int d = 0; d < dim; ++d) {
        x[d] = std::clamp(x[d], lower[d], upper[d]);
        step[d] = std::min(step[d], std::max(upper[d] - x[d], x[d] - lower[d]) / 2);
    }
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(dim));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_initial_step(step);
    opt.set_min_objective(objective, &problem);
    opt.set_xtol_rel(1e-8);
    opt.set_ftol_abs(1e-9);
    opt.set_maxeval(6000);
    double f = 0;
    // Two rounds: Subplex restarted from its own optimum escapes the odd shallow stop.
    for (int round = 0; round < 2; ++round) {
        try {
            opt.optimize(x, f);
        } catch (const nlopt::roundoff_limited&) {
            // The best point so far is in x.
        } catch (const std::runtime_error& e) {
            throw Failure(std::string("local minimiser failed: ") + e.what());
        }
    }
    f = problem(x);
    if (!std::isfinite(f)) throw Failure("the Gaussian-process likelihood cannot be evaluated at the optimum");

    BayesResult r;
    r.p = layout.params(x, s.ec);
    for (int k = 0; k < 3; ++k) r.theta[k] = std::exp(x[ne + k]);
    r.nll = f;
    {
        const Scaled d = scale_points(set, options, r.p);
        r.npoints = d.X.size();
        r.curves = d.curves;
    }
    // Laplace approximation: the Hessian of -log p by central differences, steps a small
    // fraction of each parameter's natural scale, kept inside the box.
    std::vector<double> h(dim);
    h[0] = 1e-3;
    h[1] = 1e-3 * std::max(1.0, std::abs(x[1]));
    if (s.fit_ec) h[2] = 1e-4 * (s.ec_max - s.ec_min);
    for (int k = 0; k < 3; ++k) h[ne + k] = 1e-2;
    for (int d = 0; d < dim; ++d) h[d] = std::min(h[d], 0.5 * std::max(std::min(x[d] - lower[d], upper[d] - x[d]), 1e-12));
    auto at = [&](int a, double da, int b, double db) {
        std::vector<double> y = x;
        y[a] += da;
        y[b] += db;
        return problem(y);
    };
    Eigen::MatrixXd H(dim, dim);
    for (int a = 0; a < dim; ++a) {
        H(a, a) = (at(a, h[a], a, 0) - 2 * f + at(a, -h[a], a, 0)) / (h[a] * h[a]);
        for (int b = 0; b < a; ++b)
            H(a, b) = H(b, a) = (at(a, h[a], b, h[b]) - at(a, h[a], b, -h[b]) - at(a, -h[a], b, h[b]) +
                                 at(a, -h[a], b, -h[b])) / (4 * h[a] * h[b]);
    }
    double err[3] = {0, 0, 0};
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    r.hessian = H.allFinite() && llt.info() == Eigen::Success;
    if (r.hessian) {
        const Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(dim, dim));
        for (int d = 0; d < ne; ++d) err[d] = std::sqrt(std::max(cov(d, d), 0.0));
    } else {
        // No positive-definite curvature: the conditional errors (others fixed) where the
        // curvature is positive, the box otherwise (flagged below as unconstrained).
        for (int d = 0; d < ne; ++d) err[d] = H(d, d) > 0 ? 1 / std::sqrt(H(d, d)) : INFINITY;
    }
    // Unconstrained: -log p within 1/2 of the optimum at an edge of the box (others fixed).
    const char* names[3] = {"rho", "nu", "ec"};
    for (int d = 0; d < ne; ++d) {
        bool open = !std::isfinite(err[d]);
        for (double edge : {lower[d], upper[d]}) {
            if (x[d] == edge) continue;
            std::vector<double> y = x;
            y[d] = edge;
            if (problem(y) - f < 0.5) open = true;
        }
        const double tol = 1e-6 * (upper[d] - lower[d]);
        if (x[d] <= lower[d] + tol || x[d] >= upper[d] - tol) { // no minimum inside the box
            if (!r.at_bound.empty()) r.at_bound += ' ';
            r.at_bound += names[d];
            open = true;
        }
        if (!open) continue;
        err[d] = std::isfinite(err[d]) ? err[d] : 0;
        if (!r.unconstrained.empty()) r.unconstrained += ' ';
        r.unconstrained += names[d];
    }
    FitResult widened;
    widened.err = {err[0], err[1], s.fit_ec ? err[2] : 0.0};
    widened.unconstrained = r.unconstrained;
    widen_unconstrained(widened, s);
    r.err = widened.err;
    return r;
}

FitResult bayes_fit_result(const CollapseProblem& problem, const CurveSet& set, FitSettings settings)
{
    BayesSettings b;
    b.fit = settings;
    const BayesResult r = bayes_collapse(set, problem.options(), b);
    FitResult out;
    out.p = r.p;
    out.err = r.err;
    out.q = problem.quality(r.p);
    out.hessian = r.hessian;
    out.at_bound = r.at_bound;
    out.unconstrained = r.unconstrained;
    return out;
}

} // namespace gran::scaling
