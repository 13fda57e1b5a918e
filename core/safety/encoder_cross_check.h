#pragma once
/// The joint encoder checked against the drive's own motor position (CiA 402 0x6064) through the
/// gear ratios (#16): one position sensor alone could freeze or slip unseen. Zeroed when the
/// supervisor arms (the drive counts from its power-up, and a belt that slipped between sessions
/// cannot be told from a moved origin), then a disagreement above the limit for kCycles in a row
/// is a fault. The limit allows for the belt's compliance under the joint's torque and for the
/// skew between the two nodes' frames (docs/safety.md). A frozen angle while the motor turns is
/// caught the same way, per channel: the angle alone, not all three readings at once.
/// Units rad. Real-time safe: noexcept, allocation-free; one owner thread; no throw.

#include <cstdint>

#include "core/plant/plant.h"

namespace hybridarm::core {

class EncoderCrossCheck {
 public:
  /// Cycles in a row above the limit: 5 ms at 1 kHz rides out one late frame of either node.
  static constexpr std::uint32_t kCycles = 5;

  /// `gear_ratio`: motor turns per joint turn (gearhead x belt); `limit_rad` at the joint.
  EncoderCrossCheck(double gear_ratio, double limit_rad) noexcept;

  /// This frame's verdict: true when the encoders have disagreed for kCycles frames. A frame
  /// without a valid, finite motor position is not judged.
  [[nodiscard]] bool assess(const JointSensors& s) noexcept;
  /// The next valid frame sets the origin again (on arming).
  void rezero() noexcept;
  /// The last disagreement [rad] (joint encoder minus the motor's position at the joint).
  [[nodiscard]] double disagreementRad() const noexcept { return disagreement_rad_; }

 private:
  double gear_ratio_;
  double limit_rad_;
  bool zeroed_ = false;
  double offset_rad_ = 0.0;
  double disagreement_rad_ = 0.0;
  std::uint32_t run_ = 0;
};

}  // namespace hybridarm::core
