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
        for (int k = 0; k < f.levels; ++k) {
            Point p;
            p.L = f.L0 * std::pow(f.ratio, k);
            p.y = std::pow(p.L, -f.rho) * f.H(p.L * std::pow(delta, f.nu));
            const double s = f.rel_err * (f.err_factor ? f.err_factor(k) : 1.0);
            if (noise) p.y *= std::exp(s * normal(*noise));
            p.yerr = s * p.y;
            p.level = f.levels - 1 - k;
            p.mesh = k == 0;
            c.points.push_back(p);
        }
        set.curves.push_back(std::move(c));
    }
    return set;
}

} // namespace gran::scaling
