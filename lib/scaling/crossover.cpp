#include "scaling/crossover.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cli.hpp"
#include "core/error.hpp"

namespace gran::scaling {

namespace {

struct LinearFit {
    double a = 0, rho = 0, var_rho = 0, chi2 = 0;
};

/// Weighted least squares of v = a + rho z with z = max(b - u, 0), for a fixed break b.
LinearFit fit_at(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w,
                 double b)
{
    double W = 0, Wz = 0, Wzz = 0, Wv = 0, Wzv = 0;
    for (std::size_t k = 0; k < u.size(); ++k) {
        const double z = std::max(b - u[k], 0.0);
        W += w[k];
        Wz += w[k] * z;
        Wzz += w[k] * z * z;
        Wv += w[k] * v[k];
        Wzv += w[k] * z * v[k];
    }
    LinearFit f;
    const double D = W * Wzz - Wz * Wz;
    if (!(D > 0)) {
        f.a = Wv / W;
        f.chi2 = INFINITY;
        return f;
    }
    f.rho = (W * Wzv - Wz * Wv) / D;
    f.a = (Wzz * Wv - Wz * Wzv) / D;
    f.var_rho = W / D;
    for (std::size_t k = 0; k < u.size(); ++k) {
        const double r = v[k] - f.a - f.rho * std::max(b - u[k], 0.0);
        f.chi2 += w[k] * r * r;
    }
    return f;
}

} // namespace

Crossover fit_crossover(const Curve& curve)
{
    std::string end;
    auto fit = try_fit_crossover(curve, &end);
    if (!fit)
        throw Failure("eps1 " + cli::format_number(curve.eps1) + ": no crossover inside the data (the best break is at the " +
                      end + " scale allowed)");
    return *fit;
}

std::optional<Crossover> try_fit_crossover(const Curve& curve, std::string* end)
{
    const std::string name = "eps1 " + cli::format_number(curve.eps1);
    const std::size_t n = curve.points.size();
    if (n < 4) throw Failure(name + ": a crossover fit needs at least 4 scales (got " + std::to_string(n) + ")");
    std::vector<double> u(n), v(n), w(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto& p = curve.points[k];
        u[k] = std::log(p.L);
        v[k] = std::log(p.y);
        const double s = p.yerr / p.y; // standard error of ln y
        w[k] = 1 / (s * s);
    }
    // Scan the break over [u_1, u_{n-2}] on a fine grid, then refine by golden section.
    const double b_lo = u[1], b_hi = u[n - 2];
    if (!(b_hi > b_lo)) throw Failure(name + ": the scales do not span a range");
    const int M = 2000;
    const double step = (b_hi - b_lo) / M;
    int best = 0;
    double best_chi2 = INFINITY;
    for (int i = 0; i <= M; ++i) {
        double c = fit_at(u, v, w, b_lo + i * step).chi2;
        if (c < best_chi2) best_chi2 = c, best = i;
    }
    if (!std::isfinite(best_chi2)) throw Failure(name + ": the broken power law cannot be fitted");
    if (best == 0 || best == M) { // no crossover inside the data
        if (end) *end = best == 0 ? "smallest" : "largest";
        return std::nullopt;
    }
    double lo = b_lo + (best - 1) * step, hi = b_lo + (best + 1) * step;
    const double g = (std::sqrt(5.0) - 1) / 2;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = fit_at(u, v, w, x1).chi2, f2 = fit_at(u, v, w, x2).chi2;
    for (int it = 0; it < 60; ++it) {
        if (f1 < f2) {
            hi = x2, x2 = x1, f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = fit_at(u, v, w, x1).chi2;
        } else {
            lo = x1, x1 = x2, f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = fit_at(u, v, w, x2).chi2;
        }
    }
    double b = f1 < f2 ? x1 : x2;
    LinearFit fit = fit_at(u, v, w, b);
    if (best_chi2 < fit.chi2) { // the refinement never does worse than the grid point
        b = b_lo + best * step;
        fit = fit_at(u, v, w, b);
    }

    Crossover out;
    out.eps1 = curve.eps1;
    out.ndf = n - 3;
    out.chi2 = fit.chi2;
    const double scale = std::max(1.0, fit.chi2 / static_cast<double>(out.ndf));
    // Profile interval: where chi2(b) crosses chi2_min + scale, searched over [u_0, u_{n-1}].
    const double target = fit.chi2 + scale;
    auto crossing = [&](double dir) {
        const double h = step;
        double prev_b = b, prev_c = fit.chi2;
        for (double bb = b + dir * h;; bb += dir * h) {
            const bool last = dir > 0 ? bb >= u[n - 1] : bb <= u[0];
            if (last) bb = dir > 0 ? u[n - 1] : u[0];
            double c = fit_at(u, v, w, bb).chi2;
            if (c >= target) return prev_b + (bb - prev_b) * (target - prev_c) / (c - prev_c);
            if (last) return bb;
            prev_b = bb, prev_c = c;
        }
    };
    const double lo_b = crossing(-1), hi_b = crossing(+1);
    out.Lstar = std::exp(b);
    out.Lstar_err = (std::exp(hi_b) - std::exp(lo_b)) / 2;
    out.rho = fit.rho;
    out.rho_err = std::sqrt(fit.var_rho * scale);
    out.plateau = std::exp(fit.a);
    return out;
}

} // namespace gran::scaling

#include "io/numbers.hpp"

namespace gran::scaling {

Saturation find_saturation(std::vector<CrossoverRow>& rows, std::size_t min_fit)
{
    std::sort(rows.begin(), rows.end(), [](const CrossoverRow& a, const CrossoverRow& b) { return a.eps1 < b.eps1; });
    const std::size_t m = rows.size();
    std::optional<std::size_t> imax;
    for (std::size_t i = 0; i < m; ++i)
        if (rows[i].found && (!imax || rows[i].fit.Lstar > rows[*imax].fit.Lstar)) imax = i;
    if (!imax) throw Failure("no curve has a crossover: no saturation length");
    const Crossover& top = rows[*imax].fit;
    std::size_t k = 0;
    for (; k < m; ++k) {
        const auto& r = rows[k];
        if (r.found && top.Lstar - r.fit.Lstar <= std::hypot(r.fit.Lstar_err, top.Lstar_err)) break;
        if (!r.found && k > *imax) break;
    }
    k = std::max(k, min_fit);
    for (auto& r : rows) r.saturated = false;
    Saturation s;
    if (k >= m) { // nothing saturates (beyond the fit's minimum): the largest L* is a lower bound
        s.Lsat = top.Lstar;
        s.Lsat_err = top.Lstar_err;
        s.max_eps = rows.back().eps1 + std::max(1.0, std::abs(rows.back().eps1));
        return s;
    }
    double sw = 0, swl = 0;
    std::vector<double> L;
    for (std::size_t i = k; i < m; ++i) {
        rows[i].saturated = true;
        ++s.saturated;
        if (!rows[i].found) continue;
        const double e = rows[i].fit.Lstar_err, w = e > 0 ? 1 / (e * e) : 1;
        sw += w;
        swl += w * rows[i].fit.Lstar;
        L.push_back(rows[i].fit.Lstar);
    }
    if (L.empty()) {
        s.Lsat = top.Lstar;
        s.Lsat_err = top.Lstar_err;
    } else {
        s.Lsat = swl / sw;
        double ss = 0;
        for (double x : L) ss += (x - s.Lsat) * (x - s.Lsat);
        const double n = static_cast<double>(L.size());
        const double scatter = L.size() > 1 ? std::sqrt(ss / (n - 1) / n) : 0;
        s.Lsat_err = std::max(scatter, 1 / std::sqrt(sw));
    }
    s.max_eps = k > 0 ? (rows[k - 1].eps1 + rows[k].eps1) / 2 : rows[k].eps1;
    s.saturated_from = rows[k].eps1;
    return s;
}

void write_saturation(std::ostream& out, const Saturation& s)
{
    std::string text;
    if (!s.saturated_from) text += "# saturated none\n";
    text += "# param value err\n";
    auto row = [&](const char* name, double v, double e) {
        text += name;
        text += ' ';
        io::append_number(text, v);
        text += ' ';
        io::append_number(text, e);
        text += '\n';
    };
    row("Lsat", s.Lsat, s.Lsat_err);
    row("max_eps", s.max_eps, 0);
    if (s.saturated_from) row("saturated_from", *s.saturated_from, 0);
    row("nsaturated", static_cast<double>(s.saturated), 0);
    out << text;
}

} // namespace gran::scaling
