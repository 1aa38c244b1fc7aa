// Weighted least squares of a straight line: the one fit behind the power law over a
// range of scales (fit_power_law: gran-slope) and each trial break of the broken power
// law (fit_crossover: gran-crossover), both straight lines in log space.
#pragma once
#include <span>

namespace gran::scaling {

/// y = a + b x fitted with weights w (1 / sigma², sigma the standard error of y).
/// With the sums W = Σw, Wx = Σwx, Wxx = Σwx², Wy = Σwy, Wxy = Σwxy and
/// D = W Wxx − Wx²: b = (W Wxy − Wx Wy) / D, a = (Wxx Wy − Wx Wxy) / D, and their
/// variances from the weights alone var_b = W / D, var_a = Wxx / D (not scaled by
/// chi2 / ndf: the caller decides). chi2 = Σ w (y − a − b x)².
struct LineFit {
    double a = 0, b = 0;
    double var_a = 0, var_b = 0;
    double chi2 = 0;
    /// D > 0: the x span a range. Otherwise (every x the same, or no weight) a is the
    /// weighted mean of y, b and the variances are 0 and chi2 is infinite.
    bool ok = false;
};

/// x, y and w of the same length, w > 0.
LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> w);

} // namespace gran::scaling
