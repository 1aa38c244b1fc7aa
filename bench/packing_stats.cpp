// Structure of prepared packings (gran-prepare outputs), recomputed from the positions
// with the engine's force evaluation at mu = 0 and no damping (velocities ignored).
// Rattlers: grains left with fewer than 2 contacts after removing such grains (and
// their contacts) until none is left; rattlers3 uses fewer than 3 (d + 1, the usual
// frictionless criterion in 2D).
//
//   packing_stats [--kn K] CONFIG...   -> one row per file:
//   file n phi z z_nr rattlers rattlers3 sxx syy max_unbalanced max_unbalanced_ratio
// z = 2 contacts / n; z_nr = 2 contacts between non-rattlers / non-rattlers;
// max_unbalanced = largest |net force| on a grain (units sigma3 D_min), _ratio the
// same over the mean contact normal force.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem/system.hpp"
#include "io/config.hpp"

namespace {

/// Fraction of rattlers, and z of the rest, with the threshold "fewer than min_contacts".
void rattlers(const gran::dem::System& s, int min_contacts, double& fraction, double& z_nr)
{
    const std::size_t n = s.size();
    std::vector<int> z(n, 0);
    std::vector<std::pair<std::int32_t, std::int32_t>> contacts;
    const auto& flag = s.pair_flag();
    for (std::size_t k = 0; k < flag.size(); ++k)
        if (flag[k]) {
            contacts.emplace_back(s.pair_i()[k], s.pair_j()[k]);
            ++z[s.pair_i()[k]];
            ++z[s.pair_j()[k]];
        }
    std::vector<char> gone(n, 0);
    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t i = 0; i < n; ++i)
            if (!gone[i] && z[i] < min_contacts) {
                gone[i] = 1;
                changed = true;
            }
        std::fill(z.begin(), z.end(), 0);
        for (auto [i, j] : contacts)
            if (!gone[i] && !gone[j]) {
                ++z[i];
                ++z[j];
            }
    }
    std::size_t nr = 0, zsum = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (!gone[i]) {
            ++nr;
            zsum += z[i];
        }
    fraction = 1.0 - static_cast<double>(nr) / static_cast<double>(n);
    z_nr = nr ? static_cast<double>(zsum) / static_cast<double>(nr) : 0;
}

} // namespace

int main(int argc, char** argv)
{
    try {
        double k_n = 1000;
        int first = 1;
        if (argc > 2 && std::string(argv[1]) == "--kn") {
            k_n = std::stod(argv[2]);
            first = 3;
        }
        if (first >= argc) {
            std::fprintf(stderr, "usage: packing_stats [--kn K] CONFIG...\n");
            return 2;
        }
        std::printf("# file n phi z z_nr rattlers rattlers3 sxx syy max_unbalanced max_unbalanced_ratio\n");
        for (int a = first; a < argc; ++a) {
            gran::io::Configuration c = gran::io::read_configuration(argv[a]);
            c.has_velocities = false;
            gran::dem::System s;
            {
                auto pq = s.params();
                pq.k_n = k_n;
                pq.mu = 0;
                pq.zeta = 0;
                s.set_params(pq);
            }
            s.load(c);
            const std::size_t n = s.size();
            double area = 0, fmax = 0;
            for (std::size_t i = 0; i < n; ++i) {
                area += M_PI * s.grain(i).a * s.grain(i).a;
                fmax = std::max(fmax, std::hypot(s.force_x()[i], s.force_y()[i]));
            }
            double r2, z2, r3, z3;
            rattlers(s, 2, r2, z2);
            rattlers(s, 3, r3, z3);
            const double mean_fn = s.observables().sum_fn / static_cast<double>(s.observables().contacts);
            std::printf("%s %zu %.6f %.5f %.5f %.5f %.5f %.6f %.6f %.4g %.4g\n", argv[a], n,
                        area / (s.cx.L * s.cy.L), 2.0 * static_cast<double>(s.observables().contacts) / static_cast<double>(n),
                        z2, r2, r3, s.observables().sxx_c, s.observables().syy_c, fmax, fmax / mean_fn);
        }
        return 0;
    } catch (const gran::InputError& e) {
        std::fprintf(stderr, "packing_stats: %s\n", e.located().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "packing_stats: %s\n", e.what());
    }
    return 1;
}
