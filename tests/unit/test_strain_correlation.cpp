// Tests of lib/strain/correlation: the FFT autocorrelation against the direct sum, a
// field correlated across the periodic boundary, white noise, and planted correlations
// of known length recovered as xi.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "strain/correlation.hpp"

using namespace gran;

namespace {

double normal(Random& rng)
{
    const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

/// n × n squares of side 1 with origin (x0, y0), two triangles each (area 1/2, centroids
/// at 1/3 and 2/3 of the diagonal); value(i, j) gives both triangles of square (i, j)
/// the gradient dudx = value: divergence value, shear pair (s1, s2) = (value, 0).
template <class F>
strain::TriangleField lattice(std::size_t n, F value, double x0 = 0, double y0 = 0)
{
    strain::TriangleField f;
    f.box = {x0, x0 + static_cast<double>(n), y0, y0 + static_cast<double>(n)};
    f.box2 = f.box;
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i)
            for (double s : {1.0 / 3, 2.0 / 3}) {
                f.cx.push_back(x0 + static_cast<double>(i) + s);
                f.cy.push_back(y0 + static_cast<double>(j) + 1 - s);
                f.area.push_back(0.5);
                const double v = value(i, j);
                f.grad.push_back({v, 0, 0, 0});
            }
    return f;
}

/// A periodic Gaussian-smoothed white noise on an n × n grid: kernel exp(-r²/(2 s²)),
/// separable (rows, then columns). Its covariance is exp(-r²/(4 s²)): C = 1/e at r = 2 s.
std::vector<double> smoothed_noise(std::size_t n, double s, Random& rng)
{
    std::vector<double> w(n * n), t(n * n, 0.0), out(n * n, 0.0);
    for (auto& x : w) x = normal(rng);
    const int R = static_cast<int>(std::ceil(5 * s));
    std::vector<double> k(2 * R + 1);
    for (int d = -R; d <= R; ++d) k[d + R] = std::exp(-d * d / (2 * s * s));
    const auto N = static_cast<long>(n);
    auto wrap = [&](long i) { return static_cast<std::size_t>(((i % N) + N) % N); };
    for (long y = 0; y < N; ++y)
        for (long x = 0; x < N; ++x)
            for (int d = -R; d <= R; ++d) t[y * N + x] += k[d + R] * w[y * N + wrap(x + d)];
    for (long y = 0; y < N; ++y)
        for (long x = 0; x < N; ++x)
            for (int d = -R; d <= R; ++d) out[y * N + x] += k[d + R] * t[wrap(y + d) * n + x];
    return out;
}

} // namespace

TEST_CASE("the FFT autocorrelation equals the direct periodic double sum", "[strain][correlation]")
{
    Random rng(3);
    const std::size_t side = 8;
    std::vector<double> g(side * side);
    for (auto& x : g) x = rng.uniform(-1, 1);
    const auto c = strain::periodic_autocorrelation(g, side);
    for (std::size_t dy = 0; dy < side; ++dy)
        for (std::size_t dx = 0; dx < side; ++dx) {
            double direct = 0;
            for (std::size_t y = 0; y < side; ++y)
                for (std::size_t x = 0; x < side; ++x)
                    direct += g[y * side + x] * g[((y + dy) % side) * side + (x + dx) % side];
            REQUIRE(c[dy * side + dx] == Approx(direct).margin(1e-12));
        }
    CHECK_THROWS_AS(strain::periodic_autocorrelation(std::vector<double>(36), 6), Failure);
}

TEST_CASE("a stripe across the periodic boundary: C is the triangle wave of a square wave", "[strain][correlation]")
{
    // +1 on the columns i < 16 or i >= 48 (one stripe, split by the boundary), -1 on the
    // others: mean zero, and C(dx, dy) = 1 - 4 |dx| / 64 for the minimum-image |dx|, any dy.
    auto f = lattice(64, [](std::size_t i, std::size_t) { return (i < 16 || i >= 48) ? 1.0 : -1.0; }, -5, 2);
    const auto c = strain::lag_correlation(f, strain::CorrField::div, 6);
    REQUIRE(c.side == 64);
    for (std::size_t dy : {0, 5, 63})
        for (std::size_t dx : {0, 1, 10, 32, 40, 63}) {
            const double m = static_cast<double>(dx <= 32 ? dx : 64 - dx);
            INFO("dx " << dx << " dy " << dy);
            REQUIRE(c.C[dy * 64 + dx] == Approx(1 - 4 * m / 64).margin(1e-12));
        }
    // The same field shifted by half the cell (the stripe now inside): the same C.
    auto g = lattice(64, [](std::size_t i, std::size_t) { return (i >= 16 && i < 48) ? 1.0 : -1.0; }, -5, 2);
    const auto d = strain::lag_correlation(g, strain::CorrField::div, 6);
    for (std::size_t i = 0; i < d.C.size(); ++i) REQUIRE(d.C[i] == Approx(c.C[i]).margin(1e-12));
    // Radially: the lags along x and y mix, C(r) is still 1 at r = 0 and falls.
    const auto rad = strain::radial_average(c, 1, 32);
    REQUIRE(rad.index.front() == 0);
    CHECK(rad.C.front() == Approx(1).margin(1e-12));
    CHECK(rad.lags.front() == 1);
    CHECK(rad.C[1] < 1);
}

TEST_CASE("white noise: C vanishes beyond the zero lag and xi lies below the bin width", "[strain][correlation]")
{
    Random rng(9);
    std::vector<double> v(128 * 128 * 2);
    for (auto& x : v) x = normal(rng);
    strain::TriangleField f = lattice(128, [](std::size_t, std::size_t) { return 0.0; });
    for (std::size_t t = 0; t < f.size(); ++t) f.grad[t] = {v[t] + 1, 0.3, -0.2, 0.5}; // plus an affine part
    REQUIRE(strain::default_correlation_level(f.size()) == 8); // cells of half a square
    strain::CorrelationOptions o;
    const auto e = strain::ensemble_correlation({f}, o);
    CHECK(e.level == 8);
    CHECK(e.bin == Approx(0.5));
    REQUIRE(e.xi);
    CHECK(*e.xi < e.bin);
    CHECK(e.C.front() == Approx(1).margin(1e-12));
    for (std::size_t k = 1; k < e.C.size(); ++k) {
        INFO("r " << e.r[k]);
        // 32 768 independent values: |C| of a few pair sums is ~1/sqrt(pairs) ≲ 0.02.
        REQUIRE(std::abs(e.C[k]) < 0.03);
    }
    // Subtracting the mean matters: the raw field's C is dominated by its mean (dudx = 1).
    o.subtract_mean = false;
    const auto raw = strain::ensemble_correlation({f}, o);
    CHECK(raw.C[5] > 0.5);
}

TEST_CASE("planted Gaussian correlations: xi = 2 s is recovered", "[strain][correlation]")
{
    // Four samples of a 128 × 128 smoothed noise (s = 3): C(r) = exp(-r²/36), 1/e at r = 6.
    // About 4 (128/6)² ≈ 1800 independent patches: xi to a few per cent.
    for (auto field : {strain::CorrField::div, strain::CorrField::shear}) {
        std::vector<strain::TriangleField> samples;
        Random rng(field == strain::CorrField::div ? 21 : 22);
        for (int s = 0; s < 4; ++s) {
            const auto g = smoothed_noise(128, 3, rng);
            samples.push_back(lattice(128, [&](std::size_t i, std::size_t j) { return g[j * 128 + i]; }, 0.5, -7));
        }
        strain::CorrelationOptions o;
        o.field = field;
        o.level = 7; // one square per cell
        o.bin = 1;
        o.length_unit = 1;
        const auto e = strain::ensemble_correlation(samples, o);
        REQUIRE(e.xi);
        INFO("xi " << *e.xi << " +- " << e.xi_err);
        CHECK(*e.xi == Approx(6).epsilon(0.08));
        CHECK(e.xi_err > 0);
        CHECK(e.xi_err < 0.6);
        CHECK(e.n_xi == 4);
        // The curve itself near r = 3: exp(-1/4) = 0.78.
        for (std::size_t k = 0; k < e.r.size(); ++k)
            if (std::abs(e.r[k] - 3) < 0.5) CHECK(e.C[k] == Approx(std::exp(-e.r[k] * e.r[k] / 36)).margin(0.06));
        // In units of 2: xi 3.
        o.length_unit = 2;
        o.bin = 0.5;
        const auto h = strain::ensemble_correlation(samples, o);
        REQUIRE(h.xi);
        CHECK(*h.xi == Approx(*e.xi / 2).epsilon(1e-12));
        CHECK(h.bin == Approx(0.5));
    }
}

TEST_CASE("the correlation length interpolates between the bins around 1/e", "[strain][correlation]")
{
    const double t = std::exp(-1.0);
    auto x = strain::correlation_length({0, 1, 2, 3}, {1, 0.5, 0.2, 0.1}, t);
    REQUIRE(x);
    CHECK(*x == Approx(1 + (0.5 - t) / 0.3));
    CHECK_FALSE(strain::correlation_length({0, 1, 2}, {1, 0.9, 0.5}, t));
    std::ostringstream out;
    strain::EnsembleCorrelation e;
    e.r_max = 12;
    e.n = 1;
    strain::write_correlation_summary(out, e, {{"eps1", 0.003}});
    CHECK(out.str() == "# xi xi_err found bin cell level n n_xi eps1\n12 0 0 0 0 0 1 0 0.003\n");
}
