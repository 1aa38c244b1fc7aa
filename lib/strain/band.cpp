#include "strain/band.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/random.hpp"
#include "io/numbers.hpp"

namespace gran::strain {

GridMap grid_map_from_table(const io::Table& t, const std::string& field)
{
    GridMap m;
    m.field = field;
    const auto cell = t.meta_numbers("cell", 2);
    const auto origin = t.meta_numbers("origin", 2);
    const auto level = t.meta_numbers("level", 1);
    if (!(cell[0] > 0) || !(cell[1] > 0)) throw InputError(t.source, 0, "'# cell' must hold two positive lengths");
    if (!(level[0] >= 2 && level[0] <= 11) || level[0] != std::floor(level[0]))
        throw InputError(t.source, 0, "'# level' must be an integer from 2 to 11 (at least 4 cells per side)");
    m.box = {origin[0], origin[0] + cell[0], origin[1], origin[1] + cell[1]};
    m.level = static_cast<int>(level[0]);
    const std::size_t cx = t.column("cx"), cy = t.column("cy"), cv = t.column(field);
    const int n = m.side();
    const double wx = m.box.lx() / n, wy = m.box.ly() / n;
    for (std::size_t r = 0; r < t.rows(); ++r) {
        // The centre of cell (i, j) is at origin + (i + 1/2) W.
        const double a = (t.at(r, cx) - m.box.xlo) / wx - 0.5, b = (t.at(r, cy) - m.box.ylo) / wy - 0.5;
        const double ia = std::nearbyint(a), ib = std::nearbyint(b);
        if (std::abs(a - ia) > 1e-3 || std::abs(b - ib) > 1e-3 || ia < 0 || ia >= n || ib < 0 || ib >= n)
            throw InputError(t.source, t.row_line[r], "cell centre is not on the grid of level " + std::to_string(m.level));
        m.i.push_back(static_cast<int>(ia));
        m.j.push_back(static_cast<int>(ib));
        m.value.push_back(t.at(r, cv));
    }
    return m;
}

namespace {

struct Direction {
    int p, q;
};

/// Primitive (p, q) up to sign: p > 0, or p = 0 and q = 1.
std::vector<Direction> directions(int max_index)
{
    std::vector<Direction> out{{0, 1}};
    for (int p = 1; p <= max_index; ++p)
        for (int q = -max_index; q <= max_index; ++q)
            if (std::gcd(p, std::abs(q)) == 1) out.push_back({p, q});
    return out;
}

/// Line-mean profile of values over the lines line[c] (0 .. n − 1); empty lines are NaN.
void profile(const std::vector<int>& line, const std::vector<double>& value, int n, std::vector<double>& sum,
             std::vector<int>& count)
{
    sum.assign(n, 0.0);
    count.assign(n, 0);
    for (std::size_t c = 0; c < value.size(); ++c) {
        sum[line[c]] += value[c];
        ++count[line[c]];
    }
    for (int k = 0; k < n; ++k) sum[k] = count[k] ? sum[k] / count[k] : std::nan("");
}

double variance(const std::vector<double>& prof)
{
    double s = 0, s2 = 0;
    int k = 0;
    for (double v : prof)
        if (!std::isnan(v)) {
            s += v;
            ++k;
        }
    if (k == 0) return 0;
    const double mu = s / k;
    for (double v : prof)
        if (!std::isnan(v)) s2 += (v - mu) * (v - mu);
    return s2 / k;
}

} // namespace

Band measure_band(const GridMap& map, const BandOptions& options)
{
    const int n = map.side();
    if (n < 4) throw Failure("the map has fewer than 4 cells per side: no band width can be measured");
    if (2 * map.size() < std::size_t(n) * std::size_t(n))
        throw Failure("fewer than half the map's cells hold triangles: no band width can be measured");
    const auto dirs = directions(options.max_index);
    // line[d][c]: the line of cell c in direction d.
    std::vector<std::vector<int>> line(dirs.size(), std::vector<int>(map.size()));
    for (std::size_t d = 0; d < dirs.size(); ++d)
        for (std::size_t c = 0; c < map.size(); ++c) {
            const long k = (long(dirs[d].p) * map.i[c] + long(dirs[d].q) * map.j[c]) % n;
            line[d][c] = int(k < 0 ? k + n : k);
        }
    std::vector<double> prof;
    std::vector<int> count;
    auto best_variance = [&](const std::vector<double>& values, std::size_t* which) {
        double best = -1;
        for (std::size_t d = 0; d < dirs.size(); ++d) {
            profile(line[d], values, n, prof, count);
            const double v = variance(prof);
            if (v > best) {
                best = v;
                if (which) *which = d;
            }
        }
        return best;
    };
    std::size_t bd = 0;
    const double observed = best_variance(map.value, &bd);
    // Existence: the same statistic on maps with the values shuffled among the cells.
    Random rng(options.seed);
    std::vector<double> shuffled = map.value;
    int exceed = 0;
    for (int k = 0; k < options.permutations; ++k) {
        rng.shuffle(shuffled);
        if (best_variance(shuffled, nullptr) >= observed) ++exceed;
    }
    Band band;
    band.p_value = double(1 + exceed) / double(1 + options.permutations);
    band.p = dirs[bd].p;
    band.q = dirs[bd].q;
    const double lx = map.box.lx(), ly = map.box.ly();
    const double gx = band.p / lx, gy = band.q / ly, g = std::hypot(gx, gy);  // grad s
    band.spacing = 1 / g;
    band.bin = band.spacing / n;
    band.resolution = (lx / n) * std::abs(gx) / g + (ly / n) * std::abs(gy) / g;
    double angle = std::atan2(-gx, gy) * 180 / M_PI;  // the band runs along (gy, −gx)
    if (angle < 0) angle += 180;
    if (angle >= 180) angle -= 180;
    band.angle = angle;

    profile(line[bd], map.value, n, prof, count);
    // Empty lines (a map with holes) take the mean of their nearest non-empty neighbours.
    std::vector<double> pr(prof);
    for (int k = 0; k < n; ++k)
        if (std::isnan(pr[k])) {
            double a = std::nan(""), b = std::nan("");
            for (int s = 1; s < n && (std::isnan(a) || std::isnan(b)); ++s) {
                if (std::isnan(a) && !std::isnan(prof[(k - s + n) % n])) a = prof[(k - s + n) % n];
                if (std::isnan(b) && !std::isnan(prof[(k + s) % n])) b = prof[(k + s) % n];
            }
            pr[k] = (a + b) / 2;
        }
    std::vector<double> sorted(pr);
    std::sort(sorted.begin(), sorted.end());
    const double median = n % 2 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
    const int kmax = int(std::max_element(pr.begin(), pr.end()) - pr.begin());
    const double peak = pr[kmax], half = median + (peak - median) / 2;
    band.contrast = median > 0 ? (peak - median) / median : 0;
    // The line k holds the cells whose centres have s = (k + (p + q)/2) / n.
    band.position = std::fmod((kmax + 0.5 * (band.p + band.q)) / n + 2.0, 1.0);
    int above = 0, on_line = 0;
    for (std::size_t c = 0; c < map.size(); ++c)
        if (line[bd][c] == kmax) {
            ++on_line;
            if (map.value[c] > half) ++above;
        }
    band.coverage = on_line ? double(above) / on_line : 0;
    band.found = peak > median && band.p_value <= options.alpha && band.coverage >= options.min_coverage;
    if (!band.found) return band;
    // Walk out from the peak on both sides to the half-maximum crossings (at least
    // half the lines are at or below the median, so both walks end).
    double w = 0;
    for (int side = -1; side <= 1; side += 2) {
        int k = kmax;
        for (int step = 1; step < n; ++step) {
            const int next = (k + side + n) % n;
            if (pr[next] < half) {
                w += (pr[k] - half) / (pr[k] - pr[next]);
                break;
            }
            w += 1;
            k = next;
        }
    }
    band.width = w * band.bin;
    return band;
}

void write_band(std::ostream& out, const Band& band, const GridMap& map, double length_unit)
{
    auto num = [](double v) { return io::to_text(v); };
    const double u = length_unit;
    out << "# field " << map.field << "\n# level " << map.level << "\n# length_unit " << num(u) << "\n";
    out << "# param value\n";
    out << "found " << (band.found ? 1 : 0) << "\n";
    out << "width " << (band.found ? num(band.width / u) : std::string("none")) << "\n";
    out << "resolution " << num(band.resolution / u) << "\n";
    out << "below_resolution " << (band.below_resolution() ? 1 : 0) << "\n";
    out << "p " << band.p << "\nq " << band.q << "\n";
    out << "angle " << num(band.angle) << "\n";
    out << "spacing " << num(band.spacing / u) << "\n";
    out << "bin " << num(band.bin / u) << "\n";
    out << "position " << num(band.position) << "\n";
    out << "contrast " << num(band.contrast) << "\n";
    out << "coverage " << num(band.coverage) << "\n";
    out << "p_value " << num(band.p_value) << "\n";
}

} // namespace gran::strain
