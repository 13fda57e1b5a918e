#pragma once
/// A trivially simple, deterministic plant for the loop's unit tests and benchmarks: each joint's
/// angle integrates the commanded motor torque (q += 0.01 rad per N m per exchange when the drive
/// is enabled), the plant clock advances one period per write(), and it counts exchanges and
/// checks that they alternate read, write. Not a model of the exoskeleton (that is device/sim).
/// Thread: the loop's thread; the counters may be read from any thread. Real-time safe, no throw.

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <thread>

#include "core/plant/plant.h"

namespace hybridarm::core::test {

class LoopTestPlant final : public Plant {
 public:
  static constexpr double kRadPerNmPerExchange = 0.01;

  explicit LoopTestPlant(std::size_t joint_count = 1, double period_s = 1e-3, bool truth = false)
      : joint_count_(joint_count),
        period_s_(period_s),
        period_ns_(std::llround(period_s * 1e9)),
        truth_(truth) {}

  [[nodiscard]] std::string_view name() const noexcept override { return "loop-test"; }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return joint_count_; }
  [[nodiscard]] double periodSeconds() const noexcept override { return period_s_; }

  ExchangeStatus read(SensorFrame& out) noexcept override {
    const std::uint64_t reads = reads_.load(std::memory_order_relaxed) + 1;
    reads_.store(reads, std::memory_order_relaxed);
    if (reads != writes_.load(std::memory_order_relaxed) + 1) bumpViolations();
    out.timestamp_ns =
        static_cast<std::int64_t>(writes_.load(std::memory_order_relaxed)) * period_ns_;
    out.sequence = reads - 1;
    out.joint_count = joint_count_;
    out.truth_valid = truth_;
    for (std::size_t j = 0; j < joint_count_; ++j) {
      const JointCommand& cmd = last_.joints[j];
      out.joints[j].q_rad = q_rad_[j];
      out.joints[j].pa_kpa = 10.0;
      out.joints[j].motor_torque_actual_nm = cmd.enable ? cmd.motor_torque_nm : 0.0;
      out.joints[j].drive_state = cmd.enable ? DriveState::kEnabled : DriveState::kDisabled;
      // A made-up interaction torque the summary tests can predict: -2 x the angle.
      out.truth[j].q_rad = q_rad_[j];
      out.truth[j].interaction_torque_nm = truth_ ? -2.0 * q_rad_[j] : 0.0;
    }
    return read_status_;
  }

  ExchangeStatus write(const CommandFrame& in) noexcept override {
    const std::uint64_t writes = writes_.load(std::memory_order_relaxed) + 1;
    writes_.store(writes, std::memory_order_relaxed);
    if (writes != reads_.load(std::memory_order_relaxed)) bumpViolations();
    last_ = in;
    for (std::size_t j = 0; j < joint_count_; ++j) {
      if (in.joints[j].enable) q_rad_[j] += kRadPerNmPerExchange * in.joints[j].motor_torque_nm;
    }
    return ExchangeStatus::kOk;
  }

  [[nodiscard]] std::uint64_t reads() const noexcept {
    return reads_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t writes() const noexcept {
    return writes_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t orderViolations() const noexcept {
    return order_violations_.load(std::memory_order_relaxed);
  }
  /// Only while the loop is stopped.
  [[nodiscard]] const CommandFrame& lastCommand() const noexcept { return last_; }
  [[nodiscard]] double angleRad(std::size_t joint) const noexcept { return q_rad_[joint]; }
  void setReadStatus(ExchangeStatus status) noexcept { read_status_ = status; }

 private:
  void bumpViolations() noexcept {
    order_violations_.store(order_violations_.load(std::memory_order_relaxed) + 1,
                            std::memory_order_relaxed);
  }

  std::size_t joint_count_;
  double period_s_;
  std::int64_t period_ns_;
  bool truth_;
  ExchangeStatus read_status_ = ExchangeStatus::kOk;
  std::atomic<std::uint64_t> reads_{0};
  std::atomic<std::uint64_t> writes_{0};
  std::atomic<std::uint64_t> order_violations_{0};
  CommandFrame last_{};
  std::array<double, kMaxJoints> q_rad_{};
};

/// Polls `done` until it holds or `timeout` passes; true if it held. The bounded wait the tests
/// use instead of fixed sleeps.
template <typename Predicate, typename Duration>
bool waitUntil(Predicate done, Duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

}  // namespace hybridarm::core::test
