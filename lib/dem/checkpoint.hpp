// Full-state checkpoints of a DEM run (binary, "GRANCKPT"): everything needed to
// continue bit-identically (grains in internal order, cell, contact history,
// integrator derivatives, step counter) plus the protocol's own state.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dem/system.hpp"

namespace gran::dem {

inline constexpr std::string_view checkpoint_magic = "GRANCKPT";

/// State of one snapshot target of the biaxial protocol.
struct SnapTarget {
    std::string text;      ///< the target as typed
    double value = 0;
    bool a_done = false, b_done = false;
    double eps1_a = 0;
};

/// Protocol state carried by a biaxial checkpoint besides the System.
struct BiaxialState {
    double inertial = 5e-5;     ///< I = eps1_rate <d> sqrt(rho / sigma3)
    double sigma3 = 1;
    double strain_rate = 0;     ///< eps1 per unit time
    std::vector<double> rows;   ///< curve rows so far, 11 values each
    std::vector<SnapTarget> targets;
};

/// Serialise to bytes / parse (throws InputError(source, 0, ...) on anything malformed).
std::string encode_checkpoint(const System& s, const BiaxialState& b);
void decode_checkpoint(std::string_view data, const std::string& source, System& s, BiaxialState& b);
/// True when data starts with the checkpoint magic.
bool is_checkpoint(std::string_view data);

} // namespace gran::dem
