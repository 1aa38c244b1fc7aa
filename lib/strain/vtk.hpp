// Export of a triangle gradient field to VTK's XML unstructured grid (.vtu), so
// that ParaView opens the triangulated field as it is.
#pragma once
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "strain/gradient.hpp"

namespace gran::strain {

/// What a .vtu file carries beyond the triangles' cell data.
struct VtuExtras {
    /// Point data "displacement" (u, v, 0) for each of the 3 points of each triangle, in
    /// the triangles' order: 6 numbers per triangle (u1 v1 u2 v2 u3 v3); empty for none.
    std::vector<double> displacement;
    /// Field data: one Float64 value per name (the window's eps1, width, time, ...).
    std::vector<std::pair<std::string, double>> field;
};

/// Write f (which must carry its vertex positions, has_vertices) as a .vtu file:
/// one VTK_TRIANGLE per triangle with its own three points (z = 0), and cell data
/// div, shear, rot (= dvdx − dudy), area, dudx, dudy, dvdx, dvdy and the vertex ids
/// (i, j, k); point data and field data from extras. ASCII, or raw appended binary
/// (little-endian, UInt64 headers) when binary is true (field data always ASCII).
/// Throws Failure when f has no vertex positions or a value is not finite.
void write_vtu(std::ostream& out, const TriangleField& f, bool binary = false, const VtuExtras& extras = {});

/// The displacement of each triangle vertex (6 per triangle, as VtuExtras wants): the
/// grain's u from d (matched by id), plus (h2 − h1)·n for a vertex that is the periodic
/// image n cells away (n from the vertex position against the grain's wrapped one).
/// Throws Failure when a vertex id is not in d or f has no vertices.
std::vector<double> vertex_displacements(const TriangleField& f, const DisplacementField& d);

/// Field data of the window from a (t1) to b (t2): time, time2; and when both carry a
/// reference box (the strain origin) eps1 = 1 − Ly/Ly_ref at t1 (compression positive,
/// as gran-biaxial's curve) and width = eps1(t2) − eps1(t1).
std::vector<std::pair<std::string, double>> window_field_data(const io::Configuration& a, const io::Configuration& b);

/// One dataset of a ParaView collection.
struct PvdEntry {
    double timestep;     ///< the value ParaView's time slider shows (the window's eps1)
    std::string file;    ///< path relative to the .pvd file
};
/// A ParaView data collection (.pvd) listing the files in order.
void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries);

} // namespace gran::strain
