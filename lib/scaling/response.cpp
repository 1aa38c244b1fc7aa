#include "scaling/response.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <ostream>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"

namespace gran::scaling {

using cli::format_number;

ResponseCurve read_response(const io::Table& t)
{
    ResponseCurve c;
    c.source = t.source;
    const std::size_t ce = t.column("eps1"), cv = t.column("epsv"), ct = t.column("tau");
    // Rows in eps1 order whatever their order in the file (a curve put together from parts,
    // or sorted by another column): the default bin is the median eps1 step, and each bin
    // takes its first row, so the file order changed eps_cv (0.00230 instead of 0.00298 on
    // shuffled rows). Ties are broken by epsv, then tau, so that no order is left to the file.
    std::vector<std::size_t> order(t.rows());
    for (std::size_t r = 0; r < order.size(); ++r) order[r] = r;
    auto key = [&](std::size_t r) { return std::array<double, 3>{t.at(r, ce), t.at(r, cv), t.at(r, ct)}; };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    for (std::size_t r : order) {
        c.eps1.push_back(t.at(r, ce));
        c.epsv.push_back(t.at(r, cv));
        c.tau.push_back(t.at(r, ct));
    }
    if (c.eps1.empty()) throw InputError(t.source, 0, "no rows");
    return c;
}

ResponseEnsemble bin_responses(const std::vector<ResponseCurve>& curves, double bin)
{
    if (curves.empty()) throw Failure("no curve given");
    for (const auto& c : curves)
        if (c.eps1.empty()) throw InputError(c.source, 0, "no rows");
    if (!(bin > 0)) {
        // The median step of the first curve: robust to a short last step.
        std::vector<double> steps;
        const auto& e = curves.front().eps1;
        for (std::size_t k = 1; k < e.size(); ++k)
            if (e[k] > e[k - 1]) steps.push_back(e[k] - e[k - 1]);
        if (steps.empty()) throw InputError(curves.front().source, 0, "eps1 does not increase: no step to bin on");
        std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
        bin = steps[steps.size() / 2];
    }
    // Per bin index: the row of each sample (the first row that falls in it).
    std::map<long, std::vector<long>> rows;
    for (std::size_t s = 0; s < curves.size(); ++s) {
        const auto& e = curves[s].eps1;
        for (std::size_t r = 0; r < e.size(); ++r) {
            const long k = std::lround(e[r] / bin);
            auto& v = rows[k];
            if (v.empty()) v.assign(curves.size(), -1);
            if (v[s] < 0) v[s] = static_cast<long>(r);
        }
    }
    ResponseEnsemble out;
    out.bin = bin;
    out.epsv.assign(curves.size(), {});
    out.tau.assign(curves.size(), {});
    for (const auto& [k, v] : rows) {
        if (std::find(v.begin(), v.end(), -1L) != v.end()) continue;
        double se = 0;
        for (std::size_t s = 0; s < curves.size(); ++s) {
            se += curves[s].eps1[v[s]];
            out.epsv[s].push_back(curves[s].epsv[v[s]]);
            out.tau[s].push_back(curves[s].tau[v[s]]);
        }
        out.eps1.push_back(se / static_cast<double>(curves.size()));
    }
    if (out.eps1.size() < 3)
        throw Failure("the curves have fewer than 3 eps1 bins in common (bin " + format_number(bin) + ")");
    return out;
}

namespace {

/// Mean and standard error of the mean of values[drawn[i]][k] over i, per k.
void mean_and_error(const std::vector<std::vector<double>>& values, const std::vector<std::size_t>& drawn,
                    std::vector<double>& mean, std::vector<double>& err)
{
    const std::size_t nb = values.front().size();
    const double n = static_cast<double>(drawn.size());
    mean.assign(nb, 0);
    err.assign(nb, 0);
    for (std::size_t k = 0; k < nb; ++k) {
        double m = 0;
        for (auto s : drawn) m += values[s][k];
        m /= n;
        double ss = 0;
        for (auto s : drawn) ss += (values[s][k] - m) * (values[s][k] - m);
        mean[k] = m;
        err[k] = drawn.size() > 1 ? std::sqrt(ss / (n - 1) / n) : 0;
    }
}

std::vector<std::size_t> every_sample(const ResponseEnsemble& e)
{
    std::vector<std::size_t> all(e.samples());
    for (std::size_t s = 0; s < all.size(); ++s) all[s] = s;
    return all;
}

} // namespace

MeanResponse mean_response(const ResponseEnsemble& e, const std::vector<std::size_t>& drawn)
{
    if (drawn.empty()) throw Failure("no sample drawn");
    MeanResponse m;
    m.eps1 = e.eps1;
    m.n = drawn.size();
    mean_and_error(e.epsv, drawn, m.epsv, m.epsv_err);
    mean_and_error(e.tau, drawn, m.tau, m.tau_err);
    return m;
}

MeanResponse mean_response(const ResponseEnsemble& e) { return mean_response(e, every_sample(e)); }

Maximum smoothed_maximum(const std::vector<double>& eps1, const std::vector<double>& y, int h)
{
    const long n = static_cast<long>(y.size());
    if (n == 0) throw Failure("no value to take a maximum of");
    h = std::max(h, 0);
    std::vector<double> sm(static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k) {
        const long a = std::max(0L, k - h), b = std::min(n - 1, k + h);
        double s = 0;
        for (long j = a; j <= b; ++j) s += y[j];
        sm[k] = s / static_cast<double>(b - a + 1);
    }
    Maximum best;
    best.value = -INFINITY;
    for (long k = 0; k < n; ++k)
        if (sm[k] > best.value) {
            best.value = sm[k];
            best.index = static_cast<std::size_t>(k);
        }
    best.eps1 = eps1[best.index];
    // Between the grid points: the vertex of the parabola through the maximum and its two
    // neighbours (offset t in [-1/2, 1/2] of a bin), so that the position is not quantised
    // to the bin and its bootstrap spread is not zero when every resample picks one bin.
    const long k = static_cast<long>(best.index);
    if (k > 0 && k < n - 1) {
        const double l = sm[k - 1], c = sm[k], r = sm[k + 1], curv = l - 2 * c + r;
        if (curv < 0) {
            const double t = std::clamp(0.5 * (l - r) / curv, -0.5, 0.5);
            best.eps1 += t * (t > 0 ? eps1[k + 1] - eps1[k] : eps1[k] - eps1[k - 1]);
            best.value = c - 0.25 * (l - r) * t;
        }
    }
    return best;
}

Peaks measure_peaks(const ResponseEnsemble& e, const PeakSettings& s)
{
    const int h = static_cast<int>(std::lround(s.smooth / e.bin));
    const std::size_t n = e.samples(), nb = e.eps1.size();
    // The four estimates on one mean curve.
    auto estimate = [&](const MeanResponse& m, double out[4]) {
        const Maximum v = smoothed_maximum(m.eps1, m.epsv, h), t = smoothed_maximum(m.eps1, m.tau, h);
        out[0] = v.eps1, out[1] = t.eps1, out[2] = v.value, out[3] = t.value;
        return std::make_pair(v.index, t.index);
    };
    double best[4];
    const auto [iv, it] = estimate(mean_response(e), best);
    // A maximum within the last half width has not been passed yet.
    const std::size_t last = nb - 1 - std::min<std::size_t>(static_cast<std::size_t>(h), nb - 1);
    if (iv >= last)
        throw Failure("epsv has no maximum before eps1 = " + format_number(e.eps1.back()) + "; run the curves further");
    if (it >= last)
        throw Failure("tau has no peak before eps1 = " + format_number(e.eps1.back()) + "; run the curves further");

    Peaks p;
    p.n = n;
    double err[4] = {0, 0, 0, 0};
    // Standard deviation (divisor d) of the replicate estimates about their mean.
    auto spread = [](const std::vector<std::array<double, 4>>& r, double d, double out[4]) {
        for (int q = 0; q < 4; ++q) {
            double m = 0, ss = 0;
            for (const auto& x : r) m += x[q];
            m /= static_cast<double>(r.size());
            for (const auto& x : r) ss += (x[q] - m) * (x[q] - m);
            out[q] = std::sqrt(ss / d);
        }
    };
    std::vector<std::array<double, 4>> reps;
    if (n >= std::max<std::size_t>(s.min_bootstrap, 2) && s.bootstrap >= 2) {
        Random random(s.seed);
        std::vector<std::size_t> drawn(n);
        for (int b = 0; b < s.bootstrap; ++b) {
            for (auto& d : drawn) d = static_cast<std::size_t>(random.below(n));
            std::array<double, 4> x{};
            estimate(mean_response(e, drawn), x.data());
            reps.push_back(x);
        }
        spread(reps, static_cast<double>(reps.size() - 1), err);
        p.errors = "bootstrap";
        p.replicates = reps.size();
    } else if (n >= 2) {
        for (std::size_t k = 0; k < n; ++k) {
            std::array<double, 4> x{};
            estimate(mean_response(e, {k}), x.data());
            reps.push_back(x);
        }
        // Standard error of the mean of the per-sample estimates: sd / sqrt(n).
        spread(reps, static_cast<double>(n - 1) * static_cast<double>(n), err);
        p.errors = "scatter";
    } else {
        p.errors = "none";
    }
    p.eps_cv = {best[0], err[0]};
    p.eps_peak = {best[1], err[1]};
    p.epsv_max = {best[2], err[2]};
    p.tau_peak = {best[3], err[3]};
    return p;
}

void write_mean_response(std::ostream& out, const MeanResponse& m)
{
    io::TableWriter w(out, {"eps1", "epsv", "epsv_err", "tau", "tau_err", "n"});
    for (std::size_t k = 0; k < m.eps1.size(); ++k)
        w.row({m.eps1[k], m.epsv[k], m.epsv_err[k], m.tau[k], m.tau_err[k], static_cast<double>(m.n)});
    w.finish();
}

void write_peaks(std::ostream& out, const Peaks& p, const PeakSettings& s)
{
    // Appends, not chained operator+: GCC 12 raises a false -Wrestrict on "..." + std::string&&.
    std::string text = "# errors ";
    text += p.errors;
    if (p.errors == "bootstrap") {
        text += ' ';
        text += std::to_string(p.replicates);
        text += " seed ";
        text += std::to_string(s.seed);
    }
    text += "\n# smooth ";
    io::append_number(text, s.smooth);
    text += "\n# param value err\n";
    auto row = [&](const char* name, const Estimate& x) {
        if (!std::isfinite(x.value) || !std::isfinite(x.err)) throw Failure(std::string("the ") + name + " estimate is not finite");
        text += name;
        text += ' ';
        io::append_number(text, x.value);
        text += ' ';
        io::append_number(text, x.err);
        text += '\n';
    };
    row("eps_cv", p.eps_cv);
    row("eps_peak", p.eps_peak);
    row("epsv_max", p.epsv_max);
    row("tau_peak", p.tau_peak);
    row("nsamp", {static_cast<double>(p.n), 0});
    out << text;
}

} // namespace gran::scaling
