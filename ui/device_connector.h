#pragma once
/// How the UI gets an exoskeleton to drive without knowing what it is: a DeviceConnector (built
/// in main: the simulated exoskeleton, the emulated CAN bus, the real CAN bus) opens a DeviceLink
/// for a session,
/// and the link's ControlFacade is the one door to its control loop. The UI never includes device
/// headers. Thread: GUI thread. connect() throws std::exception whose what() is a sentence the
/// therapist can act on.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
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

/// Which exoskeleton a session drives.
enum class DeviceKind : std::uint8_t {
  kSimulated,    ///< the built-in simulated plant (`--plant sim`)
  kEmulatedCan,  ///< the CANopen path to emulated nodes backed by the simulation (`can-emulated`)
  kCan,          ///< the real exoskeleton on the profile's SocketCAN interface (`can`)
};

/// "sim", "can-emulated", "can": the command-line and settings spelling.
[[nodiscard]] const char* deviceKindName(DeviceKind kind) noexcept;
/// The kind for a spelling, or false.
[[nodiscard]] bool parseDeviceKind(std::string_view text, DeviceKind& out) noexcept;

struct DeviceRequest {
  DeviceKind device = DeviceKind::kSimulated;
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
  /// "sim", "can-emulated" or "can" (SessionInfo::device_kind).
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

  /// Opens the device request.device for a session with `profile`.
  [[nodiscard]] virtual std::unique_ptr<DeviceLink> connect(const core::DeviceProfile& profile,
                                                            const DeviceRequest& request) = 0;
};

}  // namespace hybridarm::ui
