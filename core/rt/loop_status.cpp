#include "core/rt/loop_status.h"

#include <cstring>

namespace hybridarm::core {

namespace {

void clearGrant(LoopStatusBoard::Grant& grant) noexcept {
  grant.requested.store(false, std::memory_order_relaxed);
  grant.granted.store(false, std::memory_order_relaxed);
  grant.error_number.store(0, std::memory_order_relaxed);
  grant.what.store("", std::memory_order_relaxed);
}

GrantReport reportOf(const LoopStatusBoard::Grant& grant) {
  GrantReport report;
  report.requested = grant.requested.load(std::memory_order_acquire);
  report.granted = grant.granted.load(std::memory_order_acquire);
  report.error_number = grant.error_number.load(std::memory_order_acquire);
  const std::string what = grant.what.load(std::memory_order_acquire);
  if (!report.requested) {
    report.message = what + " not requested";
  } else if (report.granted) {
    report.message = what + " granted";
  } else {
    // strerrordesc_np/strerrorname_np return static strings: thread-safe, unlike strerror().
    const char* desc = strerrordesc_np(report.error_number);
    const char* name = strerrorname_np(report.error_number);
    report.message = what + " refused: " + (desc != nullptr ? desc : "unknown error") + " (" +
                     (name != nullptr ? name : std::to_string(report.error_number)) + ")";
  }
  return report;
}

}  // namespace

void LoopStatusBoard::resetForSession() noexcept {
  clearGrant(rt_priority);
  clearGrant(memory_lock);
  clearGrant(affinity);
  finished.store(false, std::memory_order_relaxed);
  cycles.store(0, std::memory_order_relaxed);
  overruns.store(0, std::memory_order_relaxed);
  missed_deadlines.store(0, std::memory_order_relaxed);
  wake_latency.reset();
  compute.reset();
}

LoopStatus LoopStatusBoard::snapshot() const {
  LoopStatus s;
  s.running = running.load(std::memory_order_acquire);
  s.finished = finished.load(std::memory_order_acquire);
  s.clock = clock.load(std::memory_order_relaxed);
  s.rt_priority = rt_priority_value.load(std::memory_order_relaxed);
  s.rt_priority_report = reportOf(rt_priority);
  s.memory_lock_report = reportOf(memory_lock);
  s.affinity_report = reportOf(affinity);
  s.rt_priority_granted = s.rt_priority_report.granted;
  s.memory_locked = s.memory_lock_report.granted;
  s.cycles = cycles.load(std::memory_order_relaxed);
  s.overruns = overruns.load(std::memory_order_relaxed);
  s.missed_deadlines = missed_deadlines.load(std::memory_order_relaxed);
  s.wake_latency = wake_latency.summary();
  s.compute = compute.summary();
  return s;
}

}  // namespace hybridarm::core
