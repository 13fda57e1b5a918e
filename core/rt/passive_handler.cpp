#include "core/rt/passive_handler.h"

#include <algorithm>
#include <initializer_list>

namespace hybridarm::core {

CommandFrame passiveCommandFrame(std::size_t joint_count) noexcept {
  CommandFrame frame;
  frame.joint_count = std::min(joint_count, kMaxJoints);
  for (JointCommand& joint : frame.joints) {
    joint.enable = false;
    joint.motor_torque_nm = 0.0;
    // Both valves closed traps the air: the bundle holds its pressure, so the arm is neither
    // dropped nor pushed when the loop takes over, stops or reacts to an e-stop.
    for (BundleCommand* bundle : {&joint.bundle_a, &joint.bundle_b}) {
      bundle->mode = BundleCommandMode::kValves;
      bundle->inlet_opening = 0.0;
      bundle->exhaust_opening = 0.0;
      bundle->pressure_setpoint_kpa = 0.0;
    }
  }
  return frame;
}

void PassiveHandler::onCycle(const CycleInput& in, CommandFrame& out,
                             ControllerOutputs& outputs) noexcept {
  static_cast<void>(in);
  static_cast<void>(outputs);
  const std::uint64_t sequence = out.sequence;
  out = passiveCommandFrame(out.joint_count);
  out.sequence = sequence;
}

}  // namespace hybridarm::core
