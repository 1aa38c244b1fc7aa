// The DEM engine's neighbour list: a half list (pairs i < j, sorted by i, each i's partners
// sorted) of the grains closer than a_i + a_j + skin in a periodic rectangular cell, found
// through a cell list; the tangential spring of each pair (the contact history, carried by
// grain pair across rebuilds); the Verlet-skin criterion that says when it must be rebuilt;
// and the incidence slots through which the pair loop hands each pair's force to its two
// grains (lane-interleaved by groups of layout::inc_lanes grains, summed by layout::sum_group).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "dem/layout.hpp"

namespace gran::dem {

class NeighbourList {
public:
    /// Called by rebuild() with the spatial order (grains sorted by bin): new index k takes
    /// old index order[k]. It must reorder every per-grain array of the caller, the grains
    /// given to rebuild() included, before rebuild() goes on to search them.
    using Reorder = std::function<void(const std::vector<std::int32_t>& order)>;

    /// Rebuilds the list for grains g (reduced positions in [0, 1)) in a cell of edges Lx, Ly:
    /// bins at least 2 a_max + skin wide; with `sort`, the grains reordered by bin (reorder);
    /// the pairs within a_i + a_j + skin; the springs of the old pairs carried to the new
    /// numbering; the build positions and edges kept for the skin criterion; the slots
    /// indexed. Throws Failure when an edge is not larger than 2 (2 a_max + skin).
    /// `threads` threads search (at least parallel_min_grains grains; the result is the same).
    void rebuild(const std::vector<Grain>& g, double Lx, double Ly, double skin, bool sort, int threads,
                 const Reorder& reorder);
    /// Whether a pair outside the list may now be in contact: with max_disp2 the largest
    /// squared displacement of a grain since the build and Lx, Ly the edges now.
    bool stale(double max_disp2, double Lx, double Ly, double skin) const;

    /// The state (for checkpoints): the pairs and springs, the build positions and edges,
    /// the count of rebuilds; restore() takes them for grains g and indexes the slots.
    void restore(const std::vector<Grain>& g, std::vector<std::int32_t>&& pi, std::vector<std::int32_t>&& pj,
                 std::vector<double>&& ft, std::vector<double>&& bsx, std::vector<double>&& bsy, double build_Lx,
                 double build_Ly, std::int64_t rebuilds);

    std::size_t size() const { return m_pi.size(); }
    const std::vector<std::int32_t>& first() const { return m_pi; }
    const std::vector<std::int32_t>& second() const { return m_pj; }
    /// Tangential spring force along t = (-n_y, n_x) of each pair (the pair loop updates it).
    std::vector<double>& springs() { return m_pft; }
    const std::vector<double>& springs() const { return m_pft; }
    /// Reduced positions and edges at the last build.
    const std::vector<double>& build_x() const { return m_bsx; }
    const std::vector<double>& build_y() const { return m_bsy; }
    double build_Lx() const { return m_build_Lx; }
    double build_Ly() const { return m_build_Ly; }
    std::int64_t rebuilds() const { return m_rebuilds; }

    /// Incidence slots: group q (grains inc_lanes q + l) has slots [groups()[q], groups()[q + 1]),
    /// slot p of lane l at groups()[q] + inc_lanes p + l; each grain's slots hold its pairs
    /// where it is first (by pair index), then where it is second, the rest of the group's
    /// width +0. Pair k writes its force on i into slot_i()[k], on j into slot_j()[k].
    const std::vector<std::int32_t>& groups() const { return m_inc; }
    const std::vector<std::int32_t>& slot_i() const { return m_slot_i; }
    const std::vector<std::int32_t>& slot_j() const { return m_slot_j; }
    std::size_t slots() const { return m_inc.empty() ? 0 : static_cast<std::size_t>(m_inc.back()); }

private:
    void index(std::size_t n);

    std::vector<std::int32_t> m_pi, m_pj;
    std::vector<double> m_pft;
    std::vector<double> m_bsx, m_bsy;
    double m_build_Lx = 1, m_build_Ly = 1;
    double m_amax = 0; ///< largest radius at the last build or restore
    std::int64_t m_rebuilds = 0;
    std::vector<std::int32_t> m_inc, m_slot_i, m_slot_j;
};

} // namespace gran::dem
