#include "core/session/session_request.h"

#include <array>

namespace hybridarm::core {
namespace {

struct DeviceName {
  DeviceKind kind;
  std::string_view name;
};

constexpr std::array kDeviceNames{DeviceName{DeviceKind::kSimulated, "sim"},
                                  DeviceName{DeviceKind::kEmulatedCan, "can-emulated"},
                                  DeviceName{DeviceKind::kCan, "can"}};

struct PatientName {
  SimulatedPatientKind kind;
  std::string_view name;
};

constexpr std::array kPatientNames{PatientName{SimulatedPatientKind::kNobody, "nobody"},
                                   PatientName{SimulatedPatientKind::kRelaxedArm, "relaxed_arm"},
                                   PatientName{SimulatedPatientKind::kActive, "active"},
                                   PatientName{SimulatedPatientKind::kCooperative, "cooperative"},
                                   PatientName{SimulatedPatientKind::kResisting, "resisting"},
                                   PatientName{SimulatedPatientKind::kSpasm, "spasm"}};

}  // namespace

std::string_view deviceKindName(DeviceKind kind) noexcept {
  for (const DeviceName& d : kDeviceNames) {
    if (d.kind == kind) return d.name;
  }
  return "?";
}

std::optional<DeviceKind> parseDeviceKind(std::string_view text) noexcept {
  for (const DeviceName& d : kDeviceNames) {
    if (d.name == text) return d.kind;
  }
  return std::nullopt;
}

std::string_view simulatedPatientName(SimulatedPatientKind kind) noexcept {
  for (const PatientName& p : kPatientNames) {
    if (p.kind == kind) return p.name;
  }
  return "?";
}

std::optional<SimulatedPatientKind> parseSimulatedPatientName(std::string_view text) noexcept {
  for (const PatientName& p : kPatientNames) {
    if (p.name == text) return p.kind;
  }
  return std::nullopt;
}

SimulatedPatient simulatedPatientScenario(SimulatedPatientKind kind) {
  SimulatedPatient p;
  p.kind = kind;
  switch (kind) {
    case SimulatedPatientKind::kNobody:
    case SimulatedPatientKind::kRelaxedArm:
    case SimulatedPatientKind::kActive:  // the simulation's defaults: 300 N m/rad, 9, 30 N m
      break;
    case SimulatedPatientKind::kCooperative:
      // A soft PD toward the session's own motion, from when the device starts, 0.15 s late:
      // a patient who goes with the device instead of insisting on their own timing.
      p.stiffness_nm_per_rad = 40.0;
      p.damping_nms_per_rad = 2.0;
      p.max_torque_nm = 15.0;
      p.start_with_device = true;
      p.lag_s = 0.15;
      break;
    case SimulatedPatientKind::kResisting:
      // Holds the start with the same muscles, up to 15 N m.
      p.stiffness_nm_per_rad = 40.0;
      p.damping_nms_per_rad = 2.0;
      p.max_torque_nm = 15.0;
      break;
    case SimulatedPatientKind::kSpasm:
      // A relaxed arm; 3 s in, 15 N m towards smaller angles for 1 s, rising within 20 ms.
      p.spasm_torque_nm = -15.0;
      p.spasm_start_s = 3.0;
      p.spasm_duration_s = 1.0;
      break;
  }
  return p;
}

}  // namespace hybridarm::core
