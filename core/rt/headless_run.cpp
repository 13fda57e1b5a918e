#include "core/rt/headless_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hybridarm::core {

namespace {

// A quarter of the ring between drains: far from full even if the caller thread is descheduled
// for a while on a loaded machine.
constexpr std::chrono::milliseconds kDrainInterval{20};

bool cancelled(const HeadlessRunHooks& options) {
  return options.cancel != nullptr && options.cancel->load(std::memory_order_acquire);
}

void drain(SpscRing<TelemetrySample>& ring, std::span<TelemetrySample> buffer,
           TelemetryFigures& figures, const HeadlessRunHooks& options) {
  for (std::size_t n = ring.popBatch(buffer); n > 0; n = ring.popBatch(buffer)) {
    for (std::size_t i = 0; i < n; ++i) {
      figures.add(buffer[i]);
      if (options.on_sample) options.on_sample(buffer[i]);
    }
  }
}

}  // namespace

void TelemetryFigures::add(const TelemetrySample& sample) noexcept {
  const std::size_t joints_in_sample = std::min(sample.sensors.joint_count, kMaxJoints);
  joint_count = std::max(joint_count, joints_in_sample);
  for (std::size_t j = 0; j < joints_in_sample; ++j) {
    JointRunFigures& f = joints[j];
    const JointSensors& sensed = sample.sensors.joints[j];
    const double q = sensed.q_rad;
    f.q_min_rad = f.angle_seen ? std::min(f.q_min_rad, q) : q;
    f.q_max_rad = f.angle_seen ? std::max(f.q_max_rad, q) : q;
    f.angle_seen = true;
    f.peak_abs_motor_torque_command_nm = std::max(
        f.peak_abs_motor_torque_command_nm, std::abs(sample.command.joints[j].motor_torque_nm));
    f.peak_abs_motor_torque_actual_nm =
        std::max(f.peak_abs_motor_torque_actual_nm, std::abs(sensed.motor_torque_actual_nm));
    if (sample.sensors.truth_valid) {
      f.truth_seen = true;
      f.peak_abs_qh_truth_nm =
          std::max(f.peak_abs_qh_truth_nm, std::abs(sample.sensors.truth[j].interaction_torque_nm));
    }
  }
  ++samples;
  if (sample.emergency_stop) ++emergency_stop_cycles;
  if (sample.read_status != ExchangeStatus::kOk) ++read_not_ok;
  if (sample.write_status != ExchangeStatus::kOk) ++write_not_ok;
}

HeadlessRunSummary runHeadless(Plant& plant, CycleHandler& handler,
                               const HeadlessRunOptions& options) {
  if (!std::isfinite(options.duration_s) || options.duration_s < 0.0) {
    throw std::invalid_argument("runHeadless: duration_s must be finite and >= 0");
  }
  ControlLoopOptions loop_options = options.loop;
  loop_options.clock = options.realtime ? ClockMode::kRealtime : ClockMode::kSimulated;
  loop_options.max_cycles =
      static_cast<std::uint64_t>(std::llround(options.duration_s * loop_options.rate_hz));
  if (loop_options.max_cycles == 0) {
    HeadlessRunSummary summary;
    summary.realtime = options.realtime;
    return summary;
  }
  ControlLoop loop(plant, handler, loop_options);
  return runLoopHeadless(loop, options);
}

HeadlessRunSummary runLoopHeadless(ControlLoop& loop, const HeadlessRunHooks& options) {
  const std::uint64_t total = loop.options().max_cycles;
  if (total == 0) throw std::invalid_argument("runLoopHeadless: the loop's max_cycles is 0");
  HeadlessRunSummary summary;
  summary.realtime = loop.options().clock == ClockMode::kRealtime;
  SpscRing<TelemetrySample>& ring = loop.telemetry(TelemetryChannel::kUi);
  std::vector<TelemetrySample> buffer(std::min<std::size_t>(ring.capacity(), 256));

  if (options.before_start) options.before_start(loop);
  if (summary.realtime) {
    loop.start();
    while (loop.running() && !cancelled(options)) {
      drain(ring, buffer, summary.telemetry, options);
      std::this_thread::sleep_for(kDrainInterval);
    }
  } else {
    const std::uint64_t chunk = ring.capacity() / 2;
    SpscRing<TelemetrySample>& recorder = loop.telemetry(TelemetryChannel::kRecorder);
    for (std::uint64_t done = loop.cycles(); done < total && !cancelled(options);) {
      const std::uint64_t n = std::min(chunk, total - done);
      while (options.wait_for_recorder && recorder.sizeApprox() + n > recorder.capacity() &&
             !cancelled(options)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (options.between_chunks) options.between_chunks();
      loop.runCycles(n);
      done += n;
      drain(ring, buffer, summary.telemetry, options);
    }
    // The session's end, cancelled or not: the stop ramp (#16), in chunks the rings can hold.
    for (bool over = false; !over;) {
      while (options.wait_for_recorder && recorder.sizeApprox() + chunk > recorder.capacity() &&
             !cancelled(options)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      over = loop.windDown(chunk);
      drain(ring, buffer, summary.telemetry, options);
    }
  }
  summary.cancelled = cancelled(options) && loop.cycles() < total;
  loop.stop();
  drain(ring, buffer, summary.telemetry, options);
  if (options.after_stop) options.after_stop(loop);
  summary.loop = loop.status();
  summary.loop_time_s =
      static_cast<double>(summary.loop.cycles) * static_cast<double>(loop.periodNs()) * 1e-9;
  return summary;
}

}  // namespace hybridarm::core
