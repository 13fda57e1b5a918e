#pragma once
/// Issue 3's "--mode passive": a cycle handler that commands the safe passive frame every cycle,
/// whatever the e-stop (the passive frame already is the e-stop's safe state).
/// Thread and real-time safety as CycleHandler; no state, no allocation, no throw.

#include <cstddef>

#include "core/plant/plant.h"
#include "core/rt/cycle_handler.h"

namespace hybridarm::core {

/// The safe passive frame for `joint_count` joints (clamped to kMaxJoints): drives disabled at
/// zero torque, both bundles of every joint in valve mode with inlet and exhaust closed, so they
/// hold their pressure. Sequence 0.
[[nodiscard]] CommandFrame passiveCommandFrame(std::size_t joint_count) noexcept;

class PassiveHandler final : public CycleHandler {
 public:
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override;
};

}  // namespace hybridarm::core
