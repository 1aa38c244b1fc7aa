// A cell edge of the periodic deformable cell and the laws that drive it: the protocol's
// strain schedule, a fictitious cell mass integrated with the grains' integrator, the
// overdamped stress control of the preparation, or fixed. System::cx and cy are two of these.
#pragma once
#include <algorithm>
#include <cstdint>

#include "dem/integrator.hpp"

namespace gran::dem {

/// One edge of the cell and the law that drives it.
struct CellAxis {
    enum class Mode : std::uint32_t {
        fixed = 0,          ///< L constant
        strain_rate = 1,    ///< L = L_ref (1 - (e0 + (step - step0) de)), exactly, from the step counter
        stress_mass = 2,    ///< M L'' = L_other (sigma - target): a fictitious cell mass
        stress_rate = 3,    ///< L'/L = -gain clamp((target - sigma)/target, -1, 1): overdamped control
    };
    Mode mode = Mode::fixed;
    double L = 1;       ///< current length
    double L1 = 0;      ///< dL/dt
    double L2 = 0;      ///< d2L/dt2 (Gear; the last acceleration for Verlet)
    double L3 = 0;      ///< d3L/dt3 (Gear)
    double L_ref = 1;   ///< strain_rate: reference length (strain origin)
    double e0 = 0;      ///< strain_rate: strain at step0
    std::int64_t step0 = 0;
    double de = 0;      ///< strain_rate: strain per step (positive = shortening)
    double target = 1;  ///< stress modes: target stress (compression positive)
    double mass = 1;    ///< stress_mass: the cell mass M
    double gain = 0;    ///< stress_rate: maximum strain rate (1/time)
};

namespace cell {

/// The cell edge's law before the force evaluation of the step that ends with `steps_after`
/// steps done: the protocol's schedule, the integrator's predictor (cell mass) or the
/// overdamped control on the last stress.
template <class Integ> void predict(CellAxis& c, double sigma, std::int64_t steps_after, const StepConstants& k)
{
    switch (c.mode) {
    case CellAxis::Mode::fixed: break;
    case CellAxis::Mode::strain_rate:
        // Exact schedule from the step counter: no accumulated rounding, restart-safe.
        c.L = c.L_ref * (1.0 - (c.e0 + static_cast<double>(steps_after - c.step0) * c.de));
        c.L1 = -c.L_ref * c.de / k.dt;
        break;
    case CellAxis::Mode::stress_mass: Integ::predict_edge({c.L, c.L1, c.L2, c.L3}, k); break;
    case CellAxis::Mode::stress_rate: {
        double e = (c.target - sigma) / c.target;
        e = std::clamp(e, -1.0, 1.0);
        c.L1 = -c.gain * c.L * e;
        c.L += k.dt * c.L1;
        break;
    }
    }
}

/// The cell-mass edge's corrector: M L'' = L_other (sigma - target), the stress on the face
/// times its length.
template <class Integ> void correct(CellAxis& c, const CellAxis& other, double sigma, const StepConstants& k)
{
    if (c.mode != CellAxis::Mode::stress_mass) return;
    const double acc = other.L * (sigma - c.target) / c.mass;
    Integ::correct_edge({c.L, c.L1, c.L2, c.L3}, acc, k);
}

} // namespace cell

} // namespace gran::dem
