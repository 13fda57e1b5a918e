#pragma once
/// How the UI gets an exoskeleton to drive without knowing what it is: a DeviceConnector (built
/// in main: the simulated exoskeleton today, CAN with issue #7) opens a DeviceLink for a session,
/// and the link's ControlFacade is the one door to its control loop. The UI never includes device
/// headers. Thread: GUI thread. connect() throws std::exception whose what() is a sentence the
/// therapist can act on.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/control/control_facade.h"
#include "core/profile/device_profile.h"

namespace hybridarm::ui {

/// Who is in the simulated exoskeleton (a real device ignores it).
enum class SimulatedPatient : std::uint8_t {
  kActive,      ///< an active patient who moves along the session's trajectory
  kRelaxedArm,  ///< a relaxed arm: the exoskeleton carries its weight
  kNobody,      ///< the exoskeleton alone
};

struct DeviceRequest {
  core::ControllerConfig config;  ///< the settings the session starts with
  SimulatedPatient patient = SimulatedPatient::kActive;
  std::uint64_t seed = 1;  ///< sensor noise of a simulation
};

/// An open exoskeleton for one session: the plant, its therapy handler and their facade. The
/// loop is not started; destroying the link stops it.
class DeviceLink {
 public:
  DeviceLink() = default;
  DeviceLink(const DeviceLink&) = delete;
  DeviceLink& operator=(const DeviceLink&) = delete;
  virtual ~DeviceLink() = default;

  [[nodiscard]] virtual core::ControlFacade& facade() = 0;
  /// "sim" or "can" (SessionInfo::device_kind).
  [[nodiscard]] virtual std::string kind() const = 0;
  /// Plant::name(), e.g. "sim" or "can0".
  [[nodiscard]] virtual std::string name() const = 0;
  /// The plant's joints in telemetry order, e.g. {"J2"}; the supervised joint is the first.
  [[nodiscard]] virtual std::vector<std::string> jointNames() const = 0;
  /// Device-side parameters for the session record (a JSON object's text).
  [[nodiscard]] virtual std::string parametersJson() const = 0;
};

class DeviceConnector {
 public:
  DeviceConnector() = default;
  DeviceConnector(const DeviceConnector&) = delete;
  DeviceConnector& operator=(const DeviceConnector&) = delete;
  virtual ~DeviceConnector() = default;

  /// "sim" or "can".
  [[nodiscard]] virtual std::string kind() const = 0;
  /// Opens the device for a session with `profile`.
  [[nodiscard]] virtual std::unique_ptr<DeviceLink> connect(const core::DeviceProfile& profile,
                                                            const DeviceRequest& request) = 0;
};

}  // namespace hybridarm::ui
