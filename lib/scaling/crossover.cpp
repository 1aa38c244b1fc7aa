#include "scaling/crossover.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "scaling/line_fit.hpp"

namespace gran::scaling {

namespace {

/// Weighted least squares of v = a + rho z with z = max(b - u, 0), for a fixed break b
/// (rho is the line's slope b).
LineFit fit_at(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w, double b)
{
    std::vector<double> z(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) z[k] = std::max(b - u[k], 0.0);
    return fit_line(z, v, w);
}

} // namespace

std::vector<Point> power_law_points(const Curve& curve, const PowerLawRange& range, bool has_level)
{
    std::vector<Point> pts;
    for (const auto& p : curve.points) {
        if (p.L < range.l_min || p.L > range.l_max) continue;
        if (has_level && !range.keep_whole_cell && !p.mesh && p.level == 0) continue;
        pts.push_back(p);
    }
    return pts;
}

PowerLaw fit_power_law(const Curve& curve, const PowerLawRange& range, bool has_level)
{
    const std::string name = "eps1 " + cli::format_number(curve.eps1);
    const auto pts = power_law_points(curve, range, has_level);
    if (pts.size() < 3)
        throw Failure(name + ": a power-law fit needs at least 3 scales in range (got " + std::to_string(pts.size()) + ")");
    // Weighted least squares of v = c − rho u, u = ln L, v = ln y, weight 1 / (yerr / y)².
    std::vector<double> u, v, w;
    u.reserve(pts.size()), v.reserve(pts.size()), w.reserve(pts.size());
    for (const auto& p : pts) {
        if (!(p.y > 0) || !(p.yerr > 0)) throw Failure(name + ": a power-law fit needs positive values and errors");
        const double s = p.yerr / p.y;
        u.push_back(std::log(p.L));
        v.push_back(std::log(p.y));
        w.push_back(1 / (s * s));
    }
    const LineFit line = fit_line(u, v, w);
    if (!line.ok) throw Failure(name + ": the scales in range do not span a range");
    const double slope = line.b, c = line.a;
    PowerLaw f;
    f.npoints = pts.size();
    f.ndf = pts.size() - 2;
    // chi2 from the residuals in units of their errors (the same sum as line.chi2, in the
    // rounding gran-slope's output has always had).
    for (const auto& p : pts) {
        const double s = p.yerr / p.y, r = (std::log(p.y) - c - slope * std::log(p.L)) / s;
        f.chi2 += r * r;
    }
    const double scale = std::max(1.0, f.chi2 / static_cast<double>(f.ndf));
    f.rho = -slope;
    f.rho_err = std::sqrt(line.var_b * scale);
    f.A = std::exp(c);
    f.A_err = f.A * std::sqrt(line.var_a * scale);
    f.L_min = pts.front().L;
    f.L_max = pts.back().L;
    return f;
}

Onset plateau_onset(const Curve& curve, double plateau, double plateau_err, double fraction)
{
    if (!(fraction > 0) || !(plateau > 0)) throw Failure("the plateau onset needs a positive plateau and fraction");
    const auto& p = curve.points;
    const std::size_t n = p.size();
    // shift: -1, 0, +1 standard errors of the curve (the plateau the other way).
    auto onset = [&](double shift) {
        const double ln_t = std::log((1 + fraction) * plateau) - shift * (plateau_err / plateau);
        auto ln_y = [&](std::size_t k) { return std::log(p[k].y) + shift * (p[k].yerr / p[k].y); };
        Onset o;
        std::size_t k = 0;
        while (k < n && ln_y(k) > ln_t) ++k;  // k: the first point inside the band
        if (k == n) return o;                  // never inside
        o.found = true;
        if (k == 0) {
            o.below = true;
            o.L = p[0].L;
            return o;
        }
        const double u0 = std::log(p[k - 1].L), u1 = std::log(p[k].L), v0 = ln_y(k - 1), v1 = ln_y(k);
        o.L = std::exp(u0 + (u1 - u0) * (v0 - ln_t) / (v0 - v1));
        return o;
    };
    Onset o = onset(0);
    if (!o.found) return o;
    const Onset up = onset(+1), down = onset(-1);
    // Shifted up, the curve enters the band later; a shifted curve that never enters it
    // reaches at least the largest L.
    const double hi = up.found ? up.L : p[n - 1].L, lo = down.found ? down.L : p[0].L;
    o.err = std::abs(hi - lo) / 2;
    return o;
}

Crossover fit_crossover(const Curve& curve, double onset_fraction)
{
    std::string end;
    auto fit = try_fit_crossover(curve, &end, onset_fraction);
    if (!fit)
        throw Failure("eps1 " + cli::format_number(curve.eps1) + ": no crossover inside the data (the best break is at the " +
                      end + " scale allowed)");
    return *fit;
}

std::optional<Crossover> try_fit_crossover(const Curve& curve, std::string* end, double onset_fraction)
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
    LineFit fit = fit_at(u, v, w, b);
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
    // The walk goes by an index, at most max_walk steps a side: stepping by repeated
    // addition never ended when the step was below the rounding of b (scales that
    // agree to 1e-13, issue 29), and the span to an end can be many grid steps long.
    const long max_walk = 100000;
    auto crossing = [&](double dir) {
        const double stop = dir > 0 ? u[n - 1] : u[0], span = std::abs(stop - b);
        // The scan's step, unless the span needs more than max_walk of them.
        const double need = std::ceil(span / step);
        const long steps = need <= static_cast<double>(max_walk) ? std::max(1L, static_cast<long>(need)) : max_walk;
        const double h = need <= static_cast<double>(max_walk) ? step : span / static_cast<double>(max_walk);
        double prev_b = b, prev_c = fit.chi2;
        for (long i = 1; i <= steps; ++i) {
            const double bb = i == steps ? stop : b + dir * h * static_cast<double>(i);
            const double c = fit_at(u, v, w, bb).chi2;
            if (c >= target) return prev_b + (bb - prev_b) * (target - prev_c) / (c - prev_c);
            prev_b = bb, prev_c = c;
        }
        return stop;
    };
    const double lo_b = crossing(-1), hi_b = crossing(+1);
    out.Lstar = std::exp(b);
    out.Lstar_err = (std::exp(hi_b) - std::exp(lo_b)) / 2;
    out.rho = fit.b;
    out.rho_err = std::sqrt(fit.var_b * scale);
    out.plateau = std::exp(fit.a);
    out.plateau_err = out.plateau * std::sqrt(fit.var_a * scale);
    const Onset on = plateau_onset(curve, out.plateau, out.plateau_err, onset_fraction);
    out.onset_found = on.found;
    out.onset_below = on.below;
    out.Lonset = on.L;
    out.Lonset_err = on.err;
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
    // The onsets: the same weighted mean over the saturated curves, or the largest.
    auto onset_mean = [&](std::size_t from) {
        double w_sum = 0, wl = 0;
        std::vector<double> L;
        for (std::size_t i = from; i < m; ++i) {
            if (!rows[i].found || !rows[i].fit.onset_found || rows[i].fit.onset_below) continue;
            const double e = rows[i].fit.Lonset_err, w = e > 0 ? 1 / (e * e) : 1;
            w_sum += w;
            wl += w * rows[i].fit.Lonset;
            L.push_back(rows[i].fit.Lonset);
        }
        if (L.empty()) return;
        const double mean = wl / w_sum;
        double ss = 0;
        for (double x : L) ss += (x - mean) * (x - mean);
        const double n = static_cast<double>(L.size());
        s.Lsat_onset = mean;
        s.Lsat_onset_err = std::max(L.size() > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0, 1 / std::sqrt(w_sum));
    };
    if (k >= m) { // nothing saturates (beyond the fit's minimum): the largest L* is a lower bound
        s.Lsat = top.Lstar;
        s.Lsat_err = top.Lstar_err;
        for (const auto& r : rows)
            if (r.found && r.fit.onset_found && !r.fit.onset_below && (!s.Lsat_onset || r.fit.Lonset > *s.Lsat_onset)) {
                s.Lsat_onset = r.fit.Lonset;
                s.Lsat_onset_err = r.fit.Lonset_err;
            }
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
    onset_mean(k);
    s.max_eps = k > 0 ? (rows[k - 1].eps1 + rows[k].eps1) / 2 : rows[k].eps1;
    s.saturated_from = rows[k].eps1;
    return s;
}

void write_saturation(std::ostream& out, const Saturation& s)
{
    std::string text;
    if (!s.saturated_from) text += "# saturated none\n";
    text += "# param value err\n";
    auto row = [&](const char* name, double v, double e) { io::append_param_row(text, name, v, e); };
    row("Lsat", s.Lsat, s.Lsat_err);
    if (s.Lsat_onset) row("Lsat_onset", *s.Lsat_onset, *s.Lsat_onset_err);
    row("max_eps", s.max_eps, 0);
    if (s.saturated_from) row("saturated_from", *s.saturated_from, 0);
    row("nsaturated", static_cast<double>(s.saturated), 0);
    out << text;
}

} // namespace gran::scaling
