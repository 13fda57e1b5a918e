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
  switch (kind) {
    case SimulatedPatientKind::kNobody:
      return "nobody";
    case SimulatedPatientKind::kRelaxedArm:
      return "relaxed_arm";
    case SimulatedPatientKind::kActive:
      return "active";
  }
  return "?";
}

std::optional<SimulatedPatientKind> parseSimulatedPatientName(std::string_view text) noexcept {
  for (const auto k : {SimulatedPatientKind::kNobody, SimulatedPatientKind::kRelaxedArm,
                       SimulatedPatientKind::kActive}) {
    if (simulatedPatientName(k) == text) return k;
  }
  return std::nullopt;
}

}  // namespace hybridarm::core
