#pragma once
/// Unit conversions used at the edges (profile files, CLI, UI). Everything inside is SI.

#include <numbers>

namespace hybridarm::core {

inline constexpr double kStandardGravityMps2 = 9.81;  // the paper's g; the profile may override

constexpr double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace hybridarm::core
