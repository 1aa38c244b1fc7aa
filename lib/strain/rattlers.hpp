// Rattlers: grains that carry no load in the first configuration of a pair, found
// from the contact network by iterative removal, and the analysis choices about them.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"

namespace gran::strain {

/// Contacts of disks in the periodic cell: the pairs (i, j), i < j, whose overlap
/// delta = r_i + r_j − |r_ij| (minimum image) is positive, sorted. A cell list of
/// side >= 2 max(r): O(N). Throws Failure when the cell is narrower than 4 max(r)
/// (a disk could then touch two images of another).
std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts(const std::vector<double>& x,
                                                              const std::vector<double>& y,
                                                              const std::vector<double>& r, const Box& box);

/// The rattlers of a packing and the contact counts left among the other grains.
struct Rattlers {
    std::vector<std::uint8_t> rattler;  ///< 1 for a rattler, per grain
    std::vector<int> contacts;          ///< contacts with non-rattlers (0 for a rattler)
    std::size_t count = 0;              ///< number of rattlers
    std::size_t pairs = 0;              ///< contacts of the whole packing, before removal
    double fraction() const { return rattler.empty() ? 0.0 : double(count) / double(rattler.size()); }
};

/// Iterative removal: a grain with fewer than min_contacts contacts among the grains
/// not (yet) removed is a rattler, and its removal is repeated until no grain
/// changes (the min_contacts-core of the contact graph; the result does not depend on
/// the order of removal). min_contacts 2 is the frictional criterion in 2D.
Rattlers find_rattlers(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                       const Box& box, int min_contacts);

/// What the gradient field does with the rattlers.
enum class RattlerChoice {
    keep,            ///< triangulate every grain, keep every triangle (no rattler search)
    drop_triangles,  ///< triangulate every grain, leave out the triangles with a rattler vertex
    drop_grains,     ///< triangulate the grains that are not rattlers
};
/// "keep", "drop-triangles", "drop-grains"; throws UsageError naming --rattlers.
RattlerChoice parse_rattler_choice(const std::string& text);
std::string to_string(RattlerChoice choice);

/// What was dropped, for messages and the table's metadata.
struct RattlerReport {
    std::size_t grains = 0, rattlers = 0;
    std::size_t triangles = 0;  ///< triangles of the full triangulation (drop-triangles) or of the reduced one
    std::size_t dropped = 0;    ///< triangles left out (drop-triangles)
};

/// One line for standard error: "rattlers: 62 of 1000 grains (6.2 %) with fewer than
/// 2 contacts; 390 of 2000 triangles dropped".
std::string describe(const RattlerReport& report, RattlerChoice choice, int min_contacts);

/// Triangulate d and compute the gradients under choice. keep is exactly
/// triangulate_gradients(d, with_vertices). Otherwise the rattlers are found from
/// d's t1 positions and radii, the table records them (TriangleField::rattlers),
/// and report (when given) says what was dropped. Throws Failure when d has no
/// radii, or when nothing is left to triangulate.
TriangleField triangulate_gradients(const DisplacementField& d, RattlerChoice choice, int min_contacts,
                                    bool with_vertices, RattlerReport* report = nullptr);

} // namespace gran::strain
