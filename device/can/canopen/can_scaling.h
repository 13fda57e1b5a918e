#pragma once
/// Scaling between SI and the objects' units, at the protocol edge (docs/can-protocol.md). Shared
/// by the master (CanPlant) and the emulated nodes. Pure, noexcept, real-time safe.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace hybridarm::device::can {

inline constexpr double kValveFullScale = 10000.0;         ///< 0x2000:0x: 10000 = fully open
inline constexpr double kPressureLsbKpa = 0.05;            ///< 0x2100:01/02
inline constexpr double kEncoderCountsPerTurn = 131072.0;  ///< 0x2100:03, 17-bit joint encoder
/// 0x6064: motor encoder increments per motor turn: a 4096-line encoder counted in quadrature by
/// the drive, as the simulation's (simulated_plant.cpp). Must match the installed encoder and the
/// drive's encoder configuration (#16).
inline constexpr double kMotorIncrementsPerTurn = 16384.0;
/// 0x2100:04 bit 0: the e-stop's normally closed circuit is open (pressed, or a broken wire).
inline constexpr std::uint8_t kSafetyInputEmergencyStop = 0x01;
inline constexpr double kVelocityLsbRadS =
    1e-3 * 2.0 * std::numbers::pi / 60.0;  ///< 0.001 rpm (0x60A9)
inline constexpr std::uint32_t kSiUnitVelocityMilliRpm =
    0xFDB44700;  ///< 0x60A9: 10^-3, rpm (EPOS4)

[[nodiscard]] inline std::int64_t saturatedRound(double v, double lo, double hi) noexcept {
  if (!std::isfinite(v)) return 0;
  return static_cast<std::int64_t>(std::lround(std::clamp(v, lo, hi)));
}
/// 0x6071 / 0x6077: thousandths of the motor's rated torque 0x6076 (CiA 402-2 6.9).
[[nodiscard]] inline std::int64_t torqueToPerMille(double torque_nm, double rated_nm) noexcept {
  return saturatedRound(torque_nm / rated_nm * 1000.0, -32767.0, 32767.0);
}
[[nodiscard]] inline double perMilleToTorque(std::int64_t raw, double rated_nm) noexcept {
  return static_cast<double>(raw) * rated_nm * 1e-3;
}
[[nodiscard]] inline std::int64_t openingToRaw(double opening) noexcept {
  return saturatedRound(opening * kValveFullScale, 0.0, kValveFullScale);
}
[[nodiscard]] inline double rawToOpening(std::int64_t raw) noexcept {
  return std::clamp(static_cast<double>(raw) / kValveFullScale, 0.0, 1.0);
}
[[nodiscard]] inline std::int64_t pressureToRaw(double kpa) noexcept {
  return saturatedRound(kpa / kPressureLsbKpa, -32768.0, 32767.0);
}
[[nodiscard]] inline double rawToPressure(std::int64_t raw) noexcept {
  return static_cast<double>(raw) * kPressureLsbKpa;
}
[[nodiscard]] inline std::int64_t angleToCounts(double q_rad) noexcept {
  return saturatedRound(q_rad / (2.0 * std::numbers::pi) * kEncoderCountsPerTurn, -2147483648.0,
                        2147483647.0);
}
[[nodiscard]] inline double countsToAngle(std::int64_t counts) noexcept {
  return static_cast<double>(counts) * 2.0 * std::numbers::pi / kEncoderCountsPerTurn;
}
/// 0x6064 position actual [increments] <-> the motor axis' angle [rad].
[[nodiscard]] inline std::int64_t motorAngleToIncrements(double motor_rad) noexcept {
  return saturatedRound(motor_rad / (2.0 * std::numbers::pi) * kMotorIncrementsPerTurn,
                        -2147483648.0, 2147483647.0);
}
[[nodiscard]] inline double incrementsToMotorAngle(std::int64_t increments) noexcept {
  return static_cast<double>(increments) * 2.0 * std::numbers::pi / kMotorIncrementsPerTurn;
}
[[nodiscard]] inline std::int64_t velocityToRaw(double rad_s) noexcept {
  return saturatedRound(rad_s / kVelocityLsbRadS, -2147483648.0, 2147483647.0);
}
[[nodiscard]] inline double rawToVelocity(std::int64_t raw) noexcept {
  return static_cast<double>(raw) * kVelocityLsbRadS;
}

}  // namespace hybridarm::device::can
