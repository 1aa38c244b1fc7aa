// Tests of the ensemble response curve and its maxima (scaling/response).
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/table.hpp"
#include "scaling/response.hpp"
#include "scaling/synthetic.hpp"

using namespace gran;
using namespace gran::scaling;

namespace {

/// A sample whose epsv = a - (eps1 - c)^2 / (2 s^2) and tau = b - (eps1 - p)^2 / (2 s^2),
/// on eps1 = k de, k = 0..n-1.
ResponseCurve parabolas(double c, double p, double de = 1e-5, int n = 2001)
{
    ResponseCurve r;
    r.source = "synthetic";
    const double s = 2e-3;
    for (int k = 0; k < n; ++k) {
        const double e = k * de;
        r.eps1.push_back(e);
        r.epsv.push_back(1e-3 - (e - c) * (e - c) / (2 * s * s) * 1e-3);
        r.tau.push_back(2 - (e - p) * (e - p) / (2 * s * s));
    }
    return r;
}

} // namespace

TEST_CASE("the maxima of one parabolic curve are found at their vertices", "[scaling][response]")
{
    // A running mean of a parabola is the same parabola shifted down: the vertex stays.
    const auto e = bin_responses({parabolas(0.003, 0.0072)}, 0);
    CHECK(e.bin == Approx(1e-5));
    for (int h : {0, 10, 100}) {
        const Maximum v = smoothed_maximum(e.eps1, e.epsv[0], h);
        CHECK(v.eps1 == Approx(0.003).margin(1e-9));
    }
    PeakSettings s;
    s.smooth = 1e-3;
    const Peaks p = measure_peaks(e, s);
    CHECK(p.eps_cv.value == Approx(0.003).margin(1e-9));
    CHECK(p.eps_peak.value == Approx(0.0072).margin(1e-9));
    // Smoothing lowers the peak by the mean of (e - p)^2 / (2 s^2) over the window:
    // h^2 (h + 1) (2h + 1) / 6 / (2h + 1) de^2 / (2 s^2), with h = 100 bins.
    const double h = 100, de = 1e-5, sig = 2e-3;
    CHECK(p.tau_peak.value == Approx(2 - (h * (h + 1) / 3) * de * de / (2 * sig * sig)).epsilon(1e-9));
    CHECK(p.errors == "none");
    CHECK(p.eps_cv.err == 0);
}

TEST_CASE("the mean of parabolas with shifted vertices peaks at the mean vertex", "[scaling][response]")
{
    // sum_i -(e - c_i)^2 = -n (e - mean c)^2 + const: the mean curve's vertex is the mean
    // of the vertices; the scatter error is the standard error of the vertices.
    const std::vector<double> c{0.0030, 0.0032, 0.0027};
    std::vector<ResponseCurve> curves;
    for (double ci : c) curves.push_back(parabolas(ci, ci + 0.004));
    const auto e = bin_responses(curves, 0);
    const Peaks p = measure_peaks(e, PeakSettings{});
    const double mean = (0.0030 + 0.0032 + 0.0027) / 3;
    double ss = 0;
    for (double ci : c) ss += (ci - mean) * (ci - mean);
    // the mean vertex lies between grid points: the parabola through the top three
    // points of a parabola is the parabola itself
    CHECK(p.eps_cv.value == Approx(mean).margin(1e-9));
    CHECK(p.eps_peak.value == Approx(mean + 0.004).margin(1e-9));
    CHECK(p.errors == "scatter");
    CHECK(p.eps_cv.err == Approx(std::sqrt(ss / 2 / 3)).margin(1e-6));
}

namespace {

/// 20 parabolic samples with vertices c_i = 0.003 + scatter N(0, 1) (tau's 0.004 later),
/// measured with a 2 000-replicate bootstrap; also the mean of the c_i and the standard
/// error of that mean, sqrt(sum (c_i - c)^2 / n) / sqrt(n), which the bootstrap estimates.
struct VertexEnsemble {
    Peaks peaks;
    double mean = 0, standard_error = 0;
};
VertexEnsemble vertex_ensemble(std::uint64_t seed, double scatter, double de, int n)
{
    Random random(seed);
    std::vector<ResponseCurve> curves;
    std::vector<double> c;
    for (int i = 0; i < 20; ++i) {
        c.push_back(0.003 + scatter * normal(random));
        curves.push_back(parabolas(c.back(), c.back() + 0.004, de, n));
    }
    PeakSettings s;
    s.bootstrap = 2000;
    VertexEnsemble v;
    v.peaks = measure_peaks(bin_responses(curves, 0), s);
    double ss = 0;
    for (double ci : c) v.mean += ci;
    v.mean /= static_cast<double>(c.size());
    for (double ci : c) ss += (ci - v.mean) * (ci - v.mean);
    v.standard_error = std::sqrt(ss / 20) / std::sqrt(20.0);
    return v;
}

} // namespace

TEST_CASE("the bootstrap error of eps_cv is the standard error of the vertices", "[scaling][response]")
{
    // For vertices c_i the bootstrap estimate is the mean of a resample of the c_i;
    // checked within 10 % (the scatter of a 2 000-replicate estimate is about 2 %).
    const VertexEnsemble v = vertex_ensemble(3, 4e-4, 2e-6, 5001);
    CHECK(v.peaks.errors == "bootstrap");
    CHECK(v.peaks.replicates == 2000);
    CHECK(v.peaks.eps_cv.value == Approx(v.mean).margin(1e-9));
    CHECK(v.peaks.eps_cv.err == Approx(v.standard_error).epsilon(0.1));
    CHECK(v.peaks.eps_peak.err == Approx(v.standard_error).epsilon(0.1));
}

TEST_CASE("a vertex scatter far below one bin still has its bootstrap error", "[scaling][response]")
{
    // Vertices 0.5 % of a bin apart: every resample's maximum is the same grid point, so
    // a grid-point estimate would report an error of 0; the vertex between the points
    // gives the standard error of the vertices.
    const VertexEnsemble v = vertex_ensemble(5, 5e-8, 1e-5, 2001);
    CHECK(v.peaks.eps_cv.value == Approx(v.mean).margin(1e-10));
    CHECK(v.peaks.eps_cv.err == Approx(v.standard_error).epsilon(0.1));
}

TEST_CASE("curves are binned on the common eps1 grid, whatever their row offsets", "[scaling][response]")
{
    ResponseCurve a = parabolas(0.003, 0.007), b = parabolas(0.003, 0.007);
    // b is sampled slightly later and runs shorter: only the common bins are kept.
    for (auto& x : b.eps1) x += 2e-7;
    b.eps1.resize(1500), b.epsv.resize(1500), b.tau.resize(1500);
    const auto e = bin_responses({a, b}, 1e-5);
    CHECK(e.eps1.size() == 1500);
    CHECK(e.eps1[10] == Approx(1e-4 + 1e-7));
    const MeanResponse m = mean_response(e);
    CHECK(m.n == 2);
    CHECK(m.tau_err[10] == Approx(0).margin(1e-9));
}

TEST_CASE("a maximum not passed yet, or too few common rows, is an error", "[scaling][response]")
{
    // The vertex at the last row: epsv still rising.
    CHECK_THROWS_AS(measure_peaks(bin_responses({parabolas(0.02, 0.007)}, 0), PeakSettings{}), Failure);
    CHECK_THROWS_AS(measure_peaks(bin_responses({parabolas(0.003, 0.0199)}, 0),
                                  PeakSettings{1e-3, 200, 1, 5}),
                    Failure);
    ResponseCurve a = parabolas(0.003, 0.007, 1e-5, 2);
    CHECK_THROWS_AS(bin_responses({a}, 0), Failure);
    ResponseCurve empty;
    CHECK_THROWS_AS(bin_responses({empty}, 0), InputError);
}

TEST_CASE("a curve table is read by column name", "[scaling][response]")
{
    io::Table t = io::parse_table("# step tau eps1 epsv\n0 0 0 0\n1 0.5 0.001 0.0002\n", "c.txt");
    const ResponseCurve r = read_response(t);
    CHECK(r.eps1 == std::vector<double>{0, 0.001});
    CHECK(r.tau == std::vector<double>{0, 0.5});
    io::Table bad = io::parse_table("# step eps1 epsv\n0 0 0\n", "c.txt");
    CHECK_THROWS_AS(read_response(bad), InputError);
}
