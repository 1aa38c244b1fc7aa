#include "scaling/slope.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"
#include "scaling/bootstrap.hpp"
#include "scaling/curves.hpp"

namespace gran::scaling {

namespace {

const Curve& pick(const CurveSet& set, std::optional<double> eps, const std::string& what)
{
    if (!eps) {
        if (set.curves.size() != 1)
            throw UsageError(what + " holds " + std::to_string(set.curves.size()) + " curves: choose one with --eps");
        return set.curves.front();
    }
    for (const auto& c : set.curves)
        if (std::abs(c.eps1 - *eps) <= 1e-9 * std::max(std::abs(*eps), 1e-300)) return c;
    throw UsageError("--eps " + cli::format_number(*eps) + ": no curve of " + what + " has that eps1");
}

} // namespace

SlopeResult fit_slope(const io::Table& table, const std::string& y, std::optional<double> eps,
                      const io::Table* samples, const SlopeOptions& options)
{
    io::Table t = table;
    if (!t.find_column("eps1")) { // one curve without a tag (a plain gran-mean output): eps1 = 0
        if (eps) throw UsageError("--eps: " + display_name(t.source) + " has no eps1 column");
        const std::size_t nc = t.columns.size(), nr = t.rows();
        std::vector<double> v;
        v.reserve(nr * (nc + 1));
        for (std::size_t r = 0; r < nr; ++r) {
            v.insert(v.end(), t.values.begin() + static_cast<std::ptrdiff_t>(r * nc),
                     t.values.begin() + static_cast<std::ptrdiff_t>((r + 1) * nc));
            v.push_back(0.0);
        }
        t.values = std::move(v);
        t.columns.push_back("eps1");
    }
    const CurveSet set = read_curves(t, y);
    const Curve& curve = pick(set, eps, display_name(t.source));
    SlopeResult r;
    r.eps1 = curve.eps1;
    r.fit = fit_power_law(curve, options.range, set.has_level);
    if (!samples || options.bootstrap <= 0) return r;

    const SampleTable s = read_samples(*samples, y);
    check_samples_match(s, set);
    // The data's errors, by level, weight every refit.
    const auto used = power_law_points(curve, options.range, set.has_level);
    Random random(options.seed);
    const std::size_t ns = s.sample_ids.size();
    std::vector<double> drawn(ns), rho, A;
    for (int b = 0; b < options.bootstrap; ++b) {
        for (auto& d : drawn) d = s.sample_ids[random.below(ns)];
        const CurveSet rep = curves_from_samples(s, drawn);
        const Curve* c = nullptr;
        for (const auto& x : rep.curves)
            if (x.eps1 == curve.eps1) c = &x;
        if (!c) continue;
        Curve fit_curve;
        fit_curve.eps1 = curve.eps1;
        for (const auto& p : used) {
            auto it = std::find_if(c->points.begin(), c->points.end(), [&](const Point& q) { return q.level == p.level; });
            if (it == c->points.end() || !(it->y > 0)) continue;
            Point q = *it;
            q.yerr = p.yerr / p.y * q.y; // the data's relative error
            fit_curve.points.push_back(q);
        }
        if (fit_curve.points.size() != used.size()) continue;
        PowerLawRange all; // the points are already chosen
        all.keep_whole_cell = true;
        const PowerLaw f = fit_power_law(fit_curve, all, false);
        rho.push_back(f.rho);
        A.push_back(f.A);
    }
    if (rho.size() < 10 || 2 * rho.size() < static_cast<std::size_t>(options.bootstrap))
        throw Failure("the bootstrap gave " + std::to_string(rho.size()) + " fits of " +
                      std::to_string(options.bootstrap) + " replicates");
    auto sd = [](const std::vector<double>& x) {
        double m = 0, ss = 0;
        for (double v : x) m += v;
        m /= static_cast<double>(x.size());
        for (double v : x) ss += (v - m) * (v - m);
        return std::sqrt(ss / static_cast<double>(x.size() - 1));
    };
    r.boot_err = sd(rho);
    r.boot_A_err = sd(A);
    r.replicates = rho.size();
    return r;
}

void write_slope(std::ostream& out, const SlopeResult& r)
{
    std::string text = r.boot_err ? "# errors bootstrap\n" : "# errors lsq\n";
    text += "# eps1 ";
    io::append_number(text, r.eps1);
    text += "\n# param value err\n";
    auto row = [&](const char* name, double v, double e) { io::append_param_row(text, name, v, e); };
    const PowerLaw& f = r.fit;
    row("rho", f.rho, r.boot_err ? *r.boot_err : f.rho_err);
    row("A", f.A, r.boot_A_err ? *r.boot_A_err : f.A_err);
    row("L_min", f.L_min, 0);
    row("L_max", f.L_max, 0);
    row("npoints", static_cast<double>(f.npoints), 0);
    row("chi2_dof", f.ndf ? f.chi2 / static_cast<double>(f.ndf) : 0, 0);
    if (r.boot_err) {
        row("rho_lsq", f.rho, f.rho_err);
        row("replicates", static_cast<double>(r.replicates), 0);
    }
    out << text;
}

} // namespace gran::scaling
