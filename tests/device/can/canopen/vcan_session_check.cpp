// Guest program of device_can_vcan_test (#7): the complete CAN path over the real Linux CAN stack.
// Opens two SocketCanChannels on vcan0 through SocketCanChannel::open(): one for the master
// (CanPlant on the wall clock), one for the emulated drive and pneumatic node, serviced on a second
// thread. Runs the start-up, then a 2 s closed-loop session (robot in charge, the passive arm,
// qm = 10 deg at up to 3 rad/s) with the real control loop, and checks the start-up report, the
// exchanges and the tracking. candump captures the bus meanwhile (the harness), and the host
// decodes that capture with resources/can/hybridarm.dbc. Then (#16) the master falls silent with
// the drive enabled and the valves open: both nodes must reach their safe state by their own
// deadlines. A plain main, not gtest. Exit status: 0 all checks passed, 1 a check failed, 2 cannot
// start.

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/rt/headless_run.h"
#include "core/safety/safety_limits.h"
#include "core/session/device_safety_rules.h"
#include "core/session/event_pump.h"
#include "core/session/therapy_session.h"
#include "device/can/canopen/can_plant.h"
#include "device/can/emulation/emulated_exoskeleton.h"
#include "device/can/transport/socketcan_channel.h"

namespace {

using namespace hybridarm;
using device::can::SocketCanChannel;

int g_failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++g_failures;
}

/// One phase of the master's traffic at 1 kHz on the wall clock: `cycles` exchanges of `cmd`.
/// Returns the drive state the last one read.
core::DriveState exchange(device::can::CanPlant& plant, const core::CommandFrame& cmd, int cycles) {
  core::SensorFrame f;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < cycles; ++i) {
    (void)plant.write(cmd);
    (void)plant.read(f);
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  return f.joints[0].drive_state;
}

/// #16: the master drives (drive enabled, valves open), then falls silent as a crashed PC would.
/// The node thread is stopped at the silence and the nodes are serviced here, so that their state
/// is read on their own thread. Both must reach their safe state within 10 ms of their own
/// deadlines: the pneumatic node's 3 ms, and the drive's RPDO1 deadline as widened above for the
/// VM (qemu without KVM stalls for tens of ms: the real device's 5 ms would trip while driving;
/// the 5 ms case is CanFaults.ASilencedMasterLeavesBothNodesInTheirSafeStateAndTheArmHeld).
/// `judge_timing` false (a machine that overran the session): the times are reported, and only
/// their order is checked (never before the deadline), as the session's own figures are.
void checkSilencedMaster(core::DeviceProfile profile, double period_s,
                         device::can::CanChannel& master_ch, device::can::BusClock& clock,
                         device::can::EmulatedExoskeleton& nodes, std::atomic<bool>& stop,
                         std::thread& node_thread, bool judge_timing) {
  const double drive_deadline_ms = profile.can->drive_rpdo_timeout_ms;
  device::can::CanPlant plant(profile, period_s, master_ch, clock, nullptr);
  (void)plant.start();
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  cmd.joints[0].bundle_a = {core::BundleCommandMode::kValves, 0.02, 0.0, 0.0};
  cmd.joints[0].bundle_b = {core::BundleCommandMode::kValves, 0.0, 0.02, 0.0};
  bool enabled = false;
  // A VM stall longer than the deadline trips the drive before the silence: reset, try again.
  for (int attempt = 0; attempt < 5 && !enabled; ++attempt) {
    cmd.joints[0].enable = false;
    (void)exchange(plant, cmd, 20);
    cmd.joints[0].enable = true;
    enabled = exchange(plant, cmd, 200) == core::DriveState::kEnabled;
  }
  check(enabled, "silenced master: the drive enabled before the silence");
  stop = true;  // the master sends nothing from here on
  node_thread.join();
  const auto silence = std::chrono::steady_clock::now();
  const auto safe = [&nodes] {
    return nodes.driveState() == device::can::Cia402State::kFault &&
           nodes.pneumaticWatchdog() == device::can::PneumaticWatchdog::kHolding;
  };
  while (!safe() && std::chrono::steady_clock::now() - silence < std::chrono::milliseconds(500))
    nodes.serviceWaiting(std::chrono::microseconds(200));
  const device::can::DeadlineEvents e = nodes.deadlineEvents();
  const double drive_ms = static_cast<double>(e.drive_fault_ns - e.drive_last_rpdo_ns) * 1e-6;
  const double valves_ms =
      static_cast<double>(e.valves_closed_ns - e.pneumatic_last_rpdo_ns) * 1e-6;
  std::printf(
      "     silenced master: drive off %.1f ms, valves closed %.1f ms after the last frame\n",
      drive_ms, valves_ms);
  check(nodes.driveState() == device::can::Cia402State::kFault && e.drive_fault_ns > 0,
        "silenced master: the drive's RPDO deadline cut the motor (0x8250)");
  check(nodes.pneumaticWatchdog() == device::can::PneumaticWatchdog::kHolding,
        "silenced master: the pneumatic node closed every valve, not venting yet");
  check(drive_ms >= drive_deadline_ms && valves_ms >= 3.0,
        "silenced master: neither node acted before its deadline");
  if (!judge_timing) {
    std::printf("note this machine overran the session: the times above are not judged\n");
    return;
  }
  check(drive_ms <= drive_deadline_ms + 10.0,
        "silenced master: the drive safe within 10 ms of its deadline");
  check(valves_ms <= 10.0, "silenced master: the valves closed within 10 ms of the last frame");
}

}  // namespace

int main(int argc, char** argv) {
  // Argument: the interface (default vcan0), or --socketpair to run the same session over a
  // socketpair on a machine without SocketCAN (the same code path above the socket).
  const std::string iface = argc > 1 ? argv[1] : "vcan0";
  core::DeviceProfile profile = core::defaultProfile();
  // The guest is a VM without real-time guarantees (it stalls for tens of ms now and then): the
  // drive's own RPDO deadline and the heartbeat timeouts are widened so that a stall is judged by
  // the supervisor's watchdog and cycle-timing rules, whose trips are reported as such below.
  profile.can->drive_rpdo_timeout_ms = 200;
  profile.can->drive.heartbeat_timeout_ms = 500;
  profile.can->pneumatic.heartbeat_timeout_ms = 500;
  std::optional<device::can::SocketCanPair> pair;
  device::can::SocketCanOpenResult master_open;
  device::can::SocketCanOpenResult nodes_open;
  device::can::CanChannel* master_ch = nullptr;
  device::can::CanChannel* nodes_ch = nullptr;
  if (iface == "--socketpair") {
    pair.emplace(SocketCanChannel::socketPair("master", "nodes"));
    master_ch = &pair->a;
    nodes_ch = &pair->b;
  } else {
    profile.can->interface_name = iface;
    master_open = SocketCanChannel::open(iface);
    nodes_open = SocketCanChannel::open(iface);
    if (!master_open || !nodes_open) {
      std::printf("FAIL cannot open %s: %s\n", iface.c_str(),
                  (master_open ? nodes_open.error : master_open.error).c_str());
      return 2;
    }
    master_ch = &*master_open.channel;
    nodes_ch = &*nodes_open.channel;
  }
  app::RunRequest request;
  request.mode = app::RunMode::kRobot;
  request.duration_s = 2.0;
  request.qm_rad = core::degToRad(10.0);
  request.omega_max_rad_s = 3.0;
  request.sweep_start_s = 0.3;
  request.sweep_duration_s = 1.5;
  request.sweep_fade_in_s = 0.3;
  request.realtime = true;
  // A session's own pieces (simulation, limits, handler, event pump), wired by hand onto vcan0.
  request.plant = app::PlantKind::kCan;
  const core::SessionRequest sr =
      app::sessionRequestFor(request, profile, std::string(core::defaultProfileText()), "built-in");
  const auto sim = app::makeSimulation(sr);
  device::can::SteadyBusClock clock;
  const auto config = device::can::makeCanBusConfig(profile, sim->periodSeconds());
  device::can::EmulatedExoskeleton nodes(config, *sim, *nodes_ch, clock);
  std::atomic<bool> stop{false};
  // The emulated nodes stand in for hardware that answers within microseconds: their thread asks
  // for SCHED_FIFO just below the control loop's 40, or a loaded machine's normal scheduler delays
  // their answers by milliseconds.
  std::atomic<int> node_sched_errno{0};
  std::thread node_thread([&] {
    sched_param sp{};
    sp.sched_priority = 39;
    node_sched_errno = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    while (!stop.load(std::memory_order_relaxed))
      nodes.serviceWaiting(std::chrono::microseconds(200));
  });
  int rc = 0;
  try {
    device::can::CanPlant plant(profile, sim->periodSeconds(), *master_ch, clock, nullptr);
    const auto report = plant.start();
    std::printf("     node thread: %s\n",
                node_sched_errno == 0 ? "SCHED_FIFO 39" : "SCHED_FIFO refused, normal priority");
    for (const auto& line : report) std::printf("     start-up: %s\n", line.c_str());
    const auto has = [&report](const std::string& s) {
      for (const auto& l : report) {
        if (l.find(s) != std::string::npos) return true;
      }
      return false;
    };
    check(has("drive (node 1): boot-up after reset node"),
          "drive boot-up seen after NMT reset node");
    check(has("pneumatic node (node 2): boot-up after reset node"), "pneumatic node boot-up seen");
    check(has("device name \"EPOS4 (emulated)\""), "segmented SDO upload of 0x1008");
    check(has("CST mode"), "drive in cyclic synchronous torque mode (0x6060 = 10)");
    check(has("first SYNC answered"), "the first SYNC answered by every TPDO");

    // The bus is real, so the real device's rule applies: every default limit.
    const core::SafetyLimits limits =
        core::sessionSafetyLimits(profile, core::DeviceKind::kCan, sr.safety);
    const auto handler = core::makeTherapyHandler(sr, limits, 0);
    core::SessionEventPump pump(&handler->events(), &handler->blackBox(), nullptr,
                                profile.control_period_s);
    core::ControlFiguresAccumulator acc(0, limits.range.soft_min_rad, limits.range.soft_max_rad);
    core::HeadlessRunOptions options;
    options.duration_s = request.duration_s;
    options.realtime = true;
    options.loop.rate_hz = 1.0 / plant.periodSeconds();
    std::uint64_t not_ok = 0;
    options.on_sample = [&](const core::TelemetrySample& s) {
      acc.add(s);
      if (s.read_status != core::ExchangeStatus::kOk) ++not_ok;
    };
    pump.start();
    const auto summary = core::runHeadless(plant, *handler, options);
    pump.stop();
    const core::SessionEventSummary events = pump.summary();
    const std::string final_state(core::stateName(handler->supervisor().state()));
    const auto f = acc.figures();
    const auto c = plant.counters();
    std::printf(
        "     cycles %llu, SYNCs %llu, reads ok %llu late %llu missed %llu fault %llu, late TPDOs "
        "%llu, "
        "overruns %llu, wake p99 %.1f us\n",
        static_cast<unsigned long long>(summary.loop.cycles),
        static_cast<unsigned long long>(c.syncs), static_cast<unsigned long long>(c.reads_ok),
        static_cast<unsigned long long>(c.reads_late),
        static_cast<unsigned long long>(c.reads_missed),
        static_cast<unsigned long long>(c.reads_fault),
        static_cast<unsigned long long>(c.late_tpdos),
        static_cast<unsigned long long>(summary.loop.overruns),
        static_cast<double>(summary.loop.wake_latency.p99_ns) * 1e-3);
    std::printf(
        "     tracking RMS %.3f deg, peak %.3f deg over %llu samples; peak Qm %.3f N m; supervisor "
        "%s; "
        "first fault: %s\n",
        core::radToDeg(f.rms_tracking_error_rad), core::radToDeg(f.peak_tracking_error_rad),
        static_cast<unsigned long long>(f.following_samples), f.peak_motor_torque_nm,
        final_state.c_str(), events.first_fault.empty() ? "none" : events.first_fault.c_str());
    check(summary.loop.cycles >= 1900, "about 2000 cycles ran");
    check(c.malformed_frames == 0 && c.unexpected_frames == 0,
          "no malformed or unexpected frames on the bus");
    // A machine that cannot keep 1 kHz (qemu without KVM emulates one CPU for both threads:
    // wake latency of milliseconds) is reported and judged on the protocol, not on its timing:
    // at least 200 complete exchanges (the same SYNC → TPDO round trip that works once works; how
    // many fit depends only on the emulation's speed: 803 of 2000 under ASan on a loaded 2-core
    // host, more without), no malformed frame, and a supervisor stop only for the timing rules
    // (cycle timing, watchdog), which is the supervisor doing its job.
    const bool slow_machine = summary.loop.overruns * 100 > summary.loop.cycles;
    if (slow_machine) {
      std::printf(
          "note this machine overran %llu of %llu cycles: judging the protocol, not the timing\n",
          static_cast<unsigned long long>(summary.loop.overruns),
          static_cast<unsigned long long>(summary.loop.cycles));
    }
    if (slow_machine) {
      check(c.reads_ok >= 200,
            "at least 200 complete exchanges (" + std::to_string(c.reads_ok) + ")");
    } else {
      check(c.reads_ok * 10 >= summary.loop.cycles * 9,
            "at least 90 % of the exchanges complete and in time");
    }
    const bool timing_fault = events.first_fault.rfind("cycle_timing", 0) == 0 ||
                              events.first_fault.rfind("device_watchdog", 0) == 0;
    if (events.faults != 0 && timing_fault && summary.loop.overruns > 0) {
      std::printf(
          "note the supervisor stopped the session after %llu overruns of this machine: %s\n",
          static_cast<unsigned long long>(summary.loop.overruns), events.first_fault.c_str());
    } else {
      check(events.faults == 0,
            "no supervisor fault (" +
                (events.first_fault.empty() ? std::string("none") : events.first_fault) + ")");
      check(f.following_samples > 1000, "the joint followed the trajectory for more than 1 s");
    }
    if (f.following_samples > 0) {
      check(core::radToDeg(f.rms_tracking_error_rad) < 1.0, "RMS tracking error below 1 deg");
    } else {
      std::printf("note no tracking figures: the session stopped before the motion began\n");
    }
    (void)not_ok;
    checkSilencedMaster(profile, sim->periodSeconds(), *master_ch, clock, nodes, stop, node_thread,
                        !slow_machine);
  } catch (const std::exception& e) {
    std::printf("FAIL %s\n", e.what());
    rc = 1;
  }
  stop = true;
  if (node_thread.joinable()) node_thread.join();
  if (g_failures > 0) rc = 1;
  std::printf("%s: %d check(s) failed\n", rc == 0 ? "PASS" : "FAIL", g_failures);
  return rc;
}
