#include "dem/plan.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gran::dem {

GrainSizes grain_sizes(const io::Configuration& c)
{
    if (c.size() == 0) throw InputError("", 0, "the configuration holds no grains");
    GrainSizes g;
    g.n = c.size();
    g.r_min = INFINITY;
    double dsum = 0;
    for (double r : c.radius) {
        g.r_min = std::min(g.r_min, r);
        dsum += 2 * r;
    }
    g.mean_diameter = dsum / static_cast<double>(c.size());
    return g;
}

GrainSizes grain_sizes_uniform(std::size_t n, double d_min, double d_max)
{
    if (!(d_min > 0 && d_max >= d_min)) throw UsageError("diameters must satisfy 0 < d_min <= d_max");
    return GrainSizes{n, d_min / 2, (d_min + d_max) / 2};
}

BiaxialPlan plan_biaxial(const GrainSizes& g, const BiaxialPhysics& ph, double strain, double rate)
{
    if (!(rate > 0)) throw UsageError("the engine rate must be positive");
    if (!(strain >= 0)) throw UsageError("the strain of a plan must not be negative");
    // The same defaults and functions as BiaxialRun::start.
    const Integrator integrator = ph.integrator.value_or(Integrator::gear);
    const double sigma3 = ph.sigma3.value_or(1.0);
    const double k_n = ph.k_n.value_or(1000.0) * sigma3;
    BiaxialPlan p;
    p.strain_rate = strain_rate_from_inertial(ph.inertial.value_or(5e-5), sigma3, g.mean_diameter);
    if (ph.strain_per_step) p.dt = *ph.strain_per_step / p.strain_rate;
    else p.dt = time_step_from_factor(ph.dt_factor.value_or(default_dt_factor(integrator)), g.r_min, k_n);
    p.strain_per_step = p.dt * p.strain_rate;
    p.steps = std::ceil(strain / p.strain_per_step);
    p.cpu_s = p.steps * static_cast<double>(g.n) / rate;
    return p;
}

double plan_prepare_cpu_s(std::size_t n, std::size_t ref_n, double ref_cpu_s)
{
    if (ref_n == 0 || !(ref_cpu_s >= 0)) throw UsageError("the reference preparation must have grains and a CPU time");
    return ref_cpu_s * std::pow(static_cast<double>(n) / static_cast<double>(ref_n), 1.5);
}

} // namespace gran::dem
