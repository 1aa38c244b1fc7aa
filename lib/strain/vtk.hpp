// Export of a triangle gradient field to VTK's XML unstructured grid (.vtu), so
// that ParaView opens the triangulated field as it is.
#pragma once
#include <ostream>

#include "strain/gradient.hpp"

namespace gran::strain {

/// Write f (which must carry its vertex positions, has_vertices) as a .vtu file:
/// one VTK_TRIANGLE per triangle with its own three points (z = 0), and cell data
/// div, shear, rot (= dvdx − dudy), area, dudx, dudy, dvdx, dvdy and the vertex ids
/// (i, j, k). ASCII, or raw appended binary (little-endian, UInt64 headers) when
/// binary is true. Throws Failure when f has no vertex positions or a value is not finite.
void write_vtu(std::ostream& out, const TriangleField& f, bool binary = false);

} // namespace gran::strain
