// The recorder's CPU share during a 1 kHz session (issue #5): a producer thread pushes one
// synthetic J2 sample per millisecond of wall time (absolute sleeps, like the loop) into the
// recorder ring for SECONDS (default 10); the Recorder reports the CPU time of its threads (its
// own, the encode helper's, the commit writer's and the WAL checkpointer's,
// CLOCK_THREAD_CPUTIME_ID). Usage: store_recorder_cpu [SECONDS] [DB]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "core/store/recorder.h"
#include "core/store/session_store.h"
#include "core/store/testing/synthetic_telemetry.h"

int main(int argc, char** argv) {
  using namespace hybridarm::core;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  const char* tmp = std::getenv("TMPDIR");
  const std::string db =
      argc > 2 ? argv[2]
               : std::string(tmp != nullptr ? tmp : "/tmp") + "/hybridarm-recorder-cpu.sqlite";
  for (const char* suffix : {"", "-wal", "-shm", "-writer.lock"})
    std::filesystem::remove(db + suffix);
  try {
    auto store = SessionStore::open(db);
    SessionInfo info;
    info.patient_id = store->createPatient({"P-CPU", "", std::nullopt, AffectedSide::kUnknown, ""});
    info.therapist = "bench";
    info.device_kind = "sim";
    info.device_name = "synthetic";
    info.profile_name = "paper-j2";
    info.mode = "patient_in_charge";
    info.joint_names = {"J2"};
    const std::int64_t id = store->beginSession(info);
    SpscRing<TelemetrySample> ring(2048);  // the loop's 2 s at 1 kHz
    Recorder recorder(*store, id, ring);
    recorder.start();
    const testing::SyntheticTelemetry synth;
    const auto start = std::chrono::steady_clock::now();
    const auto cycles = static_cast<std::uint64_t>(seconds * 1000.0);
    for (std::uint64_t i = 0; i < cycles; ++i) {
      ring.push(synth.sample(i));
      std::this_thread::sleep_until(start + std::chrono::milliseconds(i + 1));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const RecorderStatus before_stop = recorder.status();
    recorder.stop();
    const RecorderStatus st = recorder.status();
    std::printf("samples %llu written %llu dropped %llu commits %llu wall %.2f s\n",
                static_cast<unsigned long long>(cycles),
                static_cast<unsigned long long>(st.samples_written),
                static_cast<unsigned long long>(st.samples_dropped),
                static_cast<unsigned long long>(st.commits), wall);
    std::printf(
        "recorder CPU (its thread, encode helper, commit writer, checkpointer) %.1f ms while "
        "recording = %.3f %% of one core (%.3f %% including the final drain)\n",
        static_cast<double>(before_stop.cpu_time_ns) / 1e6,
        100.0 * static_cast<double>(before_stop.cpu_time_ns) / 1e9 / wall,
        100.0 * static_cast<double>(st.cpu_time_ns) / 1e9 / wall);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "store_recorder_cpu: %s\n", e.what());
    return 1;
  }
  return 0;
}
