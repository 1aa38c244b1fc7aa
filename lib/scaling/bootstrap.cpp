#include "scaling/bootstrap.hpp"

#include <algorithm>
#include <cmath>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"

namespace gran::scaling {

using cli::format_number;

SampleTable read_samples(const io::Table& t, const std::string& column)
{
    SampleTable s;
    s.source = t.source;
    s.column = column;
    const std::size_t c_s = t.column("sample"), c_e = t.column("eps1"), c_l = t.column("level"),
                      c_L = t.column("L"), c_y = t.column(column);
    const auto c_W = t.find_column("W");
    s.has_W = c_W.has_value();
    for (std::size_t r = 0; r < t.rows(); ++r) {
        SampleTable::Entry e{t.at(r, c_L), t.at(r, c_y), c_W && t.at(r, *c_W) == 0};
        auto& cell = s.cells[{t.at(r, c_e), t.at(r, c_l)}];
        if (!cell.emplace(t.at(r, c_s), e).second)
            throw InputError(t.source, t.row_line[r],
                             "sample " + format_number(t.at(r, c_s)) + " appears twice at eps1 " +
                                 format_number(t.at(r, c_e)) + ", level " + format_number(t.at(r, c_l)));
        s.sample_ids.push_back(t.at(r, c_s));
    }
    std::sort(s.sample_ids.begin(), s.sample_ids.end());
    s.sample_ids.erase(std::unique(s.sample_ids.begin(), s.sample_ids.end()), s.sample_ids.end());
    if (s.sample_ids.size() < 2) throw InputError(t.source, 0, "the bootstrap needs at least two samples");
    return s;
}

CurveSet curves_from_samples(const SampleTable& s, const std::vector<double>& drawn)
{
    CurveSet set;
    set.source = s.source;
    set.column = s.column;
    set.has_level = true;
    std::vector<const SampleTable::Entry*> got;
    for (const auto& [key, by_sample] : s.cells) {
        got.clear();
        for (double id : drawn) {
            auto it = by_sample.find(id);
            if (it != by_sample.end()) got.push_back(&it->second);
        }
        if (got.empty()) continue;
        const double n = static_cast<double>(got.size());
        double L = 0, y = 0;
        for (const auto* e : got) L += e->L, y += e->y;
        L /= n;
        y /= n;
        double ss = 0;
        for (const auto* e : got) ss += (e->y - y) * (e->y - y);
        Point p;
        p.L = L;
        p.y = y;
        p.yerr = got.size() > 1 ? std::sqrt(ss / (n - 1) / n) : 0;
        p.level = key.second;
        p.mesh = got.front()->mesh;
        if (set.curves.empty() || set.curves.back().eps1 != key.first) set.curves.push_back({key.first, {}});
        set.curves.back().points.push_back(p);
    }
    for (auto& c : set.curves) {
        std::sort(c.points.begin(), c.points.end(), [](const Point& a, const Point& b) { return a.L < b.L; });
        if (!s.has_W) {
            for (auto& p : c.points) p.mesh = false;
            c.points.front().mesh = true;
        }
    }
    return set;
}

void check_samples_match(const SampleTable& s, const CurveSet& raw)
{
    const CurveSet all = curves_from_samples(s, s.sample_ids);
    auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
    if (!raw.has_level)
        throw InputError(raw.source, 0, "the bootstrap needs a 'level' column to match the samples");
    for (const auto& c : raw.curves) {
        auto it = std::find_if(all.curves.begin(), all.curves.end(), [&](const Curve& d) { return d.eps1 == c.eps1; });
        if (it == all.curves.end())
            throw InputError(s.source, 0, "no samples at eps1 " + format_number(c.eps1) + " of " + display_name(raw.source));
        for (const auto& p : c.points) {
            auto q = std::find_if(it->points.begin(), it->points.end(), [&](const Point& r) { return r.level == p.level; });
            if (q == it->points.end() || !close(q->y, p.y) || !close(q->L, p.L) || !close(q->yerr, p.yerr))
                throw InputError(s.source, 0,
                                 "the samples do not reproduce " + display_name(raw.source) + " at eps1 " +
                                     format_number(c.eps1) + ", level " + format_number(p.level) +
                                     " (line " + std::to_string(p.line) + " of " + display_name(raw.source) + ")");
        }
    }
}

BootstrapResult bootstrap_collapse(const SampleTable& s, const Preparation& how, const CollapseOptions& options,
                                   const FitSettings& settings, const CollapseParams& best, int n,
                                   std::uint64_t seed)
{
    Random random(seed);
    const std::size_t ns = s.sample_ids.size();
    std::vector<double> drawn(ns);
    std::vector<CollapseParams> fits;
    BootstrapResult out;
    for (int b = 0; b < n; ++b) {
        for (auto& d : drawn) d = s.sample_ids[random.below(ns)];
        try {
            Prepared prep = prepare_curves(curves_from_samples(s, drawn), how);
            CollapseProblem problem(prep.fit, options);
            // A full refit (grid, then local refinement), and a local one from the data's
            // optimum: the better of the two. A local refit alone stays in the data's basin
            // and understates the spread where the quality has several minima.
            FitSettings full = settings;
            full.errors = false;
            Quality q;
            CollapseParams p = refine_collapse(problem, settings, best, &q);
            try {
                const FitResult r = fit_collapse(problem, full);
                if (!q.ok || r.q.S < q.S) p = r.p, q = r.q;
            } catch (const Failure&) { // no grid point overlaps: keep the local refit
            }
            if (!q.ok) throw Failure("no overlap");
            fits.push_back(p);
        } catch (const InputError&) { // e.g. every drawn sample identical at some level: no error bar
            ++out.failed;
        } catch (const Failure&) {
            ++out.failed;
        }
    }
    out.replicates = fits.size();
    if (out.replicates < 10 || 2 * out.replicates < static_cast<std::size_t>(n))
        throw Failure("the bootstrap could fit only " + std::to_string(out.replicates) + " of " +
                      std::to_string(n) + " replicates");
    auto sd = [&](auto get) {
        double m = 0, ss = 0;
        for (const auto& f : fits) m += get(f);
        m /= static_cast<double>(fits.size());
        for (const auto& f : fits) ss += (get(f) - m) * (get(f) - m);
        return std::sqrt(ss / static_cast<double>(fits.size() - 1));
    };
    out.err.rho = sd([](const CollapseParams& p) { return p.rho; });
    out.err.nu = sd([](const CollapseParams& p) { return p.nu; });
    out.err.ec = settings.fit_ec ? sd([](const CollapseParams& p) { return p.ec; }) : 0;
    return out;
}

void collapse_errors(FitResult& fit, std::vector<std::pair<std::string, std::string>>& meta,
                     const SampleTable* samples, const Preparation& how, const CollapseOptions& options,
                     const FitSettings& settings, int replicates, std::uint64_t seed, bool bayes)
{
    const std::string own = bayes ? "posterior" : fit.hessian ? "curvature" : "profile";
    if (replicates > 0 && fit.rejected) {
        meta.emplace_back("errors", own + " (no bootstrap: rejected)");
    } else if (replicates > 0 && samples) {
        const BootstrapResult boot = bootstrap_collapse(*samples, how, options, settings, fit.p, replicates, seed);
        fit.err = {boot.err.rho * fit.birge, boot.err.nu * fit.birge, boot.err.ec * fit.birge};
        widen_unconstrained(fit, settings);
        meta.emplace_back("errors", "bootstrap " + std::to_string(boot.replicates) + " seed " + std::to_string(seed));
    } else {
        meta.emplace_back("errors", own);
    }
    if (!bayes && fit.birge > 1 && !fit.rejected) meta.emplace_back("birge", cli::format_number(fit.birge));
}

} // namespace gran::scaling
