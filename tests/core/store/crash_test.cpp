// #5: sessions survive a crash and a full disk. A child process (store_test_child) records a
// synthetic session through the real Recorder and SessionStore; it is killed with SIGKILL at a
// random moment or inside the sealing of a full chunk (#18), or recorded with a file size limit;
// the recovered file holds every sample, event and black box the child reported committed.
// HYBRIDARM_KILL_RUNS sets the number of random kill runs (default 20; scripts/kill_test.sh asks
// for more).
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <random>
#include <sstream>

#include "core/store/session_review.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"

extern char** environ;

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;
using test::TempDir;

/// A child with its stdout on a pipe, read line by line.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
    fd_ = fds[0];
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    if (fd_ >= 0) ::close(fd_);
  }

  /// The next complete line, or nullopt at end of output or when `deadline` passes.
  std::optional<std::string> line(Clock::time_point deadline) {
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string l = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return l;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0 || fd_ < 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) {
        ::close(fd_);
        fd_ = -1;
        continue;
      }
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }

  void killHard() { ::kill(pid_, SIGKILL); }

  /// Waits for the child; returns its exit code, or 128 + signal.
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string buffer_;
};

struct Progress {
  std::uint64_t pushed = 0;
  std::uint64_t written = 0;
};

/// What the child reported committed: its progress, and the notes and faults it logged (#18).
struct Reported {
  Progress last;
  std::uint64_t worst_gap = 0;
  std::uint64_t logged = 0;  // events the child logged, by the last "event K" or "fault K": K + 1
  std::map<std::uint64_t, std::uint64_t> fault_cycles;  // "fault K FIRST_CYCLE": K -> FIRST_CYCLE
  bool sealing = false;
  bool sealed = false;

  void read(const std::string& line);
};

std::optional<Progress> parseProgress(const std::string& line) {
  std::istringstream in(line);
  std::string word;
  Progress p;
  if (!(in >> word) || word != "progress" || !(in >> p.pushed >> p.written)) return std::nullopt;
  return p;
}

void Reported::read(const std::string& line) {
  if (const auto p = parseProgress(line)) {
    last = *p;
    if (p->pushed > p->written) worst_gap = std::max(worst_gap, p->pushed - p->written);
    return;
  }
  std::istringstream in(line);
  std::string word;
  in >> word;
  std::uint64_t k = 0;
  std::uint64_t first = 0;
  if (word == "event" && in >> k) logged = std::max(logged, k + 1);
  if (word == "fault" && in >> k >> first) {
    logged = std::max(logged, k + 1);
    fault_cycles[k] = first;
  }
  sealing = sealing || word == "sealing";
  sealed = sealed || word == "sealed";
}

std::string integrityCheck(const fs::path& db) {
  sqlite::Database raw(db.string(), SQLITE_OPEN_READONLY);
  sqlite::Statement st(raw, "PRAGMA integrity_check");
  std::string report;
  while (st.step()) report += st.columnText(0);
  return report;
}

// Every stored sample is the generator's, bit for bit, and the cycles run 0..n-1 without a gap.
void expectSyntheticPrefix(SessionReview& review, std::int64_t id, std::uint64_t n) {
  const auto samples = review.loadSamples(id);
  ASSERT_EQ(samples.size(), n);
  testing::SyntheticTelemetry synth;
  for (std::uint64_t i = 0; i < n; ++i) {
    ASSERT_EQ(samples[i].cycle, i);
    ASSERT_EQ(test::sampleDifference(samples[i], synth.sample(i)), "") << "cycle " << i;
  }
}

// Every stored sample is the generator's sample of its own cycle; cycles only increase (a
// recording that resumed after a failure has a gap).
void expectSyntheticSamples(SessionReview& review, std::int64_t id, std::uint64_t n) {
  const auto samples = review.loadSamples(id);
  ASSERT_EQ(samples.size(), n);
  testing::SyntheticTelemetry synth;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) {
      ASSERT_GT(samples[i].cycle, samples[i - 1].cycle);
    }
    ASSERT_EQ(test::sampleDifference(samples[i], synth.sample(samples[i].cycle)), "")
        << "cycle " << samples[i].cycle;
  }
}

// The child logs event K at t = K * 50 ms, a note or (every 4th) a fault with the black box of
// the 32 samples pushed before it (store_test_child.cpp). Each stored event is one the child
// logged, in order without a gap, at least up to the last one it reported; each fault has its
// black box, every sample the generator's bit for bit (#18).
void expectEventsAndBlackBoxes(SessionReview& review, std::int64_t id, const Reported& reported) {
  const auto events = review.events(id);
  ASSERT_GE(events.size(), reported.logged) << "a committed event was lost";
  std::map<std::int64_t, RecordedBlackBox> boxes;
  for (auto& b : review.blackBoxes(id)) boxes[b.event_id] = std::move(b);
  const testing::SyntheticTelemetry synth;
  std::size_t faults = 0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const SessionEvent& e = events[k];
    const bool fault = e.kind == EventKind::kFault;
    ASSERT_TRUE(fault || e.kind == EventKind::kNote) << "event " << k;
    EXPECT_EQ(e.t_ns, static_cast<std::int64_t>(k) * 50'000'000) << "event " << k;
    EXPECT_EQ(e.text, (fault ? "fault " : "note ") + std::to_string(k));
    if (!fault) continue;
    ++faults;
    EXPECT_EQ(e.code, static_cast<std::int64_t>(k));
    const auto box = boxes.find(e.id);
    ASSERT_NE(box, boxes.end()) << "fault " << k << " lost its black box";
    ASSERT_EQ(box->second.samples.size(), 32U) << "fault " << k;
    const std::uint64_t first = box->second.samples.front().cycle;
    const auto said = reported.fault_cycles.find(k);
    if (said != reported.fault_cycles.end()) {
      EXPECT_EQ(first, said->second) << "fault " << k;
    }
    for (std::size_t i = 0; i < 32; ++i) {
      ASSERT_EQ(test::sampleDifference(box->second.samples[i], synth.sample(first + i)), "")
          << "fault " << k << ", black box sample " << i;
    }
  }
  EXPECT_EQ(boxes.size(), faults) << "a black box without its fault";
}

/// What a killed child's database must hold after recovery: every reported commit (samples,
/// events, black boxes), bit-exact, and nothing else.
void expectRecovered(const fs::path& db, std::int64_t id, const Reported& reported) {
  ASSERT_EQ(integrityCheck(db), "ok");
  {
    auto store = SessionStore::open(db);
    EXPECT_EQ(store->recoverCrashedSessions(), (std::vector<std::int64_t>{id}));
  }
  auto review = SessionReview::open(db);
  const SessionSummary s = review->session(id).summary;
  EXPECT_EQ(s.end_reason, EndReason::kCrashed);
  const auto stored = static_cast<std::uint64_t>(s.samples_written);
  EXPECT_GE(stored, reported.last.written) << "a committed sample was lost";
  expectSyntheticPrefix(*review, id, stored);
  expectEventsAndBlackBoxes(*review, id, reported);
}

constexpr double kRateHz = 10'000.0;  // ten times the control rate, so each run is short

TEST(CrashTest, ASessionKilledAtARandomMomentIsRecoveredWithEverySampleUpToItsLastCommit) {
  const char* runs_env = std::getenv("HYBRIDARM_KILL_RUNS");
  const int runs = runs_env != nullptr ? std::max(1, std::atoi(runs_env)) : 20;
  std::mt19937 rng(static_cast<unsigned>(std::random_device{}()));
  std::uniform_int_distribution<int> kill_after_ms(0, 700);
  for (int run = 0; run < runs; ++run) {
    TempDir dir;
    const auto db = dir.file("killed.sqlite");
    const int delay = kill_after_ms(rng);
    SCOPED_TRACE("run " + std::to_string(run) + ", SIGKILL " + std::to_string(delay) +
                 " ms after the session began");
    std::int64_t id = 0;
    Reported reported;
    {
      Child child(
          {HYBRIDARM_STORE_TEST_CHILD, "record", db.string(), std::to_string(kRateHz), "0"});
      const auto first = child.line(Clock::now() + std::chrono::seconds(20));
      ASSERT_TRUE(first && first->rfind("session ", 0) == 0) << (first ? *first : "no output");
      id = std::stoll(first->substr(8));
      const auto kill_at = Clock::now() + std::chrono::milliseconds(delay);
      while (auto l = child.line(kill_at)) reported.read(*l);
      child.killHard();
      // Lines the child wrote before it died still count: they were committed when written.
      while (auto l = child.line(Clock::now() + std::chrono::milliseconds(200))) reported.read(*l);
      EXPECT_EQ(child.wait(), 128 + SIGKILL);
    }
    expectRecovered(db, id, reported);
    // The recorder kept its window: what was pushed but not yet committed never exceeded
    // 250 ms of samples (plus the slack of a shared 2-core machine).
    EXPECT_LE(reported.worst_gap, static_cast<std::uint64_t>(kRateHz * (0.25 + 0.35)));
    if (HasFatalFailure()) return;
  }
}

// #18: the kill comes inside the transaction that seals the first full 8192-cycle chunk, which
// deletes the chunk's provisional pieces and writes it whole. The child (seal mode) makes that
// transaction slow, a few ms per deleted row, and says when it starts; it is killed 0..150 ms
// later, before it can commit. The pieces and everything committed before stay, bit-exact.
TEST(CrashTest, AKillWhileAFullChunkIsBeingSealedKeepsEverySampleEventAndBlackBox) {
  std::mt19937 rng(static_cast<unsigned>(std::random_device{}()));
  std::uniform_int_distribution<int> kill_after_ms(0, 150);
  for (int run = 0; run < 4; ++run) {
    TempDir dir;
    const auto db = dir.file("sealing.sqlite");
    const int delay = kill_after_ms(rng);
    SCOPED_TRACE("run " + std::to_string(run) + ", SIGKILL " + std::to_string(delay) +
                 " ms into the seal");
    std::int64_t id = 0;
    Reported reported;
    {
      Child child({HYBRIDARM_STORE_TEST_CHILD, "seal", db.string(), std::to_string(kRateHz)});
      const auto first = child.line(Clock::now() + std::chrono::seconds(20));
      ASSERT_TRUE(first && first->rfind("session ", 0) == 0) << (first ? *first : "no output");
      id = std::stoll(first->substr(8));
      const auto deadline = Clock::now() + std::chrono::seconds(30);
      while (!reported.sealing) {
        const auto l = child.line(deadline);
        ASSERT_TRUE(l) << "the child never began to seal a chunk";
        reported.read(*l);
      }
      const auto kill_at = Clock::now() + std::chrono::milliseconds(delay);
      while (auto l = child.line(kill_at)) reported.read(*l);
      child.killHard();
      while (auto l = child.line(Clock::now() + std::chrono::milliseconds(200))) reported.read(*l);
      EXPECT_EQ(child.wait(), 128 + SIGKILL);
    }
    ASSERT_FALSE(reported.sealed) << "the seal committed before the kill: it did not test it";
    EXPECT_GT(reported.logged, 0U) << "no event was logged before the seal";
    EXPECT_FALSE(reported.fault_cycles.empty()) << "no fault was logged before the seal";
    expectRecovered(db, id, reported);
    {
      // The seal did not land: the first chunk is still in its pieces, more than one row.
      sqlite::Database raw(db.string(), SQLITE_OPEN_READONLY);
      EXPECT_GT(raw.queryInt("SELECT count(*) FROM sample_chunk WHERE first_cycle < 8192"), 1);
      EXPECT_EQ(raw.queryInt("SELECT count(*) FROM sample_chunk WHERE sample_count = 8192"), 0);
    }
    if (HasFatalFailure()) return;
  }
}

// A full disk, simulated with RLIMIT_FSIZE in the child: the recorder reports a clear error,
// the session is incomplete, nothing crashes and the producer never notices.
TEST(CrashTest, AFullDiskMarksTheSessionIncompleteAndTheProducerCarriesOn) {
  TempDir dir;
  const auto db = dir.file("full.sqlite");
  std::vector<std::string> output;
  int code = 0;
  {
    Child child({HYBRIDARM_STORE_TEST_CHILD, "fsize", db.string(), std::to_string(kRateHz), "8",
                 "1500000"});
    while (auto l = child.line(Clock::now() + std::chrono::seconds(30))) output.push_back(*l);
    code = child.wait();
  }
  ASSERT_EQ(code, 0) << "the child crashed";
  std::string result, reason, error;
  for (const auto& l : output) {
    if (l.rfind("result ", 0) == 0) result = l;
    if (l.rfind("reason ", 0) == 0) reason = l;
    if (l.rfind("error ", 0) == 0) error = l;
  }
  ASSERT_FALSE(result.empty());
  EXPECT_NE(result.find("incomplete=1"), std::string::npos) << result;
  EXPECT_NE(error.find("a write to the file failed"), std::string::npos) << error;
  EXPECT_NE(error.find("file size limit of 1500000 bytes"), std::string::npos) << error;
  EXPECT_NE(reason.find("writing the samples failed"), std::string::npos) << reason;
  // The producer kept its rate (at least 90 % of the samples due) and no step of it waited on the
  // recorder. (It is not a real-time thread: on a loaded machine a step may take a scheduler
  // slice or two, so the bound is loose; the ring's push() itself cannot block.)
  std::istringstream in(result.substr(7));
  std::map<std::string, double> figures;
  for (std::string kv; in >> kv;)
    figures[kv.substr(0, kv.find('='))] = std::stod(kv.substr(kv.find('=') + 1));
  EXPECT_GE(figures["pushed"], 0.9 * figures["expected"]) << result;
  EXPECT_LT(figures["worst_step_us"], 1'000'000) << result;
  EXPECT_GT(figures["lost"], 0) << result;

  ASSERT_EQ(integrityCheck(db), "ok");
  {
    auto store = SessionStore::open(db);
    store->recoverCrashedSessions();
  }
  auto review = SessionReview::open(db);
  const auto sessions = review->listSessions();
  ASSERT_EQ(sessions.size(), 1U);
  const SessionSummary& s = sessions[0];
  EXPECT_FALSE(s.recordingComplete());
  EXPECT_FALSE(s.incomplete_reason.empty());
  EXPECT_GT(s.samples_written, 0);
  expectSyntheticSamples(*review, s.id, static_cast<std::uint64_t>(s.samples_written));
}

}  // namespace
}  // namespace hybridarm::core
