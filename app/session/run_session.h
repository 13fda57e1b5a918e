#pragma once
/// The wiring of a headless session: the plant (the simulated exoskeleton with its patient, the
/// same simulation behind the emulated CAN nodes, or the real exoskeleton on the profile's CAN
/// interface) and the cycle handler for the chosen mode, from a RunRequest (what
/// `hybridarm-cli run` parses and the acceptance tests build). No Qt.
/// Units SI (rad, N m), pressures kPa. Not real-time; makeRunSession() throws
/// std::invalid_argument with a clear message for a request that cannot run, and for the CAN
/// plants what opening them throws (core::ProfileError, device::can::CanStartupError).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/control/therapy_handler.h"
#include "core/rt/passive_handler.h"
#include "core/safety/safety_limits.h"
#include "device/can/transport/candump_recorder.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::app {

enum class RunMode : std::uint8_t { kPassive, kPatient, kRobot, kAssist };
enum class PatientKind : std::uint8_t { kNone, kPassiveArm, kActive };
enum class PneumaticsKind : std::uint8_t { kLowFrequency, kBalance, kFixed, kOff };
/// sim: the simulated plant; can-emulated: the CANopen master over a socketpair to emulated nodes
/// backed by the same simulation; can: the profile's SocketCAN interface (the real exoskeleton).
enum class PlantKind : std::uint8_t { kSim, kCanEmulated, kCan };

std::optional<RunMode> parseRunMode(std::string_view name);
std::string_view runModeName(RunMode mode);
std::optional<PatientKind> parsePatientKind(std::string_view name);
std::optional<PneumaticsKind> parsePneumaticsKind(std::string_view name);
std::optional<PlantKind> parsePlantKind(std::string_view name);
std::string_view plantKindName(PlantKind kind);

/// A session to run. Unset optionals take the mode's defaults (docs/control.md "Headless runs").
struct RunRequest {
  RunMode mode = RunMode::kPassive;
  PlantKind plant = PlantKind::kSim;
  /// CAN plants: record every frame the master sends and receives in this candump log ("" none).
  /// The emulated bus is recorded from its start-up on; the real one from the first cycle.
  std::string can_log_path;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  bool realtime = false;
  std::optional<PatientKind> patient;   ///< default: passive arm for robot, active otherwise
  std::optional<double> stiffness_nm_per_rad;
  std::optional<double> damping_nms_per_rad;
  std::optional<double> q0_rad;          ///< default 235 deg
  std::optional<double> qm_rad;          ///< default 40 deg (robot), 55 deg (others)
  std::optional<double> omega_max_rad_s; ///< default 6 rad/s
  double sweep_start_s = 1.0;            ///< plant time the sweep starts (the paper: t = 1 s)
  double sweep_duration_s = 5.0;         ///< the paper: t = 1..6 s
  double sweep_fade_in_s = 1.0;          ///< amplitude fade-in: the motion starts at rest
  double sweep_fade_out_s = 1.0;         ///< amplitude fade-out after the sweep: it ends at q0 at rest
  std::optional<PneumaticsKind> pneumatics;
  std::optional<double> pa_kpa;
  std::optional<double> pb_kpa;
  std::optional<double> cocontraction_kpa;
  /// The supervisor's joint-velocity limit [rad/s]; default: defaultSafetyLimits() (pi rad/s).
  /// A sweep whose peak velocity qm * omega_max exceeds it is refused, not silently limited.
  std::optional<double> velocity_limit_rad_s;
  /// Start driving at the first cycle (headless runs); false waits for TherapyCommand::kStart.
  bool start_on_session_start = true;
};

/// The supervisor state code of a driven cycle (ControllerOutputs::state_code).
inline constexpr std::uint32_t kDrivenStateCode = static_cast<std::uint32_t>(core::SupervisorState::kRunning);

struct RunSession {
  core::JointProfile joint;
  /// The simulation (kSim; null for the CAN plants, whose bus_plant owns it or has none).
  std::unique_ptr<device::SimulatedPlant> plant;
  /// RunRequest::can_log_path's recorder; outlives the plant that feeds it. stop() it after the run.
  std::unique_ptr<device::can::CandumpRecorder> can_log;
  /// kCanEmulated, kCan: the plant the loop drives.
  std::unique_ptr<core::Plant> bus_plant;
  /// The plant the loop drives.
  [[nodiscard]] core::Plant& loopPlant() const { return bus_plant ? *bus_plant : *plant; }
  std::unique_ptr<core::PassiveHandler> passive;
  std::unique_ptr<core::TherapyHandler> therapy;
  double motor_limit_nm = 0.0;
  /// The supervisor's limits in force (passive mode: those it would enforce). Between the soft
  /// limits, the free range, neither a virtual wall nor an end stop acts.
  core::SafetyLimits limits;
  [[nodiscard]] core::CycleHandler& handler() const;
};

/// The controller's configuration for the request (modes other than passive).
core::ControllerConfig controllerConfigFor(const RunRequest& request);
RunSession makeRunSession(const core::DeviceProfile& profile, const RunRequest& request);

/// What the supervisor reported over the session, drained from the handler's event ring.
struct SessionEvents {
  std::uint64_t events = 0;
  std::uint64_t faults = 0;
  std::string first_fault;   ///< technical name and clinician's sentence of the first fault
  std::string final_state;   ///< "Running", "Fault", ... or "passive"
};
/// Takes the events queued so far into `into`; call it from the consumer thread during the run
/// (the ring holds TherapyHandlerOptions::event_capacity) and once after it.
/// `each`, when given, sees every event in order (e.g. to record it).
void drainEvents(RunSession& session, SessionEvents& into,
                 const std::function<void(const core::SupervisorEvent&)>& each = {});

}  // namespace hybridarm::app
