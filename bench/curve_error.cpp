// Compares macroscopic curves (gran-biaxial --curve tables) of the same samples
// run with different settings: RMS differences of tau and epsv over the common
// strain range, the shift of the contraction peak eps_cv, and the relative change
// of the peak deviator. With --spread, reports the same quantities' sample-to-sample
// spread within one set instead.
//
//   curve_error REF_1,...,REF_n TEST_1,...,TEST_n   -> err_tau_rms err_epsv_rms err_eps_cv err_tau_peak
//   curve_error --spread CURVE_1,...,CURVE_n        -> the same columns, as standard deviations
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/table.hpp"

namespace {

struct Curve {
    std::vector<double> eps1, tau, epsv;
};

Curve read_curve(const std::string& path)
{
    auto t = gran::io::read_table(path);
    return {t.column_values("eps1"), t.column_values("tau"), t.column_values("epsv")};
}

std::vector<std::string> split(const std::string& s)
{
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    return out;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at)
{
    auto it = std::lower_bound(x.begin(), x.end(), at);
    if (it == x.begin()) return y.front();
    if (it == x.end()) return y.back();
    std::size_t k = static_cast<std::size_t>(it - x.begin());
    double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + w * (y[k] - y[k - 1]);
}

/// eps1 at the maximum of epsv after a running mean over +-window in eps1
/// (the raw curve is noisy at small N, the maximum of the smoothed one is not).
double eps_cv(const Curve& c, double window)
{
    double best = -INFINITY, at = 0;
    std::size_t lo = 0, hi = 0;
    double sum = 0;
    for (std::size_t i = 0; i < c.eps1.size(); ++i) {
        while (hi < c.eps1.size() && c.eps1[hi] <= c.eps1[i] + window) sum += c.epsv[hi++];
        while (c.eps1[lo] < c.eps1[i] - window) sum -= c.epsv[lo++];
        double mean = sum / static_cast<double>(hi - lo);
        if (mean > best) { best = mean; at = c.eps1[i]; }
    }
    return at;
}

double tau_peak(const Curve& c) { return *std::max_element(c.tau.begin(), c.tau.end()); }

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v)
{
    double m = mean(v), s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0;
}

} // namespace

int main(int argc, char** argv)
{
    try {
        const double window = 5e-4;
        std::printf("# err_tau_rms err_epsv_rms err_eps_cv err_tau_peak\n");
        if (argc == 3 && std::string(argv[1]) == "--spread") {
            std::vector<Curve> cs;
            for (const auto& p : split(argv[2])) cs.push_back(read_curve(p));
            const Curve& base = cs.front();
            double end = INFINITY;
            for (const auto& c : cs) end = std::min(end, c.eps1.back());
            double s_tau = 0, s_epsv = 0;
            std::size_t n = 0;
            for (std::size_t i = 0; i < base.eps1.size() && base.eps1[i] <= end; ++i, ++n) {
                std::vector<double> t, v;
                for (const auto& c : cs) {
                    t.push_back(interpolate(c.eps1, c.tau, base.eps1[i]));
                    v.push_back(interpolate(c.eps1, c.epsv, base.eps1[i]));
                }
                s_tau += std::pow(stddev(t), 2);
                s_epsv += std::pow(stddev(v), 2);
            }
            std::vector<double> cv, pk;
            for (const auto& c : cs) {
                cv.push_back(eps_cv(c, window));
                pk.push_back(tau_peak(c));
            }
            std::printf("%.6g %.6g %.6g %.6g\n", std::sqrt(s_tau / n), std::sqrt(s_epsv / n), stddev(cv),
                        stddev(pk) / mean(pk));
            return 0;
        }
        if (argc != 3) {
            std::fprintf(stderr, "usage: curve_error REF,... TEST,...  |  curve_error --spread CURVE,...\n");
            return 2;
        }
        auto refs = split(argv[1]), tests = split(argv[2]);
        if (refs.size() != tests.size()) throw gran::Failure("need as many test curves as reference curves");
        std::vector<double> e_tau, e_epsv, e_cv, e_pk;
        for (std::size_t k = 0; k < refs.size(); ++k) {
            Curve r = read_curve(refs[k]), t = read_curve(tests[k]);
            double end = std::min(r.eps1.back(), t.eps1.back());
            double s_tau = 0, s_epsv = 0;
            std::size_t n = 0;
            for (std::size_t i = 0; i < r.eps1.size() && r.eps1[i] <= end; ++i, ++n) {
                s_tau += std::pow(interpolate(t.eps1, t.tau, r.eps1[i]) - r.tau[i], 2);
                s_epsv += std::pow(interpolate(t.eps1, t.epsv, r.eps1[i]) - r.epsv[i], 2);
            }
            e_tau.push_back(std::sqrt(s_tau / n));
            e_epsv.push_back(std::sqrt(s_epsv / n));
            e_cv.push_back(std::abs(eps_cv(t, window) - eps_cv(r, window)));
            e_pk.push_back(std::abs(tau_peak(t) / tau_peak(r) - 1));
        }
        std::printf("%.6g %.6g %.6g %.6g\n", mean(e_tau), mean(e_epsv), mean(e_cv), mean(e_pk));
        return 0;
    } catch (const gran::InputError& e) {
        std::fprintf(stderr, "curve_error: %s\n", e.located().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "curve_error: %s\n", e.what());
    }
    return 1;
}
