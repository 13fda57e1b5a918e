// Fuzzes the whole session store with damaged database files (#18): a real small session file
// (recorded at start-up by the store itself: two sessions, samples in zstd chunks of 256, events, a
// parameter change, a fault with its black box, one session left open as by a crash) has pages
// overwritten with the fuzzer's bytes, then is opened by the writer (with crash recovery) and by
// the review, listed, each session reviewed (details, channels, events, parameter changes, black
// boxes, decimated and raw samples) and exported as CSV.
// Invariant: every step succeeds or is refused with a StoreError that says why; no crash, no
// other exception, no sanitizer report, no allocation beyond libFuzzer's RSS limit.
// Input: records [u16 page][u16 offset][u8 n][n bytes], little-endian; page and offset are taken
// modulo the file's page count and page size; n = 0 fills the whole page with the next byte.
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "core/rt/spsc_ring.h"
#include "core/store/csv_export.h"
#include "core/store/recorder.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "core/store/store_error.h"
#include "core/store/testing/synthetic_telemetry.h"

using namespace hybridarm::core;
namespace fs = std::filesystem;

namespace {

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
  std::streamsize xsputn(const char* /*s*/, std::streamsize n) override { return n; }
};

[[noreturn]] void finding(const char* step, const char* what) {
  std::fprintf(stderr, "session_file_fuzz: %s threw something other than StoreError: %s\n", step,
               what);
  __builtin_trap();
}

std::int64_t recordSession(SessionStore& store, std::int64_t patient, std::uint64_t samples,
                           bool end) {
  SessionInfo info;
  info.patient_id = patient;
  info.therapist = "Dr. Fuzz";
  info.started_unix_ns = 1'797'000'000'000'000'000;
  info.device_kind = "sim";
  info.device_name = "sim";
  info.profile_name = "paper-j2";
  info.mode = "patient_in_charge";
  info.joint_names = {"J2"};
  const std::int64_t id = store.beginSession(info);
  const hybridarm::core::testing::SyntheticTelemetry synth;
  SpscRing<TelemetrySample> ring(1024);
  // Small chunks: a full one and a partial one in a few hundred samples, so that the file stays
  // a few dozen pages and each run is quick.
  RecorderOptions options;
  options.chunk_samples = 256;
  Recorder recorder(store, id, ring, options);
  recorder.start();
  std::vector<TelemetrySample> box;
  for (std::uint64_t i = 0; i < samples; ++i) {
    ring.push(synth.sample(i));
    if (i >= samples - 40) box.push_back(synth.sample(i));
  }
  recorder.stop();
  store.logEvent(
      id, {0, 1'000'000, EventKind::kNote, std::nullopt, "note", Actor::kTherapist, "Dr. Fuzz"});
  store.logParameterChange(id, {0, 2'000'000, "controller.gain", "1", "2", Actor::kTherapist, ""});
  store.logFault(
      id, {0, 3'000'000, EventKind::kFault, 7, "J2 over-pressure", Actor::kSupervisor, ""}, box);
  if (end) store.endSession(id, EndReason::kFault, 1'797'000'010'000'000'000);
  return id;
}

/// The base file: what the store writes, checkpointed into the one file by the writer's close.
std::vector<std::uint8_t> makeBaseFile(const fs::path& dir) {
  const fs::path path = dir / "base.sqlite";
  {
    auto store = SessionStore::open(path);
    PatientInfo p;
    p.code = "P-FUZZ";
    p.name = "Fuzz Patient";
    const std::int64_t patient = store->createPatient(p);
    recordSession(*store, patient, 600, true);   // two full chunks and a partial one
    recordSession(*store, patient, 300, false);  // left open: the writer's recovery closes it
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
  fs::remove(path);
  return bytes;
}

struct Fixture {
  fs::path dir;
  fs::path file;
  std::vector<std::uint8_t> base;
  std::size_t page_size = 4096;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    std::string pattern = (fs::temp_directory_path() / "hybridarm-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) __builtin_trap();
    x.dir = pattern;
    x.file = x.dir / "damaged.sqlite";
    x.base = makeBaseFile(x.dir);
    // The header's page size, big-endian at offset 16; 1 stands for 65536.
    const unsigned raw = x.base[16] << 8U | x.base[17];
    x.page_size = raw == 1 ? 65536 : raw;
    if (x.base.size() < x.page_size || x.base.size() % x.page_size != 0) __builtin_trap();
    return x;
  }();
  // Removes the folder when libFuzzer exits (it calls exit(), which runs static destructors).
  static const struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{f.dir};
  return f;
}

void damage(std::vector<std::uint8_t>& bytes, std::size_t page_size, const std::uint8_t* data,
            std::size_t size) {
  const std::size_t pages = bytes.size() / page_size;
  std::size_t i = 0;
  while (i + 5 <= size) {
    const std::size_t page = (data[i] | data[i + 1] << 8U) % pages;
    const std::size_t offset = (data[i + 2] | data[i + 3] << 8U) % page_size;
    const std::size_t n = data[i + 4];
    i += 5;
    std::uint8_t* at = bytes.data() + page * page_size;
    if (n == 0) {
      if (i >= size) return;
      std::memset(at, data[i++], page_size);
      continue;
    }
    for (std::size_t k = 0; k < n && i < size && offset + k < page_size; ++k)
      at[offset + k] = data[i++];
  }
}

template <typename F>
void step(const char* name, F&& f) {
  try {
    f();
  } catch (const StoreError& e) {
    if (std::strlen(e.what()) == 0) finding(name, "a StoreError without a message");
  } catch (const std::exception& e) {
    finding(name, e.what());
  }
}

void review(SessionReview& r, std::int64_t id) {
  NullBuffer sink_buffer;
  std::ostream sink(&sink_buffer);
  (void)r.session(id);
  const std::vector<SessionChannel> channels = r.channels(id);
  (void)r.events(id);
  (void)r.parameterChanges(id);
  (void)r.blackBoxes(id);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < channels.size() && k < 4; ++k) names.push_back(channels[k].name);
  (void)r.loadDecimated(id, names, {}, 64);
  (void)r.loadSamples(id, {0, 2'000'000});
  CsvExportOptions options;
  options.pseudonymize = true;
  exportSamplesCsv(r, id, options, sink);
  exportEventsCsv(r, id, options, sink);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& f = fixture();
  std::vector<std::uint8_t> bytes = f.base;
  damage(bytes, f.page_size, data, size);
  std::error_code ec;
  for (const char* sidecar : {"-wal", "-shm", "-writer.lock"})
    fs::remove(f.file.string() + sidecar, ec);
  {
    std::ofstream out(f.file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
  ::chmod(f.file.c_str(), 0600);
  step("the writer's open and recovery", [&] {
    auto store = SessionStore::open(f.file);
    (void)store->recoverCrashedSessions();
  });
  std::unique_ptr<SessionReview> r;
  step("the review's open", [&] { r = SessionReview::open(f.file); });
  if (!r) return 0;
  std::vector<SessionSummary> sessions;
  step("listing", [&] { sessions = r->listSessions(); });
  for (const SessionSummary& s : sessions) step("a session's review", [&] { review(*r, s.id); });
  return 0;
}
