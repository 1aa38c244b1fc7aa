#include "strain/correlation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <unsupported/Eigen/FFT>

#include "core/error.hpp"
#include "io/numbers.hpp"
#include "io/table.hpp"
#include "strain/coarse.hpp"

namespace gran::strain {

CorrField parse_corr_field(const std::string& name)
{
    if (name == "div") return CorrField::div;
    if (name == "shear") return CorrField::shear;
    throw UsageError("--field: unknown field '" + name + "' (known: div, shear)");
}

int default_correlation_level(std::size_t triangles)
{
    int k = 0;
    while (k < 10 && (std::size_t{1} << (2 * (k + 1))) <= 4 * triangles) ++k;
    return k;
}

std::vector<double> periodic_autocorrelation(const std::vector<double>& grid, std::size_t side)
{
    if (side == 0 || (side & (side - 1)) != 0 || grid.size() != side * side)
        throw Failure("periodic_autocorrelation: the grid must be side x side with side a power of 2");
    using cplx = std::complex<double>;
    Eigen::FFT<double> fft;
    std::vector<cplx> a(grid.begin(), grid.end()), line(side), out(side);
    // 2D transform: rows, then columns.
    auto transform = [&](bool forward) {
        for (std::size_t y = 0; y < side; ++y) {
            std::copy(a.begin() + static_cast<std::ptrdiff_t>(y * side), a.begin() + static_cast<std::ptrdiff_t>((y + 1) * side),
                      line.begin());
            forward ? fft.fwd(out, line) : fft.inv(out, line);
            std::copy(out.begin(), out.end(), a.begin() + static_cast<std::ptrdiff_t>(y * side));
        }
        for (std::size_t x = 0; x < side; ++x) {
            for (std::size_t y = 0; y < side; ++y) line[y] = a[y * side + x];
            forward ? fft.fwd(out, line) : fft.inv(out, line);
            for (std::size_t y = 0; y < side; ++y) a[y * side + x] = out[y];
        }
    };
    transform(true);
    for (auto& z : a) z = std::norm(z);  // |F|²: the transform of Σ_c g_c g_{c+d}
    transform(false);                     // Eigen's inverse divides by n per axis
    std::vector<double> c(side * side);
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = a[i].real();
    return c;
}

namespace {

std::size_t cell_index(double c, double lo, double length, std::size_t side)
{
    double s = (c - lo) / length;
    s -= std::floor(s);
    auto k = static_cast<std::size_t>(s * static_cast<double>(side));
    return k < side ? k : side - 1;
}

} // namespace

LagCorrelation lag_correlation(const TriangleField& f, CorrField field, int level, bool subtract_mean)
{
    if (level < 0 || level > 10) throw UsageError("--level must be between 0 and 10");
    TriangleField g = f;
    if (subtract_mean) subtract_mean_gradient(g);
    LagCorrelation out;
    out.level = level;
    out.side = std::size_t{1} << level;
    out.lx = f.box.lx();
    out.ly = f.box.ly();
    out.wx = out.lx / static_cast<double>(out.side);
    out.wy = out.ly / static_cast<double>(out.side);
    const std::size_t n = out.side * out.side;
    std::vector<double> A(n, 0.0), S1(n, 0.0), S2(field == CorrField::shear ? n : 0, 0.0);
    for (std::size_t t = 0; t < g.size(); ++t) {
        const std::size_t c = cell_index(g.cy[t], g.box.ylo, out.ly, out.side) * out.side +
                              cell_index(g.cx[t], g.box.xlo, out.lx, out.side);
        const double a = g.area[t];
        const Gradient& G = g.grad[t];
        A[c] += a;
        if (field == CorrField::div) S1[c] += a * (G.dudx + G.dvdy);
        else {
            S1[c] += a * (G.dudx - G.dvdy);
            S2[c] += a * (G.dudy + G.dvdx);
        }
    }
    std::vector<double> num = periodic_autocorrelation(S1, out.side);
    if (field == CorrField::shear) {
        const auto b = periodic_autocorrelation(S2, out.side);
        for (std::size_t i = 0; i < n; ++i) num[i] += b[i];
    }
    out.weight = periodic_autocorrelation(A, out.side);
    // Relative to the largest pair weight, FFT rounding is ~1e-16: below 1e-12 no pair.
    const double wmax = out.weight[0];
    if (!(wmax > 0)) throw Failure("the triangles have no area: no correlation");
    out.C.assign(n, 0.0);
    const double c0 = num[0] / out.weight[0];
    if (!(c0 > 0)) throw Failure("the field is zero everywhere (after subtracting its mean): no correlation");
    for (std::size_t i = 0; i < n; ++i) {
        if (out.weight[i] <= 1e-12 * wmax) {
            out.weight[i] = 0;
            continue;
        }
        out.C[i] = num[i] / out.weight[i] / c0;
    }
    return out;
}

RadialCorrelation radial_average(const LagCorrelation& c, double bin, double r_max)
{
    if (!(bin > 0)) throw UsageError("--bin must be positive");
    RadialCorrelation out;
    out.bin = bin;
    const std::size_t nb = static_cast<std::size_t>(std::floor(r_max / bin + 0.5)) + 1;
    std::vector<double> sw(nb, 0.0), swc(nb, 0.0), swr(nb, 0.0);
    std::vector<std::size_t> count(nb, 0);
    const auto side = static_cast<long>(c.side);
    for (long dy = 0; dy < side; ++dy)
        for (long dx = 0; dx < side; ++dx) {
            const std::size_t i = static_cast<std::size_t>(dy * side + dx);
            const double w = c.weight[i];
            if (!(w > 0)) continue;
            // Minimum image of the lag.
            const long mx = dx <= side / 2 ? dx : dx - side, my = dy <= side / 2 ? dy : dy - side;
            const double r = std::hypot(static_cast<double>(mx) * c.wx, static_cast<double>(my) * c.wy);
            if (r > r_max) continue;
            const auto b = static_cast<std::size_t>(std::floor(r / bin + 0.5));
            if (b >= nb) continue;
            sw[b] += w;
            swc[b] += w * c.C[i];
            swr[b] += w * r;
            ++count[b];
        }
    for (std::size_t b = 0; b < nb; ++b) {
        if (!(sw[b] > 0)) continue;
        out.index.push_back(b);
        out.r.push_back(swr[b] / sw[b]);
        out.C.push_back(swc[b] / sw[b]);
        out.lags.push_back(count[b]);
    }
    return out;
}

std::optional<double> correlation_length(const std::vector<double>& r, const std::vector<double>& C, double threshold)
{
    for (std::size_t k = 0; k < r.size(); ++k) {
        if (C[k] > threshold) continue;
        if (k == 0) return r[0];
        return r[k - 1] + (r[k] - r[k - 1]) * (C[k - 1] - threshold) / (C[k - 1] - C[k]);
    }
    return std::nullopt;
}

EnsembleCorrelation ensemble_correlation(const std::vector<TriangleField>& samples, const CorrelationOptions& o)
{
    if (samples.empty()) throw Failure("no triangle table given");
    if (!(o.length_unit > 0)) throw UsageError("--length-unit must be positive");
    EnsembleCorrelation e;
    e.n = samples.size();
    e.level = o.level ? *o.level : default_correlation_level(samples.front().size());
    const double cell0 = std::max(samples.front().box.lx(), samples.front().box.ly()) / std::ldexp(1.0, e.level);
    const double bin = o.bin ? *o.bin * o.length_unit : cell0;
    double r_max = 1e300;
    for (const auto& s : samples) r_max = std::min(r_max, std::min(s.box.lx(), s.box.ly()) / 2);
    const double threshold = std::exp(-1.0);
    const std::size_t nb = static_cast<std::size_t>(std::floor(r_max / bin + 0.5)) + 1;
    std::vector<std::vector<double>> C(nb), R(nb);
    std::vector<std::size_t> lags(nb, 0), present(nb, 0);
    std::vector<double> xis;
    for (const auto& s : samples) {
        const auto rad = radial_average(lag_correlation(s, o.field, e.level, o.subtract_mean), bin, r_max);
        for (std::size_t k = 0; k < rad.index.size(); ++k) {
            const std::size_t b = rad.index[k];
            C[b].push_back(rad.C[k]);
            R[b].push_back(rad.r[k]);
            lags[b] += rad.lags[k];
            ++present[b];
        }
        if (auto x = correlation_length(rad.r, rad.C, threshold)) xis.push_back(*x);
    }
    const double n = static_cast<double>(e.n);
    for (std::size_t b = 0; b < nb; ++b) {
        if (present[b] != e.n) continue; // a bin every sample has
        double m = 0, mr = 0, ss = 0;
        for (std::size_t s = 0; s < e.n; ++s) m += C[b][s] / n, mr += R[b][s] / n;
        for (double v : C[b]) ss += (v - m) * (v - m);
        e.r.push_back(mr / o.length_unit);
        e.C.push_back(m);
        e.C_err.push_back(e.n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0);
        e.lags.push_back(lags[b]);
    }
    e.bin = bin / o.length_unit;
    e.cell = cell0 / o.length_unit;
    e.r_max = r_max / o.length_unit;
    e.xi = correlation_length(e.r, e.C, threshold);
    e.n_xi = xis.size();
    if (xis.size() > 1) {
        double m = 0, ss = 0;
        for (double x : xis) m += x;
        m /= static_cast<double>(xis.size());
        for (double x : xis) ss += (x - m) * (x - m);
        const double k = static_cast<double>(xis.size());
        e.xi_err = std::sqrt(ss / (k - 1) / k) / o.length_unit;
    }
    return e;
}

namespace {

std::vector<std::string> with_tags(std::vector<std::string> cols, const std::vector<CorrTag>& tags)
{
    for (const auto& [name, v] : tags) {
        if (std::find(cols.begin(), cols.end(), name) != cols.end())
            throw UsageError("--tag " + name + ": the table already has a column of that name");
        cols.push_back(name);
    }
    return cols;
}

} // namespace

void write_correlation(std::ostream& out, const EnsembleCorrelation& e, const std::vector<CorrTag>& tags)
{
    io::TableWriter w(out, with_tags({"r", "C", "C_err", "lags", "n"}, tags));
    if (e.xi) w.meta("xi", std::vector<double>{*e.xi, e.xi_err});
    else {
        std::string bound = "lower-bound ";
        io::append_number(bound, e.r_max);
        w.meta("xi", bound);
    }
    w.meta("bin", std::vector<double>{e.bin});
    w.meta("cellsize", std::vector<double>{e.cell});
    w.meta("level", std::vector<double>{static_cast<double>(e.level)});
    std::vector<double> v;
    for (std::size_t k = 0; k < e.r.size(); ++k) {
        v = {e.r[k], e.C[k], e.C_err[k], static_cast<double>(e.lags[k]), static_cast<double>(e.n)};
        for (const auto& t : tags) v.push_back(t.second);
        w.row(v);
    }
    w.finish();
}

void write_correlation_summary(std::ostream& out, const EnsembleCorrelation& e, const std::vector<CorrTag>& tags)
{
    io::TableWriter w(out, with_tags({"xi", "xi_err", "found", "bin", "cell", "level", "n", "n_xi"}, tags));
    std::vector<double> v{e.xi ? *e.xi : e.r_max, e.xi_err, e.xi ? 1.0 : 0.0, e.bin, e.cell,
                          static_cast<double>(e.level), static_cast<double>(e.n), static_cast<double>(e.n_xi)};
    for (const auto& t : tags) v.push_back(t.second);
    w.row(v);
    w.finish();
}

} // namespace gran::strain
