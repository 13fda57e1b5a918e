#include "core/store/channels.h"

#include <array>
#include <cstddef>

#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

using T = ChannelType;

constexpr std::size_t kSensors = offsetof(TelemetrySample, sensors);
constexpr std::size_t kSensorJoints = kSensors + offsetof(SensorFrame, joints);
constexpr std::size_t kTruthJoints = kSensors + offsetof(SensorFrame, truth);
constexpr std::size_t kCommand = offsetof(TelemetrySample, command);
constexpr std::size_t kCommandJoints = kCommand + offsetof(CommandFrame, joints);
constexpr std::size_t kBundleA = kCommandJoints + offsetof(JointCommand, bundle_a);
constexpr std::size_t kBundleB = kCommandJoints + offsetof(JointCommand, bundle_b);
constexpr std::size_t kOutputs = offsetof(TelemetrySample, outputs);
constexpr std::size_t kOutputJoints = kOutputs + offsetof(ControllerOutputs, joints);

constexpr ChannelDef sampleField(std::string_view name, std::string_view unit, T type,
                                 std::size_t offset, std::size_t size,
                                 std::string_view description) {
  return {name, unit, type, false, offset, 0, static_cast<std::uint8_t>(size), description};
}

constexpr ChannelDef jointField(std::string_view name, std::string_view unit, T type,
                                std::size_t offset, std::size_t stride, std::size_t size,
                                std::string_view description) {
  return {name, unit, type, true, offset, stride, static_cast<std::uint8_t>(size), description};
}

constexpr std::size_t kJs = sizeof(JointSensors);
constexpr std::size_t kJt = sizeof(JointTruth);
constexpr std::size_t kJc = sizeof(JointCommand);
constexpr std::size_t kJo = sizeof(JointControllerOutputs);

constexpr std::array kChannels{
    sampleField("cycle", "-", T::kU64, offsetof(TelemetrySample, cycle),
                sizeof(TelemetrySample::cycle), "cycle index since the loop started"),
    sampleField("loop_time", "ns", T::kI64, offsetof(TelemetrySample, loop_time_ns),
                sizeof(TelemetrySample::loop_time_ns),
                "deadline the cycle was released for, loop clock"),
    sampleField("plant_time", "ns", T::kI64, offsetof(TelemetrySample, plant_time_ns),
                sizeof(TelemetrySample::plant_time_ns), "the plant's clock for the cycle"),
    sampleField("wake_latency", "ns", T::kI64, offsetof(TelemetrySample, wake_latency_ns),
                sizeof(TelemetrySample::wake_latency_ns),
                "actual wake minus deadline (loop latency)"),
    sampleField("compute", "ns", T::kI64, offsetof(TelemetrySample, compute_ns),
                sizeof(TelemetrySample::compute_ns), "wake to the end of Plant::write()"),
    sampleField("missed_deadlines", "-", T::kU64, offsetof(TelemetrySample, missed_deadlines),
                sizeof(TelemetrySample::missed_deadlines), "deadlines skipped after this cycle"),
    sampleField("overrun", "-", T::kU64, offsetof(TelemetrySample, overrun),
                sizeof(TelemetrySample::overrun), "1: the cycle ended after the next deadline"),
    sampleField("emergency_stop", "-", T::kU64, offsetof(TelemetrySample, emergency_stop),
                sizeof(TelemetrySample::emergency_stop), "1: the cycle saw the e-stop flag"),
    sampleField("read_status", "-", T::kU64, offsetof(TelemetrySample, read_status),
                sizeof(TelemetrySample::read_status),
                "Plant::read(): 0 ok, 1 late, 2 missed, 3 fault"),
    sampleField("write_status", "-", T::kU64, offsetof(TelemetrySample, write_status),
                sizeof(TelemetrySample::write_status),
                "Plant::write(): 0 ok, 1 late, 2 missed, 3 fault"),
    sampleField("sensor_time", "ns", T::kI64, kSensors + offsetof(SensorFrame, timestamp_ns),
                sizeof(SensorFrame::timestamp_ns), "SensorFrame timestamp"),
    sampleField("sensor_sequence", "-", T::kU64, kSensors + offsetof(SensorFrame, sequence),
                sizeof(SensorFrame::sequence), "SensorFrame sequence"),
    sampleField("sensor_joint_count", "-", T::kU64, kSensors + offsetof(SensorFrame, joint_count),
                sizeof(SensorFrame::joint_count), "joints in the SensorFrame"),
    sampleField("truth_valid", "-", T::kU64, kSensors + offsetof(SensorFrame, truth_valid),
                sizeof(SensorFrame::truth_valid),
                "1: the truth channels hold a simulation's state"),
    sampleField("command_sequence", "-", T::kU64, kCommand + offsetof(CommandFrame, sequence),
                sizeof(CommandFrame::sequence), "CommandFrame sequence"),
    sampleField("command_joint_count", "-", T::kU64, kCommand + offsetof(CommandFrame, joint_count),
                sizeof(CommandFrame::joint_count), "joints in the CommandFrame"),
    sampleField("state_code", "-", T::kU64,
                kOutputs + offsetof(ControllerOutputs, supervisor_state),
                sizeof(ControllerOutputs::supervisor_state),
                "the supervisor's state (SupervisorState: 0 disabled, 1 ready, 2 running, 3 "
                "stopping, 4 fault)"),
    sampleField("fault_code", "-", T::kU64, kOutputs + offsetof(ControllerOutputs, fault),
                sizeof(ControllerOutputs::fault), "the latched fault (FaultCode); 0 for none"),
    sampleField("active_limits", "-", T::kU64,
                kOutputs + offsetof(ControllerOutputs, active_limits),
                sizeof(ControllerOutputs::active_limits), "bits: the limits that acted this cycle"),

    jointField("q", "rad", T::kF64, kSensorJoints + offsetof(JointSensors, q_rad), kJs,
               sizeof(double), "joint angle sensor"),
    jointField("pa", "kPa", T::kF64, kSensorJoints + offsetof(JointSensors, pa_kpa), kJs,
               sizeof(double), "pressure sensor, bundle a, gauge"),
    jointField("pb", "kPa", T::kF64, kSensorJoints + offsetof(JointSensors, pb_kpa), kJs,
               sizeof(double), "pressure sensor, bundle b, gauge"),
    jointField("motor_torque_actual", "N m", T::kF64,
               kSensorJoints + offsetof(JointSensors, motor_torque_actual_nm), kJs, sizeof(double),
               "drive's torque actual value, motor axis"),
    jointField("motor_velocity", "rad/s", T::kF64,
               kSensorJoints + offsetof(JointSensors, motor_velocity_rad_s), kJs, sizeof(double),
               "drive's velocity actual value, motor axis"),
    jointField("drive_state", "-", T::kU64, kSensorJoints + offsetof(JointSensors, drive_state),
               kJs, sizeof(JointSensors::drive_state),
               "0 disabled, 1 enabled, 2 quick stop, 3 fault"),
    jointField("drive_error_code", "-", T::kU64,
               kSensorJoints + offsetof(JointSensors, drive_error_code), kJs,
               sizeof(JointSensors::drive_error_code), "drive error code in fault"),
    jointField("truth.q", "rad", T::kF64, kTruthJoints + offsetof(JointTruth, q_rad), kJt,
               sizeof(double), "simulation: exact angle"),
    jointField("truth.qd", "rad/s", T::kF64, kTruthJoints + offsetof(JointTruth, qd_rad_s), kJt,
               sizeof(double), "simulation: exact velocity"),
    jointField("truth.qdd", "rad/s^2", T::kF64, kTruthJoints + offsetof(JointTruth, qdd_rad_s2),
               kJt, sizeof(double), "simulation: exact acceleration"),
    jointField("truth.pa", "kPa", T::kF64, kTruthJoints + offsetof(JointTruth, pa_kpa), kJt,
               sizeof(double), "simulation: exact pressure, bundle a"),
    jointField("truth.pb", "kPa", T::kF64, kTruthJoints + offsetof(JointTruth, pb_kpa), kJt,
               sizeof(double), "simulation: exact pressure, bundle b"),
    jointField("truth.motor_torque", "N m", T::kF64,
               kTruthJoints + offsetof(JointTruth, motor_torque_nm), kJt, sizeof(double),
               "simulation: motor torque delivered, motor axis"),
    jointField("truth.Qh", "N m", T::kF64,
               kTruthJoints + offsetof(JointTruth, interaction_torque_nm), kJt, sizeof(double),
               "simulation: patient's torque on the exoskeleton (true Qh)"),
    jointField("truth.Qp", "N m", T::kF64, kTruthJoints + offsetof(JointTruth, pneumatic_torque_nm),
               kJt, sizeof(double), "simulation: Qp (3) on the true pressures"),
    jointField("cmd.enable", "-", T::kU64, kCommandJoints + offsetof(JointCommand, enable), kJc,
               sizeof(JointCommand::enable), "1: motor drive enabled"),
    jointField("cmd.motor_torque", "N m", T::kF64,
               kCommandJoints + offsetof(JointCommand, motor_torque_nm), kJc, sizeof(double),
               "torque command, motor axis"),
    jointField("cmd.a.mode", "-", T::kU64, kBundleA + offsetof(BundleCommand, mode), kJc,
               sizeof(BundleCommand::mode), "bundle a: 0 valves, 1 pressure set-point"),
    jointField("cmd.a.inlet", "1", T::kF64, kBundleA + offsetof(BundleCommand, inlet_opening), kJc,
               sizeof(double), "bundle a: inlet valve opening 0..1"),
    jointField("cmd.a.exhaust", "1", T::kF64, kBundleA + offsetof(BundleCommand, exhaust_opening),
               kJc, sizeof(double), "bundle a: exhaust valve opening 0..1"),
    jointField("cmd.a.pressure_setpoint", "kPa", T::kF64,
               kBundleA + offsetof(BundleCommand, pressure_setpoint_kpa), kJc, sizeof(double),
               "bundle a: pressure set-point, gauge"),
    jointField("cmd.b.mode", "-", T::kU64, kBundleB + offsetof(BundleCommand, mode), kJc,
               sizeof(BundleCommand::mode), "bundle b: 0 valves, 1 pressure set-point"),
    jointField("cmd.b.inlet", "1", T::kF64, kBundleB + offsetof(BundleCommand, inlet_opening), kJc,
               sizeof(double), "bundle b: inlet valve opening 0..1"),
    jointField("cmd.b.exhaust", "1", T::kF64, kBundleB + offsetof(BundleCommand, exhaust_opening),
               kJc, sizeof(double), "bundle b: exhaust valve opening 0..1"),
    jointField("cmd.b.pressure_setpoint", "kPa", T::kF64,
               kBundleB + offsetof(BundleCommand, pressure_setpoint_kpa), kJc, sizeof(double),
               "bundle b: pressure set-point, gauge"),
    jointField("target_q", "rad", T::kF64,
               kOutputJoints + offsetof(JointControllerOutputs, target_q_rad), kJo, sizeof(double),
               "reference angle the controller tracks"),
    jointField("Qr", "N m", T::kF64, kOutputJoints + offsetof(JointControllerOutputs, qr_nm), kJo,
               sizeof(double), "Qr (9), resistance torque the controller models"),
    jointField("Qp", "N m", T::kF64, kOutputJoints + offsetof(JointControllerOutputs, qp_nm), kJo,
               sizeof(double), "Qp (3) on the measured pressures"),
    jointField("Qe", "N m", T::kF64, kOutputJoints + offsetof(JointControllerOutputs, qe_nm), kJo,
               sizeof(double), "Qe (5)/(15), torque asked of the electric drive at the joint"),
    jointField("Qm", "N m", T::kF64, kOutputJoints + offsetof(JointControllerOutputs, qm_nm), kJo,
               sizeof(double), "Qm (16), the same at the motor axis"),
    jointField("Qh_estimate", "N m", T::kF64,
               kOutputJoints + offsetof(JointControllerOutputs, qh_estimate_nm), kJo,
               sizeof(double), "the controller's estimate of the patient's torque Qh (14)"),
    jointField("phase", "-", T::kU64, kOutputJoints + offsetof(JointControllerOutputs, phase), kJo,
               sizeof(JointControllerOutputs::phase), "the controller's phase; 0 when idle"),
    jointField("Qd", "N m", T::kF64, kOutputJoints + offsetof(JointControllerOutputs, qd_nm), kJo,
               sizeof(double), "Qd (4), the impedance torque toward the target"),
    // Added in #16, after the others so that older sessions keep their column order.
    jointField("motor_position", "rad", T::kF64,
               kSensorJoints + offsetof(JointSensors, motor_position_rad), kJs, sizeof(double),
               "the drive's position actual value (0x6064) at the motor axis, from power-up"),
    jointField("motor_position_valid", "-", T::kU64,
               kSensorJoints + offsetof(JointSensors, motor_position_valid), kJs,
               sizeof(JointSensors::motor_position_valid), "1: the device reports motor_position"),
    sampleField("estop_contact", "-", T::kU64,
                kSensors + offsetof(SensorFrame, emergency_stop_contact),
                sizeof(SensorFrame::emergency_stop_contact),
                "1: the hardware e-stop contact was pressed or open"),
};

void checkJointNames(std::span<const std::string> joint_names) {
  if (joint_names.size() > kMaxJoints) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a session records at most " + std::to_string(kMaxJoints) + " joints, not " +
                         std::to_string(joint_names.size()));
  }
  for (std::size_t i = 0; i < joint_names.size(); ++i) {
    const std::string& n = joint_names[i];
    if (n.empty() || n.find_first_of(".,\"\n") != std::string::npos) {
      throw StoreError(StoreErrorKind::kInvalidArgument,
                       "joint name '" + n + "' must be non-empty, without . , \" or newline");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (joint_names[j] == n)
        throw StoreError(StoreErrorKind::kInvalidArgument, "joint name '" + n + "' appears twice");
    }
  }
}

std::string fullName(const ChannelDef& def, std::span<const std::string> joint_names,
                     std::size_t joint) {
  return def.per_joint ? joint_names[joint] + "." + std::string(def.name) : std::string(def.name);
}

}  // namespace

std::string_view dtypeName(ChannelType type) noexcept {
  switch (type) {
    case ChannelType::kF64:
      return "f8";
    case ChannelType::kI64:
      return "i8";
    case ChannelType::kU64:
      return "u8";
  }
  return "u8";
}

bool parseDtype(std::string_view text, ChannelType& out) noexcept {
  if (text == "f8")
    out = ChannelType::kF64;
  else if (text == "i8")
    out = ChannelType::kI64;
  else if (text == "u8")
    out = ChannelType::kU64;
  else
    return false;
  return true;
}

std::span<const ChannelDef> channelDefinitions() noexcept { return kChannels; }

std::vector<SessionChannel> makeSessionChannels(std::span<const std::string> joint_names) {
  checkJointNames(joint_names);
  std::vector<SessionChannel> out;
  auto add = [&](const ChannelDef& def, std::size_t joint) {
    SessionChannel c;
    c.index = static_cast<int>(out.size());
    c.name = fullName(def, joint_names, joint);
    c.unit = def.unit;
    c.type = def.type;
    c.description = def.description;
    c.known = true;
    c.field = {static_cast<std::uint32_t>(def.offset + joint * def.stride), def.size, def.type};
    out.push_back(std::move(c));
  };
  for (const ChannelDef& def : kChannels) {
    if (!def.per_joint) add(def, 0);
  }
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    for (const ChannelDef& def : kChannels) {
      if (def.per_joint) add(def, j);
    }
  }
  return out;
}

void bindKnownChannels(std::vector<SessionChannel>& channels,
                       std::span<const std::string> joint_names) {
  for (SessionChannel& c : channels) {
    c.known = false;
    for (const ChannelDef& def : kChannels) {
      const std::size_t joints = def.per_joint ? std::min(joint_names.size(), kMaxJoints) : 1;
      for (std::size_t j = 0; j < joints; ++j) {
        if (c.name == fullName(def, joint_names, j) && c.type == def.type) {
          c.known = true;
          c.field = {static_cast<std::uint32_t>(def.offset + j * def.stride), def.size, def.type};
        }
      }
    }
  }
}

}  // namespace hybridarm::core
