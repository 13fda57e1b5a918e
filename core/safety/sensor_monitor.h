#pragma once
/// Sensor plausibility of the supervised joint, checked on every frame: non-finite values or the
/// joint missing, readings outside what the sensors and the mechanics allow, changes between two
/// frames faster than physics allows, a frozen frame (angle and both pressures bit-identical for
/// N frames while the motor is commanded), a frozen pressure channel (one bundle's reading
/// bit-identical for N frames while its valves or its set-point demand a change of pressure, #16)
/// and a stale one (the sequence not advancing on successful reads). Feeds the supervisor's own
/// velocity estimate with the plausible angles. Units rad, rad/s, kPa gauge. Real-time safe:
/// assess() is noexcept and allocation-free; one owner thread. The constructor throws
/// std::invalid_argument (from JointVelocityEstimator).

#include <cstddef>
#include <cstdint>

#include "core/model/joint_geometry.h"
#include "core/rt/cycle_handler.h"
#include "core/safety/fault_code.h"
#include "core/safety/joint_velocity_estimator.h"
#include "core/safety/safety_limits.h"

namespace hybridarm::core {

/// Which reading a sensor condition concerns (SupervisorStatus::fault_detail).
enum class SensorChannel : std::uint32_t {
  kNone,
  kAngle,
  kPressureA,
  kPressureB,
  kDrive,         ///< the drive's torque or velocity actual value, or its state
  kJointMissing,  ///< the frame has no entry for the supervised joint
  kSequence,
};

/// The outcome of one frame. The readings are the last plausible ones.
struct SensorAssessment {
  std::uint32_t conditions = 0;                  ///< faultBit()s of the sensor faults
  SensorChannel channel = SensorChannel::kNone;  ///< of the highest-priority condition
  bool fresh = false;      ///< a frame with a new sequence was checked this cycle
  bool plausible = false;  ///< the latest frame passed every check
  double q_rad = 0.0;
  double qd_rad_s = 0.0;  ///< the supervisor's estimate
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
};

/// A bundle command demands a change of pressure when its inlet is open by this much more than
/// its exhaust (or the other way round), or its set-point differs from the reading by this much:
/// a live sensor then reads a changing pressure within N frames (docs/safety.md).
inline constexpr double kFrozenValveOpening = 0.2;
inline constexpr double kFrozenPressureDemandKpa = 30.0;

/// Whether `b` demands that a bundle reading `p_kpa`, rated `max_kpa`, change its pressure: the
/// inlet open while below max - kFrozenPressureDemandKpa, the exhaust open while above
/// kFrozenPressureDemandKpa, or a set-point kFrozenPressureDemandKpa away.
[[nodiscard]] bool demandsPressureChange(const BundleCommand& b, double p_kpa,
                                         double max_kpa) noexcept;

class SensorMonitor {
 public:
  SensorMonitor(const PlausibilityLimits& limits, const PressureLimits& pressure,
                const JointGeometry& geometry, double velocity_cutoff_hz, double period_s,
                std::size_t joint_index);

  /// Checks this cycle's frame. `motor_commanded`: the torque sent last cycle was enabled and at
  /// least plausibility.frozen_torque_nm; `sent`: the joint's command as it went out last cycle.
  /// A kMissed or kFault read brings no new frame.
  const SensorAssessment& assess(const CycleInput& in, bool motor_commanded,
                                 const JointCommand& sent) noexcept;

  /// Plausible frames in a row, up to the last assess().
  [[nodiscard]] std::uint32_t plausibleFrames() const noexcept { return plausible_frames_; }
  [[nodiscard]] std::uint64_t staleFrames() const noexcept { return stale_total_; }
  [[nodiscard]] const SensorAssessment& last() const noexcept { return a_; }

 private:
  void flag(FaultCode code, SensorChannel channel) noexcept;
  [[nodiscard]] bool checkFinite(const JointSensors& s) noexcept;
  void checkRange(const JointSensors& s) noexcept;
  void checkJumps(const JointSensors& s, std::uint64_t periods) noexcept;
  void checkFrozen(const JointSensors& s, bool motor_commanded) noexcept;
  void checkPressuresFrozen(const JointSensors& s, const JointCommand& sent) noexcept;
  void flagStickyFrozen() noexcept;

  /// One pressure channel's run of bit-identical readings and the frames in it that demanded a
  /// change (#16).
  struct PressureFreeze {
    std::uint32_t demanded = 0;
    bool frozen = false;  // sticky until the reading changes
  };
  void watchPressure(double p_kpa, double previous_kpa, const BundleCommand& b, double max_kpa,
                     PressureFreeze& f) noexcept;

  PlausibilityLimits limits_;
  double max_a_kpa_;
  double max_b_kpa_;
  double q_min_rad_;
  double q_max_rad_;
  double period_s_;
  std::size_t joint_;
  JointVelocityEstimator velocity_;
  SensorAssessment a_;
  // The previous finite frame.
  bool has_previous_ = false;
  std::uint64_t previous_sequence_ = 0;
  double previous_q_rad_ = 0.0;
  double previous_pa_kpa_ = 0.0;
  double previous_pb_kpa_ = 0.0;
  std::uint32_t stale_run_ = 0;
  std::uint64_t stale_total_ = 0;
  std::uint32_t frozen_run_ = 0;
  bool frozen_ = false;  // sticky until a reading changes
  PressureFreeze freeze_a_;
  PressureFreeze freeze_b_;
  std::uint32_t plausible_frames_ = 0;
};

}  // namespace hybridarm::core
