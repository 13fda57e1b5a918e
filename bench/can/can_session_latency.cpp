// A session at 1 kHz on the wall clock over the socketpair with the emulated nodes serviced on the
// simulation clock inside write() (#7): the real control loop (SCHED_FIFO when granted) drives a
// robot-in-charge session through CanPlant. Reports missed/late exchanges (the target: zero), the
// loop's wake latency and compute time (which includes both socket round trips and the physics),
// and the exchange time (write + read) percentiles.
//   can_session_latency [--duration S]      (default 60)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/rt/headless_run.h"
#include "core/rt/latency_stats.h"
#include "core/session/device_safety_rules.h"
#include "core/session/event_pump.h"
#include "core/session/therapy_session.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace {

using namespace hybridarm;

/// Times write() + read() of the plant it wraps on CLOCK_MONOTONIC.
class TimedPlant final : public core::Plant {
 public:
  explicit TimedPlant(core::Plant& p) : p_(p) {}
  [[nodiscard]] std::string_view name() const noexcept override { return p_.name(); }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return p_.jointCount(); }
  [[nodiscard]] double periodSeconds() const noexcept override { return p_.periodSeconds(); }
  core::ExchangeStatus read(core::SensorFrame& out) noexcept override {
    const auto t0 = now();
    const auto s = p_.read(out);
    exchange.record(write_ns_ + (now() - t0));
    return s;
  }
  core::ExchangeStatus write(const core::CommandFrame& in) noexcept override {
    const auto t0 = now();
    const auto s = p_.write(in);
    write_ns_ = now() - t0;
    return s;
  }
  core::LatencyStats exchange;

 private:
  static std::int64_t now() noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  core::Plant& p_;
  std::int64_t write_ns_ = 0;
};

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

void print(const char* what, const core::LatencySummary& s) {
  std::printf("%-34s n %llu  min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  mean %.1f us\n",
              what, static_cast<unsigned long long>(s.count), us(s.min_ns), us(s.p50_ns),
              us(s.p99_ns), us(s.p999_ns), us(s.max_ns), s.mean_ns * 1e-3);
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 60.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) duration = std::atof(argv[++i]);
  }
  const core::DeviceProfile profile = core::defaultProfile();
  app::RunRequest r;
  r.mode = app::RunMode::kRobot;
  r.duration_s = duration;
  r.qm_rad = core::degToRad(30.0);
  r.omega_max_rad_s = 3.0;
  r.sweep_duration_s = duration > 2 ? duration - 2 : duration;
  r.realtime = true;
  r.plant = app::PlantKind::kEmulatedCan;
  const core::SessionRequest sr =
      app::sessionRequestFor(r, profile, std::string(core::defaultProfileText()), "built-in");
  auto can = device::can::makeEmulatedCanPlant(profile, app::makeSimulation(sr));
  const auto handler =
      core::makeTherapyHandler(sr, core::sessionSafetyLimits(profile, sr.device, sr.safety), 0);
  TimedPlant plant(*can);
  core::HeadlessRunOptions o;
  o.duration_s = duration;
  o.realtime = true;
  o.loop.rate_hz = 1000.0;
  std::uint64_t not_ok = 0;
  o.on_sample = [&](const core::TelemetrySample& s) {
    if (s.read_status != core::ExchangeStatus::kOk || s.write_status != core::ExchangeStatus::kOk)
      ++not_ok;
  };
  core::SessionEventPump pump(&handler->events(), &handler->blackBox(), nullptr,
                              profile.control_period_s);
  pump.start();
  const auto sum = core::runHeadless(plant, *handler, o);
  pump.stop();
  const core::SessionEventSummary ev = pump.summary();
  const std::string final_state(core::stateName(handler->supervisor().state()));
  const auto c = can->master().counters();
  std::printf("%.0f s at 1 kHz over the socketpair, emulated nodes on the simulation clock\n",
              duration);
  std::printf(
      "cycles %llu, overruns %llu, missed deadlines %llu; SYNCs %llu; reads ok %llu, late %llu, "
      "missed %llu, "
      "fault %llu; samples not ok %llu; supervisor %s%s%s\n",
      static_cast<unsigned long long>(sum.loop.cycles),
      static_cast<unsigned long long>(sum.loop.overruns),
      static_cast<unsigned long long>(sum.loop.missed_deadlines),
      static_cast<unsigned long long>(c.syncs), static_cast<unsigned long long>(c.reads_ok),
      static_cast<unsigned long long>(c.reads_late),
      static_cast<unsigned long long>(c.reads_missed),
      static_cast<unsigned long long>(c.reads_fault), static_cast<unsigned long long>(not_ok),
      final_state.c_str(), ev.first_fault.empty() ? "" : ", ", ev.first_fault.c_str());
  print("wake latency", sum.loop.wake_latency);
  print("cycle compute (incl. exchange)", sum.loop.compute);
  print("exchange write + read", plant.exchange.summary());
  return c.reads_missed + c.reads_late + c.reads_fault == 0 ? 0 : 1;
}
