#pragma once
/// The plant interface: what the control loop sees of an exoskeleton, simulated (device/sim) or
/// real (device/can). One exchange per control cycle: read() the sensors, then write() the
/// commands. Units SI at the interface (rad, N m, s) with pressures in kPa gauge as equations
/// (1)-(2) use. Thread: both calls come from the real-time thread only; implementations must not
/// allocate, lock or block beyond the device I/O itself, and never throw.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hybridarm::core {

inline constexpr std::size_t kMaxJoints = 4;  ///< J1..J4 of the exoskeleton

/// The motor drive's state, summarised from the CiA 402 statusword (or the simulated drive's).
enum class DriveState : std::uint8_t {
  kDisabled,   ///< power stage off (switch on disabled / ready to switch on / switched on)
  kEnabled,    ///< operation enabled: the torque command is applied
  kQuickStop,  ///< quick stop active
  kFault,      ///< fault (the drive's own protection tripped)
};

/// Readings of one joint, as the sensors give them (quantised, noisy, possibly stale).
struct JointSensors {
  double q_rad = 0.0;                   ///< joint angle sensor, from the Y axis as in the paper
  double pa_kpa = 0.0;                  ///< pressure sensor of bundle a, gauge
  double pb_kpa = 0.0;                  ///< pressure sensor of bundle b, gauge
  double motor_torque_actual_nm = 0.0;  ///< the drive's torque actual value, at the motor axis
  double motor_velocity_rad_s = 0.0;    ///< the drive's velocity actual value, at the motor axis
  DriveState drive_state = DriveState::kDisabled;
  std::uint32_t drive_error_code = 0;  ///< the drive's error code when in kFault (0 otherwise)
  /// The drive's position actual value (CiA 402 0x6064) at the motor axis [rad], counted from the
  /// drive's power-up: the joint encoder's cross-check through the gear ratios (#16). Only when
  /// motor_position_valid: a device that does not report it leaves the check off.
  double motor_position_rad = 0.0;
  bool motor_position_valid = false;
};

/// What a simulation knows and a real device does not: the exact state and the interaction
/// torque between patient and exoskeleton. Used by validation tests and reported as telemetry; the
/// controller must not rely on it.
struct JointTruth {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double qdd_rad_s2 = 0.0;
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
  double motor_torque_nm = 0.0;        ///< torque the motor delivers, at the motor axis
  double interaction_torque_nm = 0.0;  ///< Qh: torque the patient applies to the exoskeleton
  double pneumatic_torque_nm = 0.0;    ///< Qp (3) on the true pressures
};

struct SensorFrame {
  std::int64_t timestamp_ns = 0;  ///< plant time of the sample (sim) or receive time (device)
  std::uint64_t sequence = 0;     ///< increments by one per exchange
  std::size_t joint_count = 0;
  std::array<JointSensors, kMaxJoints> joints{};
  /// The hardware e-stop contact (the pneumatic node's input, #16): true while it is pressed or
  /// its circuit is open. The supervisor faults in the same cycle; a reset needs it released.
  bool emergency_stop_contact = false;
  bool truth_valid = false;  ///< true only for a simulated plant
  std::array<JointTruth, kMaxJoints> truth{};
};

/// How a bundle is commanded.
enum class BundleCommandMode : std::uint8_t {
  kValves,            ///< inlet and exhaust valve openings, 0..1 each (proportional or PWM duty)
  kPressureSetpoint,  ///< a pressure set-point for a node with its own pressure regulator
};

struct BundleCommand {
  BundleCommandMode mode = BundleCommandMode::kValves;
  double inlet_opening = 0.0;          ///< 0 closed .. 1 fully open (kValves)
  double exhaust_opening = 0.0;        ///< 0 closed .. 1 fully open (kValves)
  double pressure_setpoint_kpa = 0.0;  ///< gauge (kPressureSetpoint)
};

struct JointCommand {
  bool enable = false;           ///< motor drive enabled; false: power stage off
  double motor_torque_nm = 0.0;  ///< torque command at the motor axis
  BundleCommand bundle_a;
  BundleCommand bundle_b;
};

struct CommandFrame {
  std::uint64_t sequence = 0;
  std::size_t joint_count = 0;
  std::array<JointCommand, kMaxJoints> joints{};
};

/// Outcome of one read() or write().
enum class ExchangeStatus : std::uint8_t {
  kOk,
  kLate,    ///< data arrived, but after its deadline
  kMissed,  ///< no data this cycle (the previous frame is kept)
  kFault,   ///< the device reports a fault or the link is down
};

class Plant {
 public:
  Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;
  virtual ~Plant() = default;

  /// A short name for status lines, e.g. "sim" or "can0".
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  [[nodiscard]] virtual std::size_t jointCount() const noexcept = 0;
  /// Control period the plant was configured for [s].
  [[nodiscard]] virtual double periodSeconds() const noexcept = 0;

  /// Latest sensor readings. Real-time safe.
  virtual ExchangeStatus read(SensorFrame& out) noexcept = 0;
  /// Commands for the coming period. A simulated plant advances by exactly one period here.
  virtual ExchangeStatus write(const CommandFrame& in) noexcept = 0;
};

}  // namespace hybridarm::core
