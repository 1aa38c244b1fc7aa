// Precision check on input: coordinates read from text may carry fewer significant
// digits than the displacements need. The rounding is estimated from the digits each
// value needs to print back exactly, and set against the displacement scale.
#pragma once
#include <string>
#include <vector>

#include "io/config.hpp"
#include "strain/displacement.hpp"
#include "strain/gradient.hpp"

namespace gran::strain {

/// The fewest significant decimal digits (1..17) that print x back to the same double
/// (0 for x == 0).
int significant_digits(double x);

/// The rounding of a list of coordinates: the median significant digits k of the values
/// (exact values such as 2.5 print short in any file), and the RMS error of rounding each
/// value to k digits, uniform over one decimal step q (variance q^2/12); 0 when k >= 15.
struct Rounding {
    double rms = 0;     ///< RMS rounding error of one coordinate (0 when exact)
    int digits = 17;    ///< median significant digits
};
Rounding coordinate_rounding(const std::vector<double>& x, const std::vector<double>& y);

/// What the rounding of the two configurations does to the displacements.
struct PrecisionEstimate {
    int digits = 17;          ///< the fewer median digits of the two configurations
    double sigma_u = 0;       ///< RMS rounding noise of one displacement component
    double fluct_rms = 0;     ///< RMS non-affine displacement (one component, mean removed)
    /// Relative upward bias of the mean shear and mean |div| over the triangles
    /// (estimate_gradient_bias); negative when not estimated.
    double shear_bias = -1, div_bias = -1;
};

/// sigma_u from the roundings at t1 and t2 (sigma_u^2 = rms_a^2 + rms_b^2), the
/// non-affine displacement scale from d (u minus the cell's affine map, mean removed).
PrecisionEstimate estimate_precision(const DisplacementField& d, const Rounding& a, const Rounding& b);

/// The bias the rounding puts in the mesh-scale means of |div| and shear (gran-cg's
/// level -1 row): the noise of the three vertex displacements (Gaussian, sigma_u per
/// component, a fixed seed) is pushed through each triangle's shape-function gradients
/// (du/dx = sum_v u_v dphi_v/dx, grad phi_v = perp(opposite edge) / 2A), and the means
/// with it are compared with the means without. Measured on an already rounded field, this
/// is the bias of rounding it once more, which falls short of the bias itself (docs/strain.md:
/// +7.7 % and +9.3 % estimated where rounding to 6 digits gives +11 % and +15 %).
/// f needs vertices; sets shear_bias and div_bias (relative, >= 0).
void estimate_gradient_bias(PrecisionEstimate& e, const TriangleField& f);

/// A one-line warning when the rounding biases the result by more than threshold
/// (relative; the gradient biases when estimated, else sigma_u / fluct_rms), else "".
std::string precision_warning(const PrecisionEstimate& e, double threshold = 0.01);

} // namespace gran::strain
