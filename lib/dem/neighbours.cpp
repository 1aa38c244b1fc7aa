#include "dem/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "dem/threads.hpp"

namespace gran::dem {

namespace {

using layout::inc_lanes;
using layout::wrap_half;

std::string number(double v)
{
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

double largest_radius(const std::vector<Grain>& g)
{
    double amax = 0;
    for (const Grain& q : g) amax = std::max(amax, q.a);
    return amax;
}

} // namespace

void NeighbourList::rebuild(const std::vector<Grain>& grains, double Lx, double Ly, double skin, bool sort,
                            int threads, const Reorder& reorder)
{
    const std::size_t n = grains.size();
    ++m_rebuilds;
    m_amax = largest_radius(grains);
    const double rc = 2 * m_amax + skin;
    if (n > 1 && (Lx <= 2 * rc || Ly <= 2 * rc))
        throw Failure("the cell (" + number(Lx) + " x " + number(Ly) +
                      ") is too small for the largest grains: each edge must exceed 2 (d_max + skin) = " +
                      number(2 * rc));
    // Bins at least rc wide; at most about 4 per grain (a dense packing has 1 per 2.6
    // grains, so this binds only for a nearly empty cell, such as a corrupt checkpoint's,
    // whose bin count would otherwise overflow): wider bins find the same pairs.
    double fx = Lx / rc, fy = Ly / rc;
    const double max_bins = 4.0 * static_cast<double>(n) + 16;
    if (fx * fy > max_bins) {
        const double shrink = std::sqrt(max_bins / (fx * fy));
        fx = std::min(fx * shrink, max_bins), fy = std::min(fy * shrink, max_bins);
    }
    const int nbx = std::max(1, static_cast<int>(fx)), nby = std::max(1, static_cast<int>(fy));
    const bool cells = nbx >= 3 && nby >= 3;
    const std::size_t nbins = cells ? static_cast<std::size_t>(nbx) * nby : 1;
    std::vector<std::int32_t> bin(n), bin_start(nbins + 1, 0), order(n);
    for (std::size_t i = 0; i < n; ++i) {
        int bx = cells ? std::min(nbx - 1, static_cast<int>(grains[i].sx * nbx)) : 0;
        int by = cells ? std::min(nby - 1, static_cast<int>(grains[i].sy * nby)) : 0;
        bin[i] = by * (cells ? nbx : 1) + bx;
        bin_start[bin[i] + 1]++;
    }
    for (std::size_t b = 0; b < nbins; ++b) bin_start[b + 1] += bin_start[b];
    {
        std::vector<std::int32_t> fill(bin_start.begin(), bin_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order[fill[bin[i]]++] = static_cast<std::int32_t>(i);
    }
    // Old contacts with history, as (i, j) keys in the new numbering.
    std::vector<std::int32_t> newindex(n);
    if (sort) {
        for (std::size_t k = 0; k < n; ++k) newindex[order[k]] = static_cast<std::int32_t>(k);
        reorder(order);
        std::vector<std::int32_t> tb(n);
        for (std::size_t k = 0; k < n; ++k) tb[k] = bin[order[k]];
        bin.swap(tb);
        std::iota(order.begin(), order.end(), 0);
    } else {
        std::iota(newindex.begin(), newindex.end(), 0);
    }
    std::vector<std::pair<std::uint64_t, double>> history;
    for (std::size_t k = 0; k < m_pi.size(); ++k) {
        if (m_pft[k] == 0) continue;
        std::uint32_t u = newindex[m_pi[k]], v = newindex[m_pj[k]];
        if (u > v) std::swap(u, v);
        history.emplace_back((static_cast<std::uint64_t>(u) << 32) | v, m_pft[k]);
    }
    std::sort(history.begin(), history.end());

    // Search: per grain, partners j > i within a_i + a_j + skin; two passes (count, fill).
    const Grain* G = grains.data(); // after the reorder
    std::vector<std::int32_t> count(n + 1, 0);
    std::vector<std::int32_t> new_pi, new_pj;
    auto scan = [&](std::size_t i, auto&& emit) {
        const double xi = G[i].sx, yi = G[i].sy, ai = G[i].a;
        auto test = [&](std::size_t j) {
            if (j <= i) return;
            double dx = wrap_half(G[j].sx - xi) * Lx, dy = wrap_half(G[j].sy - yi) * Ly;
            double cut = ai + G[j].a + skin;
            if (dx * dx + dy * dy < cut * cut) emit(static_cast<std::int32_t>(j));
        };
        if (!cells) {
            for (std::size_t j = i + 1; j < n; ++j) test(j);
            return;
        }
        const int bx = bin[i] % nbx, by = bin[i] / nbx;
        for (int oy = -1; oy <= 1; ++oy) {
            int yy = (by + oy + nby) % nby;
            for (int ox = -1; ox <= 1; ++ox) {
                int xx = (bx + ox + nbx) % nbx;
                int b = yy * nbx + xx;
                for (std::int32_t q = bin_start[b]; q < bin_start[b + 1]; ++q) test(order[q]);
            }
        }
    };
    const long nl = static_cast<long>(n);
    const bool par = n >= parallel_min_grains;
#pragma omp parallel for schedule(static) num_threads(threads) if (par)
    for (long i = 0; i < nl; ++i) {
        std::int32_t c = 0;
        scan(i, [&](std::int32_t) { ++c; });
        count[i + 1] = c;
    }
    for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
    const std::size_t np = count[n];
    new_pi.resize(np);
    new_pj.resize(np);
    std::vector<double> new_ft(np, 0.0);
#pragma omp parallel for schedule(static) num_threads(threads) if (par)
    for (long i = 0; i < nl; ++i) {
        std::int32_t k = count[i];
        scan(i, [&](std::int32_t j) { new_pj[k++] = j; });
        std::sort(new_pj.begin() + count[i], new_pj.begin() + count[i + 1]);
        for (std::int32_t q = count[i]; q < count[i + 1]; ++q) {
            new_pi[q] = static_cast<std::int32_t>(i);
            if (history.empty()) continue;
            std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(new_pj[q]);
            auto it = std::lower_bound(history.begin(), history.end(), key,
                                       [](const std::pair<std::uint64_t, double>& h, std::uint64_t k) { return h.first < k; });
            if (it != history.end() && it->first == key) new_ft[q] = it->second;
        }
    }
    m_pi.swap(new_pi);
    m_pj.swap(new_pj);
    m_pft.swap(new_ft);
    m_bsx.resize(n);
    m_bsy.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m_bsx[i] = G[i].sx;
        m_bsy[i] = G[i].sy;
    }
    m_build_Lx = Lx;
    m_build_Ly = Ly;
    index(n);
}

bool NeighbourList::stale(double max_disp2, double Lx, double Ly, double skin) const
{
    // A pair outside the list was at least R + skin apart (R <= 2 a_max) at the build; now its
    // separation is at least lambda (R + skin) - 2 d_max, lambda the smallest edge ratio.
    const double lambda = std::min(Lx / m_build_Lx, Ly / m_build_Ly);
    const double R = 2 * m_amax;
    return 2 * std::sqrt(max_disp2) + (1 - lambda) * R >= skin * lambda;
}

void NeighbourList::restore(const std::vector<Grain>& g, std::vector<std::int32_t>&& pi,
                            std::vector<std::int32_t>&& pj, std::vector<double>&& ft, std::vector<double>&& bsx,
                            std::vector<double>&& bsy, double build_Lx, double build_Ly, std::int64_t rebuilds)
{
    m_pi = std::move(pi);
    m_pj = std::move(pj);
    m_pft = std::move(ft);
    m_bsx = std::move(bsx);
    m_bsy = std::move(bsy);
    m_build_Lx = build_Lx;
    m_build_Ly = build_Ly;
    m_rebuilds = rebuilds;
    m_amax = largest_radius(g);
    index(g.size());
}

void NeighbourList::index(std::size_t n)
{
    const std::size_t np = m_pi.size();
    // Incidences: each grain's pairs in a fixed order, those where it is first (by k) then
    // those where it is second (by k). The pair loop writes each pair's force into its two
    // slots (+F on i, -F on j): fx + (-F) is fx - F exactly, the order is unchanged. Slots
    // are laid out by groups of inc_lanes grains, lane-interleaved: grain i = inc_lanes g + l
    // has its p-th slot at m_inc[g] + inc_lanes p + l, the group as wide as its grain with
    // the most pairs, the rest +0. The per-grain pass then sums a group as vectors, without
    // a loop of varying length per grain.
    const std::size_t ngroups = (n + inc_lanes - 1) / inc_lanes;
    std::vector<std::int32_t> nfirst(n, 0), count(n, 0);
    for (std::size_t k = 0; k < np; ++k) {
        nfirst[m_pi[k]]++;
        count[m_pi[k]]++;
        count[m_pj[k]]++;
    }
    m_inc.assign(ngroups + 1, 0);
    for (std::size_t g = 0; g < ngroups; ++g) {
        std::int32_t width = 0;
        for (std::size_t i = g * inc_lanes; i < std::min(n, (g + 1) * inc_lanes); ++i) width = std::max(width, count[i]);
        m_inc[g + 1] = m_inc[g] + inc_lanes * width;
    }
    m_slot_i.resize(np);
    m_slot_j.resize(np);
    std::vector<std::int32_t> fill_first(n, 0), fill_second(nfirst);
    auto slot = [&](std::size_t i, std::int32_t p) {
        return m_inc[i / inc_lanes] + inc_lanes * p + static_cast<std::int32_t>(i % inc_lanes);
    };
    for (std::size_t k = 0; k < np; ++k) {
        m_slot_i[k] = slot(m_pi[k], fill_first[m_pi[k]]++);
        m_slot_j[k] = slot(m_pj[k], fill_second[m_pj[k]]++);
    }
}

} // namespace gran::dem
