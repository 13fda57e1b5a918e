#pragma once
/// What `hybridarm-cli run` asks for (RunRequest, with the paper's sweep as every motion), and
/// the core::SessionRequest it becomes: the CLI's adapter over the session service, which the
/// acceptance tests use too. No Qt. Units SI (rad, N m), pressures kPa.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/control/controller_config.h"
#include "core/session/session_request.h"

namespace hybridarm::app {

enum class RunMode : std::uint8_t { kPassive, kPatient, kRobot, kAssist };
/// The simulated patient: core's named scenarios (session_request.h).
using PatientKind = core::SimulatedPatientKind;
enum class PneumaticsKind : std::uint8_t { kLowFrequency, kBalance, kFixed, kOff };
/// sim, can-emulated, can (core::parseDeviceKind, deviceKindName).
using PlantKind = core::DeviceKind;

std::optional<RunMode> parseRunMode(std::string_view name);
std::string_view runModeName(RunMode mode);
/// none, relaxed (or passive), active, cooperative, resisting, spasm.
std::optional<PatientKind> parsePatientKind(std::string_view name);
std::optional<PneumaticsKind> parsePneumaticsKind(std::string_view name);

/// A session to run. Unset optionals take the mode's defaults (docs/control.md "Headless runs").
struct RunRequest {
  RunMode mode = RunMode::kPassive;
  PlantKind plant = PlantKind::kSimulated;
  /// CAN plants: record every frame the master sends and receives in this candump log ("" none).
  /// The emulated bus is recorded from its start-up on; the real one from the first cycle.
  std::string can_log_path;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  bool realtime = false;
  std::optional<PatientKind> patient;      ///< default: relaxed arm for robot, active otherwise
  std::optional<double> patient_lag_s;     ///< cooperative: how late they go with the device
  std::optional<double> patient_weakness;  ///< 0 full strength .. 1 none
  std::optional<double> spasm_start_s;     ///< spasm: when it starts (plant time)
  std::optional<double> spasm_torque_nm;   ///< spasm: its torque (sign: direction)
  std::optional<double> spasm_duration_s;
  core::PlantTruth plant_truth{};  ///< the simulated arm and friction, where not the profile's
  std::optional<double> stiffness_nm_per_rad;
  std::optional<double> damping_nms_per_rad;
  std::optional<double> arm_support;      ///< 0..1 of the arm's weight (patient in charge, assist)
  std::optional<bool> observe_friction;   ///< ControllerConfig::observe_friction (default: off)
  std::optional<double> q0_rad;           ///< default 235 deg
  std::optional<double> qm_rad;           ///< default 40 deg (robot), 55 deg (others)
  std::optional<double> omega_max_rad_s;  ///< default 6 rad/s
  double sweep_start_s = 1.0;             ///< plant time the sweep starts (the paper: t = 1 s)
  double sweep_duration_s = 5.0;          ///< the paper: t = 1..6 s
  double sweep_fade_in_s = 1.0;           ///< amplitude fade-in: the motion starts at rest
  double sweep_fade_out_s = 1.0;  ///< amplitude fade-out after the sweep: it ends at q0 at rest
  std::optional<PneumaticsKind> pneumatics;
  std::optional<double> pa_kpa;
  std::optional<double> pb_kpa;
  std::optional<double> cocontraction_kpa;
  /// The supervisor's joint-velocity limit [rad/s]; default: defaultSafetyLimits() (pi rad/s).
  /// A sweep whose peak velocity qm * omega_max exceeds it is refused, not silently limited
  /// (TherapySession::open).
  std::optional<double> velocity_limit_rad_s;
  /// The interaction reflex's yield threshold for this patient [N m]; default: the profile's
  /// (safety.interaction_yield_nm). Lower only: above the profile's it is refused by name.
  std::optional<double> interaction_yield_nm;
  /// false: the profile's arm model even for a patient with a calibration (#20); true: a recorded
  /// patient's latest calibration, if any (core::SessionRequest::use_patient_calibration).
  bool use_patient_calibration = true;
  /// Start driving at the first cycle (headless runs); false waits for TherapyCommand::kStart.
  bool start_on_session_start = true;
};

/// The controller's configuration for the request (modes other than passive).
core::ControllerConfig controllerConfigFor(const RunRequest& request);

/// The session the request describes, for TherapySession (core/session): the controller's
/// settings, the simulated patient (following the sweep), the start (the paper's pa = 10 kPa,
/// pb = 0 for the passive drives), the velocity limit, the clock and the duration. `profile`,
/// `profile_text` and `profile_source` as loaded. Not recorded (the caller sets request.record).
core::SessionRequest sessionRequestFor(const RunRequest& request,
                                       const core::DeviceProfile& profile, std::string profile_text,
                                       std::string profile_source);

}  // namespace hybridarm::app
