#include "strain/precision.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "core/random.hpp"
#include "io/numbers.hpp"

namespace gran::strain {

int significant_digits(double x)
{
    if (x == 0 || !std::isfinite(x)) return 0;
    // Printing with k digits reproduces x for every k at or above the answer: bisect.
    auto exact_with = [x](int k) {
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific, k - 1);
        double back = 0;
        std::from_chars(buf, r.ptr, back);
        return back == x;
    };
    int lo = 1, hi = 17;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (exact_with(mid)) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

Rounding coordinate_rounding(const std::vector<double>& x, const std::vector<double>& y)
{
    // The file's precision is the median digit count: exact values such as 0 or 2.5 print
    // short in any file and must not pass for rounding in a full-precision one.
    Rounding r;
    std::vector<int> digits;
    digits.reserve(x.size() + y.size());
    for (const auto* v : {&x, &y})
        for (double value : *v)
            if (value != 0) digits.push_back(significant_digits(value));
    if (digits.empty()) return r;
    std::nth_element(digits.begin(), digits.begin() + digits.size() / 2, digits.end());
    r.digits = digits[digits.size() / 2];
    if (r.digits >= 15) return r; // full precision: the rounding is below any displacement
    double sum = 0;
    std::size_t n = 0;
    for (const auto* v : {&x, &y})
        for (double value : *v) {
            ++n;
            if (value == 0) continue;
            const double q = std::pow(10.0, std::floor(std::log10(std::abs(value))) - r.digits + 1);
            sum += q * q / 12;
        }
    r.rms = std::sqrt(sum / static_cast<double>(n));
    return r;
}

PrecisionEstimate estimate_precision(const DisplacementField& d, const Rounding& a, const Rounding& b)
{
    PrecisionEstimate e;
    e.digits = std::min(a.digits, b.digits);
    e.sigma_u = std::hypot(a.rms, b.rms);
    const std::size_t n = d.size();
    if (n == 0) return e;
    // Non-affine part: u minus the displacement of the cell's affine map, mean removed.
    std::vector<double> fx(n), fy(n);
    double mx = 0, my = 0;
    const double sx = d.box2.lx() / d.box.lx(), sy = d.box2.ly() / d.box.ly();
    for (std::size_t i = 0; i < n; ++i) {
        fx[i] = d.u[i] - ((d.x[i] - d.box.xlo) * (sx - 1) + d.box2.xlo - d.box.xlo);
        fy[i] = d.v[i] - ((d.y[i] - d.box.ylo) * (sy - 1) + d.box2.ylo - d.box.ylo);
        mx += fx[i];
        my += fy[i];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) ss += (fx[i] - mx) * (fx[i] - mx) + (fy[i] - my) * (fy[i] - my);
    e.fluct_rms = std::sqrt(ss / (2.0 * static_cast<double>(n)));
    return e;
}

void estimate_gradient_bias(PrecisionEstimate& e, const TriangleField& f)
{
    if (!f.has_vertices || f.size() == 0) return;
    // Draw the rounding noise of the three vertex displacements (Gaussian, sigma_u per
    // component; fixed seed, so the warning is reproducible), push it through each
    // triangle's shape-function gradients, and compare the means over triangles of |div|
    // and shear (gran-cg's mesh row) with and without it.
    constexpr int draws = 4;
    Random rng(20261221);
    auto gauss = [&rng] { // Box-Muller on the project's own uniform
        const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
        return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    };
    double sum_div = 0, sum_shear = 0, noisy_div = 0, noisy_shear = 0;
    std::size_t count = 0;
    for (std::size_t t = 0; t < f.size(); ++t) {
        const double* p = &f.vertices[6 * t];
        const double twice_area = (p[2] - p[0]) * (p[5] - p[1]) - (p[4] - p[0]) * (p[3] - p[1]);
        if (!(f.area[t] > 0) || !(std::abs(twice_area) > 0)) continue;
        // grad phi_v = perp(opposite edge) / 2A.
        const double gx[3] = {(p[3] - p[5]) / twice_area, (p[5] - p[1]) / twice_area, (p[1] - p[3]) / twice_area};
        const double gy[3] = {(p[4] - p[2]) / twice_area, (p[0] - p[4]) / twice_area, (p[2] - p[0]) / twice_area};
        const Gradient& g = f.grad[t];
        ++count;
        sum_div += std::abs(divergence(g));
        sum_shear += shear(g);
        for (int k = 0; k < draws; ++k) {
            Gradient n = g;
            for (int v = 0; v < 3; ++v) {
                const double eu = e.sigma_u * gauss(), ev = e.sigma_u * gauss();
                n.dudx += eu * gx[v];
                n.dudy += eu * gy[v];
                n.dvdx += ev * gx[v];
                n.dvdy += ev * gy[v];
            }
            noisy_div += std::abs(divergence(n)) / draws;
            noisy_shear += shear(n) / draws;
        }
    }
    if (count == 0 || !(sum_div > 0) || !(sum_shear > 0)) return;
    e.div_bias = std::max(0.0, noisy_div / sum_div - 1);
    e.shear_bias = std::max(0.0, noisy_shear / sum_shear - 1);
}

namespace {
/// Two significant digits: enough for a warning, and stable across builds.
std::string short_number(double v)
{
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 2);
    return std::string(buf, r.ptr);
}
} // namespace

std::string precision_warning(const PrecisionEstimate& e, double threshold)
{
    if (e.sigma_u <= 0 || e.fluct_rms <= 0) return "";
    const double ratio = e.sigma_u / e.fluct_rms;
    auto pct = [](double v) {
        if (v >= 1) return std::string("over 100 %");
        std::string s(1, '+');
        s += io::to_text(std::round(v * 1000) / 10);
        s += " %";
        return s;
    };
    std::string head = "warning: coordinates carry about " + std::to_string(e.digits) +
                       " significant digits; their rounding (RMS " + short_number(e.sigma_u) +
                       " per displacement component) is " + io::to_text(std::round(ratio * 1000) / 10) +
                       " % of the non-affine displacement (RMS " + short_number(e.fluct_rms) + ")";
    if (e.shear_bias >= 0) {
        if (std::max(e.shear_bias, e.div_bias) < threshold) return "";
        return head + ": it biases the triangles' mean shear by about " + pct(e.shear_bias) + " and mean |div| by " +
               pct(e.div_bias) + " or more (write dumps with dump_modify format float %.17g)";
    }
    if (ratio < threshold) return "";
    return head + "; triangle gradients amplify it (gran-grad estimates the bias; write dumps with "
                  "dump_modify format float %.17g)";
}

} // namespace gran::strain
