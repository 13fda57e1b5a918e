#pragma once
// Synthetic cycles for the supervisor's unit tests: a sensor frame that a test edits, a CycleInput
// that advances like the loop's (contiguous cycle, loop time on the 1 ms grid, sequence + 1), and a
// controller command. Pressure readings dither by one sensor LSB each cycle as a live sensor's
// noise does, so the frozen-sensor rule stays quiet unless a test freezes them.
#include <cstdint>

#include "core/plant/plant.h"
#include "core/profile/device_profile.h"
#include "core/rt/cycle_handler.h"
#include "core/safety/safety_limits.h"
#include "core/safety/safety_supervisor.h"

namespace hybridarm::core::testing {

inline constexpr double kPeriodS = 1.0e-3;
inline constexpr std::int64_t kPeriodNs = 1'000'000;
inline constexpr double kDitherKpa = 0.25;

inline JointProfile j2() { return defaultProfile().joints.at(0); }

/// The passive command the loop pre-fills: drive disabled, valves closed.
inline CommandFrame passiveFrame() {
  CommandFrame f;
  f.joint_count = 1;
  return f;
}

inline CommandFrame motorFrame(double torque_nm) {
  CommandFrame f = passiveFrame();
  f.joints[0].enable = true;
  f.joints[0].motor_torque_nm = torque_nm;
  return f;
}

class SyntheticBench {
 public:
  explicit SyntheticBench(const SafetyLimits& limits)
      : joint_(j2()), supervisor(joint_, limits, kPeriodS) {
    frame.joint_count = 1;
    auto& s = frame.joints[0];
    s.q_rad = 0.5 * (joint_.params.geometry.range_min_rad + joint_.params.geometry.range_max_rad);
    s.pa_kpa = 50.0;
    s.pb_kpa = 200.0;
  }
  SyntheticBench() : SyntheticBench(defaultSafetyLimits(j2())) {}

  /// One cycle: the frame as edited (sequence advanced unless `advance` is false), the controller's
  /// command through apply(). Returns the command that leaves.
  CommandFrame step(const CommandFrame& controller = passiveFrame()) {
    if (advance_sequence) ++frame.sequence;
    if (dither) {
      const double d = (cycle_ % 2 == 0) ? kDitherKpa : -kDitherKpa;
      frame.joints[0].pa_kpa += d;
      frame.joints[0].pb_kpa -= d;
    }
    if (cycle_ > 0) time_ns_ += kPeriodNs * (1 + skip_next);
    skip_next = 0;
    CycleInput in;
    in.cycle = cycle_++;
    in.loop_time_ns = time_ns_;
    in.period_s = kPeriodS;
    in.emergency_stop = emergency_stop;
    in.read_status = read_status;
    in.last_write_status = write_status;
    in.sensors = &frame;
    CommandFrame out = controller;
    supervisor.apply(in, out);
    return out;
  }

  void run(int n, const CommandFrame& controller = passiveFrame()) {
    for (int i = 0; i < n; ++i) (void)step(controller);
  }

  /// Settles the sensors, arms and starts; leaves the supervisor in Running.
  void armAndStart() {
    run(20);
    supervisor.request(SupervisorRequest::kArm);
    (void)step();
    supervisor.request(SupervisorRequest::kStart);
    (void)step();
  }

  /// Moves the joint at a constant velocity for n cycles (the estimate settles in ~5 filter
  /// time constants), commanding `controller` throughout.
  void moveAt(double qd_rad_s, int n, const CommandFrame& controller = passiveFrame()) {
    for (int i = 0; i < n; ++i) {
      frame.joints[0].q_rad += qd_rad_s * kPeriodS;
      (void)step(controller);
    }
  }

  [[nodiscard]] const SupervisorStatus& status() const { return supervisor.status(); }
  [[nodiscard]] SupervisorState state() const { return supervisor.state(); }
  [[nodiscard]] std::uint64_t cycle() const { return cycle_; }

  /// True if this cycle's events include one of `kind`.
  [[nodiscard]] bool sawEvent(SupervisorEventKind kind) const {
    for (std::uint32_t i = 0; i < status().events_this_cycle; ++i) {
      if (status().events[i].kind == kind) return true;
    }
    return false;
  }
  [[nodiscard]] const SupervisorEvent* findEvent(SupervisorEventKind kind) const {
    for (std::uint32_t i = 0; i < status().events_this_cycle; ++i) {
      if (status().events[i].kind == kind) return &status().events[i];
    }
    return nullptr;
  }

 private:
  JointProfile joint_;

 public:
  SafetySupervisor supervisor;
  SensorFrame frame;
  bool emergency_stop = false;
  bool dither = true;
  bool advance_sequence = true;
  ExchangeStatus read_status = ExchangeStatus::kOk;
  ExchangeStatus write_status = ExchangeStatus::kOk;
  std::int64_t skip_next = 0;  ///< deadlines skipped before the next step()

 private:
  std::uint64_t cycle_ = 0;
  std::int64_t time_ns_ = 0;
};

}  // namespace hybridarm::core::testing
