// The child process of the crash tests (#5): records a synthetic session the way the app would —
// a producer thread stands in for the control loop and pushes TelemetrySamples at a fixed rate
// into the recorder ring, the real Recorder drains it into the real SessionStore — and reports
// its progress on stdout, one line every 10 ms, until it is killed or its time is up.
// (The simulated plant and the control loop are other issues' work in progress; the samples come
// from testing::SyntheticTelemetry, a pure function of the cycle, so the parent can check every
// stored sample bit for bit.)
//
//   store_test_child record DB RATE_HZ SECONDS
//       prints "session ID", then "progress PUSHED WRITTEN COMMITS" lines; ends the session
//       cleanly after SECONDS (0: runs until killed). Meanwhile, as a therapist and the
//       supervisor would, it logs a note every 50 ms ("note K", t_ns = K * 50 ms) and a fault
//       with a black box of the last kBoxSamples samples every 200 ms ("fault K", code K), and
//       prints "event K" and "fault K FIRST_CYCLE" once each has returned (committed) (#18).
//   store_test_child seal DB RATE_HZ
//       records as `record ... 0`, and makes the transaction that seals a full chunk (the one
//       that deletes its pieces) slow: it prints "sealing" at its first deleted row and sleeps
//       5 ms at each, so that the parent can kill it inside; "sealed" when it commits (#18).
//   store_test_child fsize DB RATE_HZ SECONDS LIMIT_BYTES
//       opens the store, then caps the file size with setrlimit(RLIMIT_FSIZE) (SIGXFSZ ignored)
//       and records; prints "result ..." with the recorder's status and the producer's figures.
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/rt/spsc_ring.h"
#include "core/store/recorder.h"
#include "core/store/session_store.h"
#include "core/store/testing/synthetic_telemetry.h"

namespace {

using namespace hybridarm::core;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kBoxSamples = 32;

// The seal mode's hooks, on the store's one connection (the recorder's commit writer thread).
std::atomic<bool> g_sealing{false};

void onRowChange(void* /*unused*/, int op, const char* /*db*/, const char* table,
                 sqlite3_int64 /*rowid*/) {
  if (op != SQLITE_DELETE || std::string(table) != "chunk_column") return;
  if (!g_sealing.exchange(true)) {
    std::printf("sealing\n");
    std::fflush(stdout);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

int onCommit(void* /*unused*/) {
  if (g_sealing.exchange(false)) {
    std::printf("sealed\n");
    std::fflush(stdout);
  }
  return 0;  // go on with the commit
}

struct Producer {
  SpscRing<TelemetrySample>& ring;
  double rate_hz;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> pushed{0};
  std::atomic<std::int64_t> worst_step_us{0};  // longest time one 1 ms step took: never blocked?

  void run() {
    testing::SyntheticTelemetry synth;
    const auto start = Clock::now();
    auto last = start;
    std::uint64_t next = 0;
    while (!stop.load()) {
      const auto now = Clock::now();
      const auto due =
          static_cast<std::uint64_t>(std::chrono::duration<double>(now - start).count() * rate_hz);
      while (next < due) {
        ring.push(synth.sample(next++));  // like the loop: never waits, a full ring drops
        pushed.store(next);
      }
      const auto step =
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - last).count();
      if (step > worst_step_us.load()) worst_step_us.store(step);
      last = Clock::now();
      std::this_thread::sleep_until(now + std::chrono::milliseconds(1));
    }
  }
};

/// Every 5th step a note, every 20th a fault with the black box of the samples just pushed.
void logEvents(SessionStore& store, std::int64_t id, std::uint64_t step, std::uint64_t pushed) {
  if (step % 5 != 0) return;
  const std::uint64_t k = step / 5;
  if (k % 4 == 3 && pushed >= kBoxSamples) {
    const testing::SyntheticTelemetry synth;
    std::vector<TelemetrySample> box;
    for (std::uint64_t c = pushed - kBoxSamples; c < pushed; ++c) box.push_back(synth.sample(c));
    store.logFault(
        id,
        {0, static_cast<std::int64_t>(k) * 50'000'000, EventKind::kFault,
         static_cast<std::int64_t>(k), "fault " + std::to_string(k), Actor::kSupervisor, ""},
        box);
    std::printf("fault %llu %llu\n", static_cast<unsigned long long>(k),
                static_cast<unsigned long long>(pushed - kBoxSamples));
    return;
  }
  store.logEvent(id, {0, static_cast<std::int64_t>(k) * 50'000'000, EventKind::kNote, std::nullopt,
                      "note " + std::to_string(k), Actor::kTherapist, "test"});
  std::printf("event %llu\n", static_cast<unsigned long long>(k));
}

int record(const std::string& db, double rate, double seconds, long limit, bool slow_seal) {
  auto store = SessionStore::open(db);
  if (slow_seal) {
    store->withDatabase([](sqlite::Database& d) {
      sqlite3_update_hook(d.handle(), onRowChange, nullptr);
      sqlite3_commit_hook(d.handle(), onCommit, nullptr);
    });
  }
  PatientInfo patient;
  patient.code = "P-KILL";
  const auto existing = store->findPatient(patient.code);
  SessionInfo info;
  info.patient_id = existing ? existing->id : store->createPatient(patient);
  info.therapist = "test";
  info.device_kind = "sim";
  info.device_name = "synthetic";
  info.profile_name = "paper-j2";
  info.mode = "patient_in_charge";
  info.rate_hz = rate;
  info.joint_names = {"J2"};
  const std::int64_t id = store->beginSession(info);
  if (limit > 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit cap{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    if (setrlimit(RLIMIT_FSIZE, &cap) != 0) {
      std::perror("setrlimit");
      return 3;
    }
  }
  std::printf("session %lld\n", static_cast<long long>(id));
  std::fflush(stdout);

  SpscRing<TelemetrySample> ring(8192);
  RecorderOptions options;
  options.retry_interval = std::chrono::milliseconds(100);
  Recorder recorder(*store, id, ring, options);
  recorder.start();
  Producer producer{ring, rate};
  std::thread loop([&] { producer.run(); });
  const auto start = Clock::now();
  auto failed_at = Clock::time_point::max();
  for (std::uint64_t step = 0;; ++step) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    // Not under a file size limit: there the events would fail with the samples.
    if (limit == 0) logEvents(*store, id, step, producer.pushed.load());
    const RecorderStatus st = recorder.status();
    std::printf("progress %llu %llu %llu\n",
                static_cast<unsigned long long>(producer.pushed.load()),
                static_cast<unsigned long long>(st.samples_written),
                static_cast<unsigned long long>(st.commits));
    std::fflush(stdout);
    const auto now = Clock::now();
    if (!st.last_error.empty() && failed_at == Clock::time_point::max()) failed_at = now;
    // After a failure the producer runs on for 300 ms more: it must not notice.
    if (limit > 0 && now - failed_at > std::chrono::milliseconds(300)) break;
    if (seconds > 0 && now - start > std::chrono::duration<double>(seconds)) break;
  }
  const std::uint64_t pushed_before_stop = producer.pushed.load();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  producer.stop.store(true);
  loop.join();
  recorder.stop();
  std::string end_error;
  try {
    store->endSession(id, EndReason::kCompleted, 1);
  } catch (const StoreError& e) {
    end_error = e.what();
  }
  const RecorderStatus st = recorder.status();
  std::printf(
      "result pushed=%llu expected=%.0f worst_step_us=%lld written=%llu lost=%llu dropped=%llu "
      "incomplete=%d\n",
      static_cast<unsigned long long>(pushed_before_stop), elapsed * rate,
      static_cast<long long>(producer.worst_step_us.load()),
      static_cast<unsigned long long>(st.samples_written),
      static_cast<unsigned long long>(st.samples_lost),
      static_cast<unsigned long long>(st.samples_dropped), st.incomplete ? 1 : 0);
  std::printf("reason %s\nerror %s\nend_error %s\n", st.incomplete_reason.c_str(),
              st.last_error.c_str(), end_error.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "record" && argc == 5)
      return record(argv[2], std::atof(argv[3]), std::atof(argv[4]), 0, false);
    if (mode == "seal" && argc == 4) return record(argv[2], std::atof(argv[3]), 0, 0, true);
    if (mode == "fsize" && argc == 6)
      return record(argv[2], std::atof(argv[3]), std::atof(argv[4]), std::atol(argv[5]), false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "store_test_child: %s\n", e.what());
    return 1;
  }
  std::fprintf(
      stderr,
      "usage: store_test_child record DB RATE_HZ SECONDS | seal DB RATE_HZ | fsize DB RATE_HZ "
      "SECONDS LIMIT\n");
  return 2;
}
