// Bayesian scaling analysis (K. Harada, Phys. Rev. E 84, 056704 (2011)): the master
// curve is a Gaussian process, and the exponents maximise the marginal likelihood of
// the collapsed points; their errors come from the curvature of the log posterior
// (Laplace approximation, flat priors inside the search box).
#pragma once
#include <cstddef>
#include <string>

#include "scaling/collapse.hpp"
#include "scaling/curves.hpp"

namespace gran::scaling {

struct BayesSettings {
    FitSettings fit;   ///< the search box, ec fixed or fitted (as for fit_collapse)
};

struct BayesResult {
    CollapseParams p, err;
    /// Kernel k(a, b) = theta0 exp(-(a - b)^2 / (2 theta1^2)) + theta2 in X = ln(L Delta^nu).
    double theta[3] = {0, 0, 0};
    double nll = 0;               ///< -log likelihood at the optimum
    std::size_t npoints = 0, curves = 0;
    bool hessian = true;          ///< false when the Laplace covariance was not positive definite
    std::string unconstrained;    ///< parameters the data do not bound (see widen_unconstrained)
    std::string at_bound;
};

/// Points X = ln(L Delta^nu), Y = ln(y L^rho) with standard errors s = yerr / y of every
/// curve with Delta >= options.min_delta (and X inside the x window). The likelihood is
///   -log p(Y | rho, nu, ec, theta) = 1/2 Y^T C^-1 Y + 1/2 log det C + n/2 log 2 pi,
///   C_ij = k(X_i, X_j) + s_i^2 delta_ij,
/// maximised over the exponents and theta (NLopt Subplex, started from the
/// Houdayer-Hartmann fit). Errors: the square roots of the diagonal of the inverse
/// Hessian of -log p over (rho, nu, [ec], ln theta) (Eigen LLT), by central differences.
/// A parameter whose -log p rises by less than 1/2 up to an edge of the search box (the
/// others at the optimum), or whose optimum lies on the edge of the box, is unconstrained,
/// with error (upper - lower)/sqrt(12).
/// Throws Failure as fit_collapse does.
BayesResult bayes_collapse(const CurveSet& set, const CollapseOptions& options, BayesSettings settings);

/// bayes_collapse as a FitResult for the contract's report: the exponents and their
/// posterior errors, the Houdayer-Hartmann quality at them (quality row), hessian,
/// at_bound and unconstrained. problem: the same curves as set.
FitResult bayes_fit_result(const CollapseProblem& problem, const CurveSet& set, FitSettings settings);

/// -log p at given exponents and kernel parameters ln theta (for tests); +inf when fewer
/// than two curves or three points remain.
double bayes_nll(const CurveSet& set, const CollapseOptions& options, const CollapseParams& p,
                 const double ln_theta[3]);

} // namespace gran::scaling
