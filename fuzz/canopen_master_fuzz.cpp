// Fuzzes the CAN master's receive path: a started CanPlant (emulated nodes, socketpair) gets the
// fuzzer's frames injected from the node side between exchanges, as if the bus carried them:
// every decoder of the master (heartbeat, EMCY, PDO, error frames, the unexpected) in its real
// order. Invariants: read() and write() return a defined status and finite sensor values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "canopen_fuzz_frame.h"
#include "core/profile/device_profile.h"
#include "device/can/emulation/emulated_can_plant.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hybridarm::core::DeviceProfile profile = hybridarm::core::defaultProfile();
  auto plant = makeEmulatedCanPlant(profile);
  hybridarm::core::CommandFrame cmd;
  cmd.joint_count = 1;
  for (std::size_t off = 0; off + fuzz::kFrameBytes <= size; off += fuzz::kFrameBytes) {
    const CanFrame f = fuzz::frameAt(data + off);
    (void)plant->nodes().drive().send(f);  // onto the bus from the nodes' end
    cmd.joints[0].enable = (data[off] & 1) != 0;
    cmd.joints[0].motor_torque_nm =
        static_cast<double>(static_cast<std::int8_t>(data[off + 4])) * 0.01;
    const auto w = plant->write(cmd);
    hybridarm::core::SensorFrame s;
    const auto r = plant->read(s);
    if (static_cast<int>(w) > 3 || static_cast<int>(r) > 3) __builtin_trap();
    const auto& j = s.joints[0];
    if (!std::isfinite(j.q_rad) || !std::isfinite(j.pa_kpa) || !std::isfinite(j.pb_kpa) ||
        !std::isfinite(j.motor_torque_actual_nm) || !std::isfinite(j.motor_velocity_rad_s)) {
      __builtin_trap();
    }
    if (j.drive_state == hybridarm::core::DriveState::kFault && j.drive_error_code == 0)
      __builtin_trap();
  }
  (void)plant->master().faultText();
  return 0;
}
