#pragma once
/// What one therapy session is, as the GUI and the CLI both ask for it: the device, the profile,
/// the controller's settings (or none: the passive drives of the paper's (14)), who is in a
/// simulated exoskeleton, the clock, and whether and for whom it is recorded. TherapySession
/// (therapy_session.h) builds everything else from it. Plain values; units SI (rad, N m, s),
/// pressures kPa. Thread: values, no sharing. No throw beyond std::bad_alloc.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/control/controller_config.h"
#include "core/control/trajectory.h"
#include "core/profile/device_profile.h"
#include "core/rt/loop_status.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class SessionStore;

/// Which exoskeleton a session drives.
enum class DeviceKind : std::uint8_t {
  kSimulated,    ///< the built-in simulated plant ("sim")
  kEmulatedCan,  ///< the CANopen path to emulated nodes backed by the simulation ("can-emulated")
  kCan,          ///< the real exoskeleton on the profile's SocketCAN interface ("can")
};

/// "sim", "can-emulated", "can": the command-line, settings and record spelling.
[[nodiscard]] std::string_view deviceKindName(DeviceKind kind) noexcept;
[[nodiscard]] std::optional<DeviceKind> parseDeviceKind(std::string_view text) noexcept;
/// The device runs on the simulation (sim, can-emulated): a simulated patient is in it.
[[nodiscard]] constexpr bool isSimulated(DeviceKind kind) noexcept {
  return kind != DeviceKind::kCan;
}

/// Who is in the simulated exoskeleton: the named scenarios of docs/simulation.md "Simulated
/// patients" (#16); simulatedPatientScenario() gives each one's documented parameters.
enum class SimulatedPatientKind : std::uint8_t {
  kNobody,       ///< the exoskeleton alone
  kRelaxedArm,   ///< a relaxed arm: the exoskeleton carries its weight (exoskeleton_with_arm load)
  kActive,       ///< the paper's active patient: performs a motion of their own, stiffly
  kCooperative,  ///< goes with the session's own motion, a reaction late, with a settable weakness
  kResisting,    ///< holds the arm where the session starts, against the device
  kSpasm,        ///< a relaxed arm that, at a given time, contracts suddenly (a spasm)
};

/// "nobody", "relaxed_arm", "active", "cooperative", "resisting", "spasm".
[[nodiscard]] std::string_view simulatedPatientName(SimulatedPatientKind kind) noexcept;
[[nodiscard]] std::optional<SimulatedPatientKind> parseSimulatedPatientName(
    std::string_view text) noexcept;
/// The exoskeleton carries the arm's weight (a relaxed arm, with or without its spasm); an active
/// patient carries their own.
[[nodiscard]] constexpr bool carriesArmWeight(SimulatedPatientKind kind) noexcept {
  return kind == SimulatedPatientKind::kRelaxedArm || kind == SimulatedPatientKind::kSpasm;
}

/// The simulated patient (device/sim/human_model.h). The muscles and the motion act for the kinds
/// that move (active, cooperative, resisting), the spasm for every kind but nobody.
struct SimulatedPatient {
  SimulatedPatientKind kind = SimulatedPatientKind::kActive;
  double stiffness_nm_per_rad = 300.0;  ///< the muscles' PD toward the motion
  double damping_nms_per_rad = 9.0;
  double max_torque_nm = 30.0;  ///< saturation of the muscle torque
  double reaction_delay_s = 0.0;
  double weakness = 0.0;  ///< 0 full strength .. 1 none
  /// What the patient tries to do; nullopt: the session's trajectory when it moves (harmonic,
  /// sweep), else a gentle harmonic around its start (+-25 deg at 0.25 Hz, faded in and out);
  /// a resisting patient holds the start.
  std::optional<TrajectorySpec> motion;
  double motion_start_s = 1.0;  ///< plant time at which the motion starts
  /// The motion starts when the device starts driving, lag_s later (motion_start_s unused).
  bool start_with_device = false;
  double lag_s = 0.0;
  double spasm_torque_nm = 0.0;  ///< 0: no spasm
  double spasm_start_s = 0.0;    ///< plant time
  double spasm_duration_s = 0.0;
};

/// The documented parameters of a named scenario (docs/simulation.md "Simulated patients").
[[nodiscard]] SimulatedPatient simulatedPatientScenario(SimulatedPatientKind kind);

/// Where the simulated joint starts. Unset: at the controller's starting point (the hold angle,
/// or the trajectory's centre), with the bundle pressures that balance the load there, as a
/// therapist leaves the device before pressing Start.
struct SimulationStart {
  std::optional<double> q_rad;
  std::optional<double> pa_kpa;  ///< with pb_kpa: both, or neither
  std::optional<double> pb_kpa;
};

/// Safety values a session sets for itself (docs/safety.md, "Limits of a session").
struct SafetyOverrides {
  /// The supervisor's joint-velocity limit [rad/s]; the fault threshold follows at 1.5 times it.
  std::optional<double> velocity_limit_rad_s;
  /// The interaction-torque reflex's yield threshold for this patient [N m at the joint], at most
  /// the profile's interaction_yield_nm (the default).
  std::optional<double> interaction_yield_nm;
};

/// The simulated plant's own truth where it differs from the profile (#20): the patient's arm
/// and the joint's friction. Unset fields take the profile's values. The controller, the
/// supervisor and the start's gravity balance never see these: they work from the profile, as
/// on the real device, whose patient is whoever sits in it. Simulated devices only.
/// The arm is the part of the profile's exoskeleton_with_arm load (4.2) that is not the
/// exoskeleton (4.1): M_arm = M_with_arm - M_exo, its centre of mass and inertia likewise
/// (core/session/plant_truth.h; docs/simulation.md "The plant's truth").
struct PlantTruth {
  std::optional<double> arm_mass_kg;       ///< M of the arm alone
  std::optional<double> arm_com_m;         ///< distance of the arm's centre of mass from the axis
  std::optional<double> arm_inertia_kgm2;  ///< the arm's about the axis; unset: scaled, m l^2
  /// Times the profile's Coulomb Tc and viscous N friction (11); the explicit values win.
  std::optional<double> friction_scale;
  std::optional<double> coulomb_friction_nm;   ///< Tc at the joint
  std::optional<double> viscous_friction_nms;  ///< N at the joint [N m s/rad]

  [[nodiscard]] bool any() const noexcept {
    return arm_mass_kg || arm_com_m || arm_inertia_kgm2 || friction_scale || coulomb_friction_nm ||
           viscous_friction_nms;
  }
};

/// For whom the session is recorded; no store: not recorded.
struct SessionRecordRequest {
  SessionStore* store = nullptr;  ///< not owned; outlives the session
  std::int64_t patient_id = 0;
  std::string therapist;
};

struct SessionRequest {
  DeviceKind device = DeviceKind::kSimulated;
  DeviceProfile profile;
  std::string profile_text;    ///< the profile as loaded: what the record keeps and hashes
  std::string profile_source;  ///< a path, or "built-in paper-j2"
  /// nullopt: the passive drives of (14) (drives off, the sim's bundles at `start`'s pressures).
  std::optional<ControllerConfig> controller;
  SimulatedPatient patient;  ///< simulated devices only
  SimulationStart start;     ///< simulated devices only
  PlantTruth plant_truth{};  ///< simulated devices only
  std::uint64_t sensor_seed = 1;
  SafetyOverrides safety;
  ClockMode clock = ClockMode::kRealtime;
  /// > 0: the loop stops after this much loop time (a headless run); 0: until finish().
  double duration_s = 0.0;
  /// Drive from the first cycle (headless runs); false: wait for ControlFacade::startTherapy().
  bool drive_at_start = false;
  /// CAN devices: every frame the master sends and receives goes into this candump log ("": none).
  std::string can_log_path;
  SessionRecordRequest record;
  /// The controller's model of the patient's arm and the joint's friction (#20): a calibration
  /// (core/session/arm_calibration.h) replaces the profile's exoskeleton_with_arm load and
  /// friction for the controller only. nullopt with use_patient_calibration: TherapySession::open
  /// takes the recorded patient's latest from the store, if they have one.
  std::optional<ArmCalibration> arm_calibration;
  /// false: the profile's model even for a calibrated patient (a calibration's own motion, or a
  /// comparison without calibration).
  bool use_patient_calibration = true;
};

}  // namespace hybridarm::core
