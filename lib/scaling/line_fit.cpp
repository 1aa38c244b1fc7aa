#include "scaling/line_fit.hpp"

#include <cmath>
#include <cstddef>

namespace gran::scaling {

LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> w)
{
    double W = 0, Wx = 0, Wxx = 0, Wy = 0, Wxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        W += w[k];
        Wx += w[k] * x[k];
        Wxx += w[k] * x[k] * x[k];
        Wy += w[k] * y[k];
        Wxy += w[k] * x[k] * y[k];
    }
    LineFit f;
    const double D = W * Wxx - Wx * Wx;
    if (!(D > 0)) {
        f.a = Wy / W;
        f.chi2 = INFINITY;
        return f;
    }
    f.ok = true;
    f.b = (W * Wxy - Wx * Wy) / D;
    f.a = (Wxx * Wy - Wx * Wxy) / D;
    f.var_b = W / D;
    f.var_a = Wxx / D;
    for (std::size_t k = 0; k < x.size(); ++k) {
        const double r = y[k] - f.a - f.b * x[k];
        f.chi2 += w[k] * r * r;
    }
    return f;
}

} // namespace gran::scaling
