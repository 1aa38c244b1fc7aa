// Data collapse of curves <X>(L, eps1) ~ L^-rho H(L/L*), L* ~ Delta^-nu,
// Delta = (ec - eps1)/ec: the Houdayer–Hartmann quality of a collapse, and its
// minimisation over (rho, nu) or (rho, nu, ec) with uncertainties.
#pragma once
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "scaling/curves.hpp"

namespace gran::scaling {

struct CollapseParams {
    double rho = 0, nu = 1, ec = 1;
};

/// How each curve is interpolated where another curve's point is compared with it.
enum class Interpolant {
    cubic, ///< cubic Hermite with the slopes of the three-point parabolas (C1, exact for parabolas)
    line,  ///< straight lines between consecutive points (Houdayer-Hartmann's)
};

/// What enters the quality, besides the curves themselves.
struct CollapseOptions {
    double min_delta = 0;   ///< curves with Delta < min_delta are left out
    double x_min = 0;       ///< points with x = L Delta^nu outside [x_min, x_max] are left out
    double x_max = std::numeric_limits<double>::infinity();
    double min_overlap = 0.5; ///< fraction of the admitted weight that must be compared
    Interpolant interpolant = Interpolant::cubic;
};

/// The quality S and what it was computed from.
struct Quality {
    double S = std::numeric_limits<double>::infinity();
    std::size_t npoints = 0;   ///< points with a comparison (weight > 0)
    double weight = 0;         ///< sum of the comparison weights W: the effective number of terms, N
    double admitted = 0;       ///< sum of the window weights of the curves that pass min_delta
    std::size_t curves = 0;    ///< curves that pass min_delta
    bool ok = false;           ///< the minimum-overlap safeguard holds
};

/// The curves of one collapse, prepared in log space. Points must have y > 0 and
/// yerr > 0 (see require_positive_values).
class CollapseProblem {
public:
    CollapseProblem(const CurveSet& set, CollapseOptions options);

    /// A Houdayer–Hartmann quality in log space made continuous in the parameters, with
    /// X = ln(L Delta^nu), Y = ln(y L^rho) and dY = yerr / y. Every other curve k whose
    /// range of X contains X_ij is interpolated there (Interpolant: by default the cubic
    /// Hermite through its points with the slopes of the three-point parabolas), giving
    /// Y_k and its variance V_k = sum c_t^2 dY_t^2 (c_t the interpolant's coefficients);
    /// curve k enters with the weight w_k = s((X - X_k,first) / h_first) s((X_k,last - X) / h_last)
    /// (s the C1 smoothstep, h the curve's first and last intervals), which goes to 0 at the
    /// ends of its range. Y_fit is the mean of the Y_k with weights a_k = w_k / V_k, of
    /// variance V = sum a_k^2 V_k / (sum a_k)^2, and the point counts with the weight
    /// W_ij = win_ij min(1, sum_k w_k) (win_ij the x window, softened over one mean step):
    ///     S = sum W_ij (Y_ij - Y_fit)^2 / (dY_ij^2 + V) / sum W_ij,
    /// N = sum W_ij (Quality::weight). Every term changes continuously with rho, nu and ec:
    /// no notches where points of two curves coincide or enter and leave the overlap (the
    /// old HH form, with a line through the bracketing pair, jumped there). Curves divided by their
    /// mesh value (Curve::norm_err = s_k > 0) carry that value's noise in every other
    /// point, the same for the whole curve: treated as independent per point it let the
    /// fit absorb it by sliding one curve (with ec fitted, ec towards the data). So the
    /// mesh point counts as exact, dY and V hold each point's own noise only, and each
    /// normalised curve k gets an offset delta_k added to its other points, with the
    /// penalty c delta_k^2 / s_k^2 (c = 2, HH's double count); S is minimised over the
    /// offsets (a linear solve) before dividing by N. The safeguard (ok)
    /// requires at least two curves, N >= min_overlap * admitted, and every curve that
    /// passes min_delta to keep two points in the x window and to have a compared point,
    /// so that curves cannot win by sliding apart or out of the window.
    /// Curves are taken in eps1 order and points in L order: the result does not depend
    /// on the order of the input rows. Thread-safe.
    Quality quality(const CollapseParams& p) const;

    /// The largest eps1 of the curves.
    double max_eps1() const;
    std::size_t curve_count() const { return m_curves.size(); }
    const CollapseOptions& options() const { return m_options; }

private:
    struct LogCurve {
        double eps1;
        std::vector<double> lnL, lny, s;
        /// Variance of each point's own noise, s^2, except 0 for the point a curve was
        /// normalised by (it is exactly 1 then); and the normalisation's variance, which
        /// every other point of the curve shares.
        std::vector<double> own_var;
        std::vector<char> tied;
        double norm_var = 0;
        /// The interpolant's slope at point a is sum_e slope_coef[a][e] Y[slope_base[a] + e].
        std::vector<std::size_t> slope_base;
        std::vector<std::array<double, 3>> slope_coef;
        double mean_step = 0; ///< mean spacing of ln L

    };
    std::vector<LogCurve> m_curves;
    bool m_normalised = false;  ///< some curve carries a normalisation error
    CollapseOptions m_options;
};

/// Where and how finely to search.
struct FitSettings {
    bool fit_ec = false;
    double ec = 0;                      ///< the fixed ec when !fit_ec
    double ec_min = 0, ec_max = 0;      ///< the ec range when fit_ec (0: defaults)
    double rho_min = -1, rho_max = 3;
    double nu_min = 0.05, nu_max = 5;
    int grid_rho = 41, grid_nu = 41, grid_ec = 16;
    int starts = 5;                     ///< best grid points refined locally
    int threads = 1;
    /// Errors from the profile of chi2 (the other parameters minimised) even where the
    /// curvature matrix is positive definite.
    bool profile_errors = false;
    bool errors = true;   ///< false: the optimum only (the bootstrap's refits)
};

/// What the data say about one parameter's range (the side of the box left open).
struct Bound {
    enum Side { determined, lower, upper, none };
    Side side = determined; ///< lower: a lower limit (the upper side is open); none: neither side bounded
    double value = 0;       ///< the two-sigma limit (lower, upper)
};

struct FitResult {
    CollapseParams p, err;
    /// The one- and two-sigma intervals [interval_lo[k], interval_hi[k]] (k = 0, 1) of each
    /// fitted parameter: the profile's (lopsided where the valley is), or p -+ (k + 1) err
    /// from the curvature.
    CollapseParams interval_lo[2], interval_hi[2];
    Quality q;
    bool hessian = true;   ///< false when the curvature matrix was not positive definite
    std::string at_bound;  ///< names of the parameters on the edge of the search box
    /// Names of the parameters the data do not bound inside the search box (chi2 stays
    /// within the one-sigma rise up to an edge); their errors are (upper - lower)/sqrt(12).
    std::string unconstrained;
    /// Per fitted parameter (rho, nu, ec): bounded on both sides, or a one-sided limit.
    Bound bound[3];
    /// The verdict (judge_fit): N S / c is a chi2 of dof = N / c - parameters degrees of freedom.
    double dof = 0, quality_per_dof = 0;
    double reject_level = 0;  ///< the quality_per_dof above which the collapse is rejected
    bool rejected = false;
    double birge = 1;         ///< sqrt(max(1, quality_per_dof)): the factor applied to the errors
};

/// The goodness-of-fit verdict of a fit with `parameters` fitted parameters: with c = 2
/// (every comparison counted twice), chi2 = N S / c over dof = N / c - parameters; the
/// collapse is rejected when chi2 / dof > 1 + 3 sqrt(2 / dof), three standard deviations
/// of a chi2 per degree of freedom above its mean (about 1 in 700 for a good collapse if
/// it were Gaussian). birge = sqrt(max(1, chi2 / dof)) scales the errors of a fit that
/// is not rejected but describes the data less well than their error bars. With dof <= 0
/// there is nothing to judge by: dof = quality_per_dof = 0, not rejected, birge 1 (the
/// tool's verdict "none").
void judge_fit(FitResult& fit, int parameters);

/// One point of a profile: S minimised over the other parameters at value.
struct ProfileRow {
    double value = 0, S = 0;
    CollapseParams p; ///< where the minimum is
    bool ok = false;  ///< some values of the others pass the safeguard
};
/// The profile of parameter d (0 rho, 1 nu, 2 ec) at the given values (sorted here),
/// walked outwards from the optimum (each minimisation starting from the neighbour's
/// optimum, and from the best points of a coarse grid of the others).
std::vector<ProfileRow> profile_scan(const CollapseProblem& problem, const FitSettings& settings, const FitResult& fit,
                                     int d, std::vector<double> values);

/// The default ec range when fitting it: (largest eps1, 2 * largest eps1], or the
/// bounds given in settings. Throws Failure when ec cannot lie above the data.
void resolve_ec_range(const CollapseProblem& problem, FitSettings& settings);

/// Grid search over the parameter box, then local refinement (NLopt Subplex) from the
/// best grid points. Throws Failure when no parameter values pass the overlap
/// safeguard, or when a fixed ec is not above every eps1.
FitResult fit_collapse(const CollapseProblem& problem, FitSettings settings);

/// Local refinement only, from start (used by the bootstrap).
CollapseParams refine_collapse(const CollapseProblem& problem, const FitSettings& settings,
                               const CollapseParams& start, Quality* quality = nullptr);

/// Curvature errors at a minimum p: with chi2(p) = N (S(p) - S_min) (N the points
/// compared at p), the covariance is 2 c H^-1 max(1, S_min), H the Hessian of a
/// least-squares quadratic fitted to chi2 on a 5^d grid of offsets reaching where chi2
/// rises by 4 max(1, S_min) along each axis (S is piecewise smooth with jumps, so a
/// fitted quadratic is steadier than finite differences at the minimum). The factor
/// max(1, S_min) inflates the errors of an imperfect collapse; c = 2 because the HH sum
/// compares every overlapping pair of points twice (each against the other's curve), so
/// N S counts the information about twice (planted families confirm it: with c = 1 the
/// 3-sigma intervals held the truth in 92-100 % of 200 seeds). When H is not positive
/// definite (a curved or flat valley), each error comes instead from the profile of chi2
/// (the other parameters minimised): with w1, w2 the widths of the intervals where it
/// stays below c max(1, S_min) and 4 c max(1, S_min), err = max(w1 / 2, w2 / 4), and
/// interval_lo/hi hold the one- and two-sigma intervals; hessian = false. With ec fitted the errors
/// are always the profile's (the (nu, ec) valley is curved; docs/scaling.md, make
/// bench-coverage), without any widening factor. A parameter whose chi2 (the others at the
/// minimum) at an edge of the search box stays below c max(1, S_min) (1 + 3 sqrt(2N)),
/// within the noise of S itself, or whose minimum lies on the edge of the box (at_bound),
/// is unconstrained: named in fit.unconstrained, error (upper - lower)/sqrt(12).
void curvature_errors(const CollapseProblem& problem, const FitSettings& settings, FitResult& fit);

/// Raise the error of every parameter named in fit.unconstrained to (upper - lower)/sqrt(12),
/// the spread of a value anywhere in the search box, and widen its intervals to the box (also after a bootstrap, whose refits
/// from the optimum would otherwise stay put on a flat quality). settings: resolved ranges.
void widen_unconstrained(FitResult& fit, const FitSettings& settings);

/// The points of a collapse for plotting: eps1 delta x y yerr used, one row per point
/// of every curve with Delta > 0.
struct CollapsedPoint {
    double eps1, delta, x, y, yerr;
    bool used;
};
std::vector<CollapsedPoint> collapsed_points(const CurveSet& fitted, const std::vector<Curve>& excluded,
                                             const CollapseParams& p, const CollapseOptions& options);

} // namespace gran::scaling

#include <ostream>
#include <utility>

namespace gran::scaling {

/// The contract's result table, as text: metadata lines, then "# param value err",
/// then the rows rho, nu, ec, quality, npoints, ncurves, dof, quality_per_dof (a word,
/// then two numbers). ec has err 0 when it was fixed; quality's err is sqrt(2/N), N the
/// comparisons' total weight; quality_per_dof's err is sqrt(2/dof), the scatter of
/// chi2/dof expected for a collapse consistent with the error bars (judge_fit).
void write_collapse_report(std::ostream& out, const FitResult& fit, bool fit_ec,
                           const std::vector<std::pair<std::string, std::string>>& meta);

/// The report's lines on what the data determine (docs/scaling.md), appended to meta in
/// this order: with `intervals`, the profile's one- and two-sigma intervals
/// ("interval-1sigma" / "interval-2sigma": NAME lo hi per fitted parameter); a minimum on
/// the search box's edge ("at-bound"); with `bounds`, a "bound NAME lower|upper VALUE" line
/// for each parameter the data bound on one side only and "bound NAME none" for one bound
/// on neither; "unconstrained". Returns the names bound on one side only (space-separated).
std::string append_determination(std::vector<std::pair<std::string, std::string>>& meta, const FitResult& fit,
                                 bool fit_ec, bool intervals, bool bounds);

/// "eps1 delta x y yerr used" table of collapsed_points.
void write_collapsed(std::ostream& out, const std::vector<CollapsedPoint>& points);

/// The profiles of gran-collapse --profile (profile_scan of each fitted parameter): a line
/// "# quality_min S weight N unit U", then per fitted parameter a block "# profile NAME",
/// a header "# value quality chi2 rho nu ec", rows at 101 values evenly over the search
/// box and 80 over the optimum -+ 8 errors (the valley; chi2 = N (S - S_min) in units of
/// U = 2 B², B the Birge factor: 1 and 4 are the one- and two-sigma levels; rows where
/// nothing passes the overlap safeguard are left out), blocks separated by two blank
/// lines (gnuplot's index). settings: resolved ranges.
void write_profiles(std::ostream& out, const CollapseProblem& problem, const FitSettings& settings,
                    const FitResult& fit);

} // namespace gran::scaling
