// Per-grain strain (Falk & Langer 1998): the best affine deformation of each grain's
// neighbourhood over a cutoff, and D^2_min, the residual of that fit.
#pragma once
#include <cstdint>
#include <ostream>
#include <vector>

#include "strain/displacement.hpp"
#include "strain/gradient.hpp"

namespace gran::strain {

/// Per-grain result, rows in d's order (sorted by id).
struct GrainStrain {
    std::vector<std::int64_t> id;
    std::vector<double> x, y;           ///< t1 positions (wrapped into the t1 cell)
    std::vector<double> d2min;          ///< D^2_min (length^2)
    std::vector<Gradient> grad;         ///< F - I, the best affine displacement gradient
    std::vector<std::int32_t> neighbours;
    double cutoff = 0;
    Box box, box2;
    std::size_t size() const { return id.size(); }
};

/// For each grain i, the neighbours j with |r_j - r_i| < cutoff at t1 (periodic images
/// included, each image at most once), with d0 = r_j - r_i at t1 and d = d0 + u_j' - u_i
/// at t2 (u_j' the displacement of that image: u_j + (h2 - h1) n):
///   X = sum d (x) d0,  Y = sum d0 (x) d0,  F = X Y^-1,  D^2_min = sum |d - F d0|^2.
/// Throws Failure when the cutoff is not positive or not below half the
/// shorter cell side, or a grain has fewer than two neighbours or collinear ones (Y
/// singular): raise the cutoff.
GrainStrain d2min(const DisplacementField& d, double cutoff);

/// The table `id x y d2min dudx dudy dvdx dvdy div shear n`, with `# cutoff`, `# cell`,
/// `# origin`, `# cell2`, `# origin2`.
void write_grain_strain(std::ostream& out, const GrainStrain& g);

} // namespace gran::strain
