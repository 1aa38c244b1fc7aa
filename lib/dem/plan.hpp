// The cost of a run before it runs (issue 27): the steps of a biaxial loading from
// the same functions that set a run's time step and strain rate (dt = c sqrt(m_min /
// k_n), eps1' = I sqrt(sigma3 / rho) / <d>), and CPU seconds at a measured engine rate
// (particle steps per CPU second, bench/results/md.txt). gran-biaxial --plan and
// gran-prepare --plan print them; make pipe-cost, the sweeps and the Slurm time
// limits call those.
#pragma once
#include <cstddef>

#include "dem/biaxial.hpp"
#include "dem/prepare.hpp"
#include "io/config.hpp"

namespace gran::dem {

/// What the cost depends on of a sample's grains.
struct GrainSizes {
    std::size_t n = 0;
    double r_min = 0.5;          ///< smallest radius (units of D_min: 0.5)
    double mean_diameter = 2;    ///< <d>
};
/// The grains of a configuration.
GrainSizes grain_sizes(const io::Configuration& c);
/// A sample not prepared yet: n grains of diameters uniform in [d_min, d_max]
/// (gran-prepare's distribution): r_min = d_min / 2, <d> = (d_min + d_max) / 2.
GrainSizes grain_sizes_uniform(std::size_t n, double d_min, double d_max);

struct BiaxialPlan {
    double dt = 0;               ///< time step
    double strain_rate = 0;      ///< eps1 per unit time
    double strain_per_step = 0;  ///< dt * strain_rate
    double steps = 0;            ///< steps to load by the strain asked
    double cpu_s = 0;            ///< steps * n / rate
};

/// The engine rate the estimates use unless told otherwise: the one-thread CPU rate of
/// the 10 000-grain row of bench/results/md.txt (particle steps per CPU second).
inline constexpr double default_particle_steps_per_cpu_s = 2.469e7;

/// A fresh biaxial run of these grains with these physics (unset: gran-biaxial's
/// defaults), loaded by `strain` of eps1, at `rate` particle steps per CPU second.
BiaxialPlan plan_biaxial(const GrainSizes& g, const BiaxialPhysics& ph, double strain,
                         double rate = default_particle_steps_per_cpu_s);

/// The measured preparations the estimates scale from (bench/results/prepare.txt: the
/// mean CPU seconds of its 10 000-grain samples, 3 of each method).
inline constexpr std::size_t prepare_ref_grains = 10000;
inline constexpr double prepare_ref_cpu_s_fire = 14.68, prepare_ref_cpu_s_md = 140.1;
inline double prepare_ref_cpu_s(PrepareMethod m)
{
    return m == PrepareMethod::fire ? prepare_ref_cpu_s_fire : prepare_ref_cpu_s_md;
}

/// CPU seconds of a preparation of n grains, scaled as n^1.5 from a measured one
/// (ref_n grains in ref_cpu_s: bench/results/prepare.txt).
double plan_prepare_cpu_s(std::size_t n, std::size_t ref_n, double ref_cpu_s);

} // namespace gran::dem
