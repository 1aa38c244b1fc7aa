// The periodic Delaunay triangulation of points in a rectangular cell, as
// plain structs (the CGAL code lives in triangulation_cgal.cpp alone).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"

namespace gran::strain {

/// One triangle of the periodic tiling: vertex k is the copy of point v[k]
/// shifted by the cell vector (nx[k]·Lx, ny[k]·Ly). Counter-clockwise.
struct PeriodicTriangle {
    std::array<std::uint32_t, 3> v;
    std::array<std::int32_t, 3> nx, ny;
};

/// What the triangulation did, for benchmarks and messages.
struct TriangulationInfo {
    double margin = 0;         ///< width of the ghost layer around the cell (final attempt)
    std::size_t ghosts = 0;    ///< ghost copies inserted (final attempt)
    int attempts = 0;          ///< triangulations built (the margin doubles after each failure)
};

/// Delaunay triangulation of the periodic point set {(x_i, y_i) + h·n}: every
/// triangle of the tiling exactly once (2N triangles whose areas sum to the
/// cell's), each represented by the copy whose smallest (index, nx, ny) vertex
/// has n = 0. Points are first snapped to a grid of 2^-42 of the longer cell
/// side so that a copy shifted by a cell vector is an exact translate; with
/// CGAL's exact predicates and its symbolic perturbation of co-circular points
/// (lexicographic, hence translation-invariant), every copy of the cell is then
/// triangulated the same way, lattices included. The points must lie in box.
/// Throws Failure when two points coincide (message names the indices, or the
/// ids when ids is given) or when there are no points.
std::vector<PeriodicTriangle> periodic_delaunay(const std::vector<double>& x, const std::vector<double>& y,
                                                const Box& box, const std::vector<std::int64_t>* ids = nullptr,
                                                TriangulationInfo* info = nullptr);

} // namespace gran::strain
