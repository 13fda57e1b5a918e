#include "core/rt/control_loop.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/rt/passive_handler.h"

namespace hybridarm::core {

namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
// Touched once at start so that the cycle's own stack never page-faults, even without mlockall.
constexpr std::size_t kStackPrefaultBytes = std::size_t{64} * 1024;
constexpr double kMaxRateHz = 100'000.0;

std::int64_t monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond +
         static_cast<std::int64_t>(ts.tv_nsec);
}

void sleepUntilNs(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerSecond);
  // An absolute deadline makes a retry after a signal exact: no drift accumulates.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

[[gnu::noinline]] void prefaultStack() noexcept {
  std::array<unsigned char, kStackPrefaultBytes> stack;
  // Writes through a volatile pointer cannot be optimised away.
  volatile unsigned char* touch = stack.data();
  for (std::size_t i = 0; i < kStackPrefaultBytes; i += 4096) touch[i] = 0;
}

std::int64_t periodNsFor(double rate_hz) {
  if (!(rate_hz > 0.0) || rate_hz > kMaxRateHz) {
    throw std::invalid_argument("ControlLoop: rate_hz must be in (0, 100000]");
  }
  return std::llround(1e9 / rate_hz);
}

std::size_t telemetryCapacity(const ControlLoopOptions& options) {
  if (!(options.telemetry_buffer_s > 0.0) || options.telemetry_buffer_s > 60.0) {
    throw std::invalid_argument("ControlLoop: telemetry_buffer_s must be in (0, 60]");
  }
  const double samples = std::ceil(options.telemetry_buffer_s * options.rate_hz);
  return nextPowerOfTwo(std::max<std::size_t>(2, static_cast<std::size_t>(samples)));
}

const ControlLoopOptions& validated(const ControlLoopOptions& options, const Plant& plant) {
  static_cast<void>(periodNsFor(options.rate_hz));
  if (options.rt_priority < 1 || options.rt_priority > 49) {
    throw std::invalid_argument("ControlLoop: rt_priority must be in 1..49");
  }
  if (options.cpu < -1 || options.cpu >= CPU_SETSIZE) {
    throw std::invalid_argument("ControlLoop: cpu must be -1 (any) or a CPU number");
  }
  if (options.command_queue_capacity == 0 || options.max_commands_per_cycle == 0) {
    throw std::invalid_argument("ControlLoop: command queue capacity and per-cycle count >= 1");
  }
  if (plant.jointCount() > kMaxJoints) {
    throw std::invalid_argument("ControlLoop: plant has more joints than kMaxJoints");
  }
  // A simulated plant advances one of its own periods per write(): a loop at another rate would
  // run the plant's time away from the loop's.
  const double period_s = 1.0 / options.rate_hz;
  const double plant_period_s = plant.periodSeconds();
  if (plant_period_s > 0.0 && std::abs(plant_period_s - period_s) > 1e-6 * period_s) {
    throw std::invalid_argument("ControlLoop: plant period " + std::to_string(plant_period_s) +
                                " s differs from the loop period " + std::to_string(period_s) +
                                " s");
  }
  return options;
}

void publishGrant(LoopStatusBoard::Grant& grant, const char* what, bool requested,
                  int error) noexcept {
  grant.what.store(what, std::memory_order_relaxed);
  grant.error_number.store(requested ? error : 0, std::memory_order_relaxed);
  grant.granted.store(requested && error == 0, std::memory_order_relaxed);
  grant.requested.store(requested, std::memory_order_release);
}

}  // namespace

ControlLoop::ControlLoop(Plant& plant, CycleHandler& handler, const ControlLoopOptions& options)
    : plant_(plant),
      handler_(handler),
      options_(validated(options, plant)),
      period_ns_(periodNsFor(options.rate_hz)),
      passive_frame_(passiveCommandFrame(plant.jointCount())),
      ui_ring_(telemetryCapacity(options)),
      recorder_ring_(telemetryCapacity(options)),
      command_queue_(nextPowerOfTwo(options.command_queue_capacity)) {}

ControlLoop::~ControlLoop() { stop(); }

void ControlLoop::start() {
  if (thread_.joinable()) throw std::logic_error("ControlLoop::start: already started");
  if (session_open_) throw std::logic_error("ControlLoop::start: a runCycles() session is open");
  board_.resetForSession();
  stop_requested_.store(false, std::memory_order_relaxed);
  thread_ready_.store(false, std::memory_order_relaxed);
  board_.running.store(true, std::memory_order_release);
  try {
    thread_ = std::thread([this] { threadMain(); });
  } catch (...) {
    board_.running.store(false, std::memory_order_release);
    throw;
  }
  thread_ready_.wait(false, std::memory_order_acquire);
}

void ControlLoop::stop() noexcept {
  if (thread_.joinable()) {
    stop_requested_.store(true, std::memory_order_release);
    thread_.join();
    releaseRealtimeSetup();
  } else if (session_open_) {
    // A runCycles() session winds down on the simulated clock in the caller's thread, as the
    // loop thread does at its end (the caller may have done so already with windDown()).
    while (!windDownOnce(std::numeric_limits<std::uint64_t>::max())) {
    }
    endSession();
    session_open_ = false;
  }
}

bool ControlLoop::windDown(std::uint64_t n) {
  if (thread_.joinable()) {
    throw std::logic_error("ControlLoop::windDown: the loop thread winds down by itself at stop()");
  }
  return !session_open_ || windDownOnce(n);
}

bool ControlLoop::windDownOnce(std::uint64_t n) noexcept {
  stop_requested_.store(true, std::memory_order_release);
  std::uint64_t done = 0;
  bool more = shouldContinue();  // each call spends one cycle of the budget
  while (more && done < n) {
    sim_time_ns_ = runCycle({sim_time_ns_, monotonicNowNs(), 0, false});
    ++done;
    more = shouldContinue();
  }
  stop_requested_.store(false, std::memory_order_release);
  return !more;
}

void ControlLoop::runCycles(std::uint64_t n) {
  if (thread_.joinable()) {
    throw std::logic_error("ControlLoop::runCycles: the loop thread exists; stop() it first");
  }
  if (!session_open_) {
    board_.resetForSession();
    board_.clock.store(ClockMode::kSimulated, std::memory_order_relaxed);
    beginSession(true);
    session_open_ = true;
  }
  runSimulatedCycles(n, false);
}

void ControlLoop::runFor(double seconds) {
  if (!(seconds >= 0.0)) throw std::invalid_argument("ControlLoop::runFor: seconds must be >= 0");
  runCycles(static_cast<std::uint64_t>(std::llround(seconds * options_.rate_hz)));
}

void ControlLoop::requestEmergencyStop() noexcept {
  emergency_stop_.store(true, std::memory_order_release);
}
void ControlLoop::clearEmergencyStop() noexcept {
  emergency_stop_.store(false, std::memory_order_release);
}
bool ControlLoop::emergencyStopRequested() const noexcept {
  return emergency_stop_.load(std::memory_order_acquire);
}

bool ControlLoop::postCommand(const LoopCommand& command) {
  const std::lock_guard<std::mutex> lock(post_mutex_);
  return command_queue_.push(command);
}

SpscRing<TelemetrySample>& ControlLoop::telemetry(TelemetryChannel channel) noexcept {
  return channel == TelemetryChannel::kUi ? ui_ring_ : recorder_ring_;
}

LoopStatus ControlLoop::status() const {
  LoopStatus s = board_.snapshot();
  if (s.rt_priority_report.requested && !s.rt_priority_report.granted) {
    s.rt_priority_report.message += "; running at normal priority";
  }
  if (s.memory_lock_report.requested && !s.memory_lock_report.granted) {
    s.memory_lock_report.message += "; memory may page";
  }
  s.commands_dropped = command_queue_.dropped();
  s.telemetry_dropped = {ui_ring_.dropped(), recorder_ring_.dropped()};
  return s;
}

std::uint64_t ControlLoop::cycles() const noexcept {
  return board_.cycles.load(std::memory_order_acquire);
}
bool ControlLoop::running() const noexcept {
  return board_.running.load(std::memory_order_acquire);
}
bool ControlLoop::finished() const noexcept {
  return board_.finished.load(std::memory_order_acquire);
}

void ControlLoop::threadMain() noexcept {
  applyRealtimeSetup();
  // start() returns once the grants are published; the handler's onStart() follows on this
  // thread, so nothing between onStart() and the last cycle touches the futex.
  thread_ready_.store(true, std::memory_order_release);
  thread_ready_.notify_all();
  beginSession(options_.clock == ClockMode::kSimulated);
  if (options_.clock == ClockMode::kSimulated) {
    runSimulatedCycles(std::numeric_limits<std::uint64_t>::max(), true);
  } else {
    runRealtimeCycles();
  }
  endSession();
  const bool reached_limit = options_.max_cycles != 0 && cycle_index_ >= options_.max_cycles;
  board_.finished.store(reached_limit, std::memory_order_release);
  board_.running.store(false, std::memory_order_release);
}

void ControlLoop::applyRealtimeSetup() noexcept {
  board_.clock.store(options_.clock, std::memory_order_relaxed);
  board_.rt_priority_value.store(options_.rt_priority, std::memory_order_relaxed);
  int error = 0;
  if (options_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(options_.cpu), &set);
    error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  }
  publishGrant(board_.affinity, "CPU affinity", options_.cpu >= 0, error);
  error = 0;
  if (options_.request_rt_priority) {
    sched_param param{};
    param.sched_priority = options_.rt_priority;
    error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  }
  publishGrant(board_.rt_priority, "SCHED_FIFO", options_.request_rt_priority, error);
  error = 0;
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizers reserve terabytes of shadow memory: locking it all would exhaust the machine.
  if (options_.lock_memory) error = EOPNOTSUPP;
  publishGrant(board_.memory_lock,
               options_.lock_memory ? "mlockall (not in a sanitizer build)" : "mlockall",
               options_.lock_memory, error);
#else
  if (options_.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) error = errno;
  publishGrant(board_.memory_lock, "mlockall", options_.lock_memory, error);
#endif
  prefaultStack();
}

void ControlLoop::releaseRealtimeSetup() noexcept {
  // The lock is process-wide: give it back so that a desktop session between runs does not keep
  // every page of the process resident.
  if (board_.memory_lock.granted.load(std::memory_order_acquire)) munlockall();
}

void ControlLoop::beginSession(bool simulated_clock) noexcept {
  cycle_index_ = 0;
  winding_down_ = false;
  wind_down_left_ = 0;
  wind_down_cycles_ = static_cast<std::uint64_t>(
      std::llround(std::max(0.0, options_.wind_down_s) * static_cast<double>(kNsPerSecond) /
                   static_cast<double>(period_ns_)));
  sim_time_ns_ = 0;
  origin_ns_ = 0;
  last_write_status_ = ExchangeStatus::kOk;
  sample_ = TelemetrySample{};
  sample_.sensors.joint_count = passive_frame_.joint_count;
  LoopStartInfo info;
  info.period_s = static_cast<double>(period_ns_) / static_cast<double>(kNsPerSecond);
  info.joint_count = passive_frame_.joint_count;
  info.simulated_clock = simulated_clock;
  handler_.onStart(info);
}

void ControlLoop::endSession() noexcept { handler_.onStop(); }

bool ControlLoop::ending() const noexcept {
  return stop_requested_.load(std::memory_order_acquire) ||
         (options_.max_cycles != 0 && cycle_index_ >= options_.max_cycles);
}

bool ControlLoop::shouldContinue() noexcept {
  if (!ending()) return true;
  // The session is over: the handler brings the device to rest within the budget (#16).
  if (!winding_down_) {
    winding_down_ = true;
    wind_down_left_ = wind_down_cycles_;
  }
  if (wind_down_left_ == 0 || handler_.readyToEnd()) return false;
  --wind_down_left_;
  return true;
}

void ControlLoop::runRealtimeCycles() noexcept {
  std::int64_t deadline = monotonicNowNs() + period_ns_;
  origin_ns_ = deadline;
  while (shouldContinue()) {
    sleepUntilNs(deadline);
    const std::int64_t start = monotonicNowNs();
    deadline = runCycle({deadline, start, start - deadline, true});
  }
}

void ControlLoop::runSimulatedCycles(std::uint64_t n, bool on_loop_thread) noexcept {
  for (std::uint64_t i = 0; i < n; ++i) {
    if (on_loop_thread && !shouldContinue()) break;
    sim_time_ns_ = runCycle({sim_time_ns_, monotonicNowNs(), 0, false});
  }
}

std::int64_t ControlLoop::runCycle(const CycleTiming& timing) noexcept {
  // The e-stop comes first, before anything that could take time, so that the handler acts on a
  // request made up to the start of this cycle.
  const bool emergency_stop = emergency_stop_.load(std::memory_order_acquire);
  LoopCommand command;
  for (std::size_t i = 0; i < options_.max_commands_per_cycle && command_queue_.pop(command); ++i) {
    handler_.onCommand(command);
  }

  TelemetrySample& s = sample_;
  s.read_status = plant_.read(s.sensors);
  s.command = passive_frame_;
  s.outputs = ControllerOutputs{};
  CycleInput input;
  input.cycle = cycle_index_;
  input.loop_time_ns = timing.deadline_ns - origin_ns_;
  input.period_s = static_cast<double>(period_ns_) / static_cast<double>(kNsPerSecond);
  input.emergency_stop = emergency_stop;
  input.read_status = s.read_status;
  input.last_write_status = last_write_status_;
  input.sensors = &s.sensors;
  handler_.onCycle(input, s.command, s.outputs);
  s.command.sequence = cycle_index_;
  s.command.joint_count = passive_frame_.joint_count;
  s.write_status = plant_.write(s.command);
  last_write_status_ = s.write_status;
  const std::int64_t end = monotonicNowNs();

  std::int64_t next_deadline = timing.deadline_ns + period_ns_;
  std::int64_t missed = 0;
  if (timing.deadline_enforced && end > next_deadline) {
    // Resume on the first grid point after the end: one late cycle, never a catch-up burst.
    missed = (end - next_deadline) / period_ns_ + 1;
    next_deadline += missed * period_ns_;
  }
  s.cycle = cycle_index_;
  s.loop_time_ns = input.loop_time_ns;
  s.emergency_stop = emergency_stop;
  publishCycle(timing, end - timing.start_ns, missed);
  return next_deadline;
}

void ControlLoop::publishCycle(const CycleTiming& timing, std::int64_t compute_ns,
                               std::int64_t missed) noexcept {
  TelemetrySample& s = sample_;
  s.plant_time_ns = s.sensors.timestamp_ns;
  s.wake_latency_ns = timing.wake_latency_ns;
  s.compute_ns = compute_ns;
  s.missed_deadlines = static_cast<std::uint32_t>(
      std::min<std::int64_t>(missed, std::numeric_limits<std::uint32_t>::max()));
  s.overrun = missed > 0;
  ui_ring_.push(s);
  recorder_ring_.push(s);

  if (timing.deadline_enforced) board_.wake_latency.record(timing.wake_latency_ns);
  board_.compute.record(compute_ns);
  if (missed > 0) {
    board_.overruns.store(board_.overruns.load(std::memory_order_relaxed) + 1,
                          std::memory_order_relaxed);
    board_.missed_deadlines.store(board_.missed_deadlines.load(std::memory_order_relaxed) +
                                      static_cast<std::uint64_t>(missed),
                                  std::memory_order_relaxed);
  }
  ++cycle_index_;
  board_.cycles.store(cycle_index_, std::memory_order_release);
}

}  // namespace hybridarm::core
