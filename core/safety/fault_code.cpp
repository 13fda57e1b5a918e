#include "core/safety/fault_code.h"

#include <array>
#include <bit>

namespace hybridarm::core {
namespace {

struct FaultText {
  std::string_view name;
  std::string_view message;
};

// Indexed by FaultCode. The messages say what the device did (every fault ends in the same safe
// state: motor off, muscles holding the arm, then slowly letting the air out) and what to do.
constexpr std::array<FaultText, kFaultCodeCount> kTexts{{
    {"none", "No fault."},
    {"emergency_stop",
     "The emergency stop was pressed: the motor stopped the arm and was switched off, and the "
     "air muscles are holding the arm. Check the patient, release the emergency stop, then "
     "press Reset."},
    {"drive_fault",
     "The motor drive reported an internal fault and switched itself off; the air muscles are "
     "holding the arm. Note the error code, power-cycle the drive if it persists, then press "
     "Reset."},
    {"drive_not_following",
     "The motor delivered more torque than allowed, or stayed on when told to switch off, so "
     "it was switched off. Do not continue the session; ask a technician to check the motor "
     "drive."},
    {"device_link",
     "The connection to the exoskeleton reported an error, so the device was stopped. Check "
     "the cable and the device's power, then press Reset."},
    {"device_watchdog",
     "Several messages to or from the exoskeleton were lost in a row, so the device was "
     "stopped. Check the cable and the device's power, then press Reset."},
    {"cycle_timing",
     "The computer could not keep up with the control rhythm, so the device was stopped. Close "
     "other programs on this computer, then press Reset."},
    {"sensor_invalid",
     "A sensor sent an unusable value, so the device was stopped. Press Reset; if it happens "
     "again, ask a technician to check the sensors and their cables."},
    {"sensor_out_of_range",
     "A sensor reported a value the device cannot physically have, so the device was stopped. "
     "Press Reset; if it happens again, ask a technician to check the sensors."},
    {"sensor_jump",
     "A sensor reading jumped faster than the arm can move, so the device was stopped. Press "
     "Reset; if it happens again, ask a technician to check the sensors and their cables."},
    {"sensor_stale",
     "The sensors stopped sending new readings, so the device was stopped. Check the cable and "
     "the device's power, then press Reset."},
    {"sensor_frozen",
     "The sensor readings stopped changing while the motor was working, so the device was "
     "stopped. Move the arm gently by hand to show the sensors respond, then press Reset."},
    {"over_pressure",
     "The air pressure in a muscle rose above its safe maximum; the air is being released and "
     "the device was stopped. Check the air supply's pressure regulator, then press Reset."},
    {"joint_hard_limit",
     "The shoulder joint came too close to the end of its range, so the device was stopped. "
     "Guide the arm gently back into the middle of its range, then press Reset."},
    {"joint_overspeed",
     "The arm moved faster than allowed, so the device was stopped. Check the patient and the "
     "exercise settings, then press Reset."},
    {"controller_output",
     "The control software produced an invalid command, which was not sent; the device was "
     "stopped. Press Reset; if it happens again, report it to the software team."},
    {"pneumatic_hold",
     "A muscle does not keep its air while the arm is still (a leak, or a valve that does not "
     "close), so the device was stopped. Check the air hoses and their connections; if it "
     "happens again, ask a technician to check the valves."},
    {"interaction_torque",
     "The patient pushed against the exoskeleton harder than allowed, so it stopped pushing and "
     "switched its motor off gently; the air muscles are holding the arm. Check the patient and "
     "the exercise settings (a lower stiffness or a slower motion), then press Reset."},
    {"operator_lease",
     "This screen stopped responding while the exoskeleton was moving the arm, so the device "
     "was stopped. When the screen responds again, check the patient, then press Reset."},
    {"position_disagreement",
     "The joint's angle sensor and the motor's own position disagree (a sensor that froze or a "
     "belt that slipped), so the device was stopped. Do not continue the session; ask a "
     "technician to check the angle sensor and the belt."},
}};

}  // namespace

FaultCode firstFault(std::uint32_t conditions) noexcept {
  if (conditions == 0) return FaultCode::kNone;
  return static_cast<FaultCode>(std::countr_zero(conditions));
}

std::string_view technicalName(FaultCode code) noexcept {
  const auto i = static_cast<std::size_t>(code);
  return i < kTexts.size() ? kTexts[i].name : std::string_view("unknown");
}

std::string_view clinicianMessage(FaultCode code) noexcept {
  const auto i = static_cast<std::size_t>(code);
  return i < kTexts.size() ? kTexts[i].message : std::string_view("Unknown fault: press Reset.");
}

bool cutsMotorAtOnce(FaultCode code) noexcept {
  return code == FaultCode::kDriveFault || code == FaultCode::kDriveNotFollowing;
}

}  // namespace hybridarm::core
