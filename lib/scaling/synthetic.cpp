#include "scaling/synthetic.hpp"

#include <cmath>

namespace gran::scaling {

double normal(Random& random)
{
    double u1 = random.uniform();
    while (u1 <= 0) u1 = random.uniform();
    const double u2 = random.uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

CurveSet make_family(const SyntheticFamily& f, Random* noise)
{
    CurveSet set;
    set.source.assign("synthetic");
    set.column.assign(1, 'y');
    for (double e : f.eps1) {
        Curve c;
        c.eps1 = e;
        const double delta = (f.ec - e) / f.ec;
        const int levels = f.scales.empty() ? f.levels : static_cast<int>(f.scales.size());
        for (int k = 0; k < levels; ++k) {
            Point p;
            p.L = f.scales.empty() ? f.L0 * std::pow(f.ratio, k) : f.scales[k];
            p.y = std::pow(p.L, -f.rho) * f.H(p.L * std::pow(delta, f.nu));
            const double s = f.rel_err * (f.err_factor ? f.err_factor(k) : 1.0);
            if (noise) p.y *= std::exp(s * normal(*noise));
            p.yerr = s * p.y;
            p.level = levels - 1 - k;
            p.mesh = k == 0;
            c.points.push_back(p);
        }
        set.curves.push_back(std::move(c));
    }
    return set;
}

SyntheticFamily project_family(double rho, double nu, double ec, double rel_err)
{
    SyntheticFamily f;
    f.rho = rho;
    f.nu = nu;
    f.ec = ec;
    f.eps1.clear();
    for (double delta : {0.9, 0.8, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05}) f.eps1.push_back(ec * (1 - delta));
    f.scales = {0.2};
    for (int k = 8; k >= 0; --k) f.scales.push_back(66.7 / std::pow(2.0, k));
    f.H = [rho](double x) { return 1 + std::pow(x, rho); };
    f.rel_err = rel_err;
    return f;
}

} // namespace gran::scaling
