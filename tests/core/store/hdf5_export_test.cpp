// The HDF5 export (#18), read back with the HDF5 C API and, independently, with h5py against the
// CSV export.
#include "core/store/hdf5_export.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/store/csv_export.h"
#include "core/store/recorder.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"
#include "tests/support/run_process.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

/// Reads what the export wrote, with HDF5's C API and nothing of ours.
class H5Reader {
 public:
  explicit H5Reader(const fs::path& file)
      : file_(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  ~H5Reader() {
    if (file_ >= 0) H5Fclose(file_);
  }
  [[nodiscard]] bool ok() const { return file_ >= 0; }
  [[nodiscard]] bool hasAttribute(const char* object, const char* name) const {
    return H5Aexists_by_name(file_, object, name, H5P_DEFAULT) > 0;
  }
  [[nodiscard]] std::string stringAttribute(const char* object, const char* name) const {
    const hid_t a = H5Aopen_by_name(file_, object, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) return "<missing " + std::string(name) + ">";
    const hid_t type = H5Aget_type(a);
    char* text = nullptr;
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    std::string out = H5Aread(a, mem, &text) >= 0 && text != nullptr ? text : "<unreadable>";
    H5free_memory(text);
    H5Tclose(mem);
    H5Tclose(type);
    H5Aclose(a);
    return out;
  }
  [[nodiscard]] std::int64_t intAttribute(const char* object, const char* name) const {
    std::int64_t value = -1;
    const hid_t a = H5Aopen_by_name(file_, object, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Aread(a, H5T_NATIVE_INT64, &value);
    if (a >= 0) H5Aclose(a);
    return value;
  }
  /// A 1-D dataset's values as 64-bit words, read as `type`.
  [[nodiscard]] std::vector<std::uint64_t> words(const std::string& path, hid_t type) const {
    const hid_t d = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    if (d < 0) return {};
    const hid_t space = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    std::vector<std::uint64_t> out(n);
    if (n > 0) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(space);
    H5Dclose(d);
    return out;
  }
  [[nodiscard]] hid_t get() const { return file_; }

 private:
  hid_t file_;
};

struct EventRead {
  std::int64_t t_ns;
  char* kind;
  std::int64_t code;
  std::uint8_t has_code;
  char* text;
  char* actor_name;
};

/// One row of /events, its strings copied out of HDF5's memory.
struct Event {
  std::int64_t t_ns = 0;
  std::string kind;
  std::int64_t code = 0;
  std::uint8_t has_code = 0;
  std::string text;
  std::string actor_name;
};

std::string copied(const char* text) { return text != nullptr ? std::string(text) : std::string(); }

/// /events read through a compound of our own making: HDF5 matches the members by name. The
/// variable-length strings it allocates are copied, then given back (H5Dvlen_reclaim).
std::vector<Event> readEvents(hid_t file) {
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, H5T_VARIABLE);
  H5Tset_cset(str, H5T_CSET_UTF8);
  const hid_t type = H5Tcreate(H5T_COMPOUND, sizeof(EventRead));
  H5Tinsert(type, "t_ns", HOFFSET(EventRead, t_ns), H5T_NATIVE_INT64);
  H5Tinsert(type, "kind", HOFFSET(EventRead, kind), str);
  H5Tinsert(type, "code", HOFFSET(EventRead, code), H5T_NATIVE_INT64);
  H5Tinsert(type, "has_code", HOFFSET(EventRead, has_code), H5T_NATIVE_UINT8);
  H5Tinsert(type, "text", HOFFSET(EventRead, text), str);
  H5Tinsert(type, "actor_name", HOFFSET(EventRead, actor_name), str);
  std::vector<Event> events;
  const hid_t d = H5Dopen2(file, "/events", H5P_DEFAULT);
  if (d >= 0) {
    const hid_t space = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    std::vector<EventRead> rows(n);
    if (n > 0 && H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) >= 0) {
      for (const EventRead& r : rows) {
        events.push_back(
            {r.t_ns, copied(r.kind), r.code, r.has_code, copied(r.text), copied(r.actor_name)});
      }
      H5Dvlen_reclaim(type, space, H5P_DEFAULT, rows.data());
    }
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Tclose(type);
  H5Tclose(str);
  return events;
}

class Hdf5ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    id_ = test::beginTestSession(*store_, "P-0001", {"J2", "J3"});
    testing::SyntheticOptions o;
    o.joints = 2;
    testing::SyntheticTelemetry synth(o);
    SpscRing<TelemetrySample> ring(8192);
    Recorder recorder(*store_, id_, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 10000; ++i) {  // a full 8192-sample chunk and a partial one
      TelemetrySample s = synth.sample(i);
      if (i == 12) s.outputs.joints[0].qe_nm = std::numeric_limits<double>::quiet_NaN();
      if (i == 13) s.outputs.joints[0].qe_nm = -0.0;
      ASSERT_TRUE(test::waitFor([&] { return ring.sizeApprox() < ring.capacity(); }));
      ring.push(s);
    }
    recorder.stop();
    store_->logEvent(id_, {0, 1'000'000'000, EventKind::kNote, std::nullopt,
                           "patient reports pain, stop soon", Actor::kTherapist, "Dr. Example"});
    store_->logEvent(
        id_, {0, 1'500'000'000, EventKind::kFault, 7, "J2 over-pressure", Actor::kSupervisor, ""});
    store_->logParameterChange(
        id_, {0, 2'000'000'000, "controller.gain", "1", "2", Actor::kTherapist, "Dr. Example"});
    store_->endSession(id_, EndReason::kCompleted, 1'797'000'003'000'000'000);
    review_ = SessionReview::open(path_);
  }

  Hdf5ExportResult exportTo(const fs::path& file, Hdf5ExportOptions options = {}) {
    return exportSessionHdf5(*review_, id_, options, file);
  }

  test::TempDir dir_;
  fs::path path_ = dir_.file("h5.sqlite");
  std::unique_ptr<SessionStore> store_ = SessionStore::open(path_);
  std::unique_ptr<SessionReview> review_;
  std::int64_t id_ = 0;
};

TEST_F(Hdf5ExportTest, EveryChannelReadsBackBitExactWithItsUnitAndDescription) {
  const auto file = dir_.file("s.h5");
  const Hdf5ExportResult r = exportTo(file);
  EXPECT_EQ(r.samples, 10000U);
  const H5Reader h5(file);
  ASSERT_TRUE(h5.ok());
  const std::vector<SessionChannel> channels = review_->channels(id_);
  std::vector<std::string> names;
  for (const SessionChannel& c : channels) names.push_back(c.name);
  const RawSeries stored = review_->loadRaw(id_, names);
  for (const ChannelSeries& ch : stored.channels) {
    const std::string path = "/channels/" + ch.channel.name;
    const hid_t type = ch.channel.type == ChannelType::kF64   ? H5T_NATIVE_DOUBLE
                       : ch.channel.type == ChannelType::kI64 ? H5T_NATIVE_INT64
                                                              : H5T_NATIVE_UINT64;
    EXPECT_EQ(h5.words(path, type), ch.words) << path;
    EXPECT_EQ(h5.stringAttribute(path.c_str(), "unit"), ch.channel.unit) << path;
    EXPECT_EQ(h5.stringAttribute(path.c_str(), "description"), ch.channel.description) << path;
  }
  // The same bits read as a double: J2.Qe is NaN at sample 12 and -0.0 at 13.
  const auto qe = h5.words("/channels/J2.Qe", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(qe.size(), 10000U);
  double v12 = 0;
  double v13 = 0;
  std::memcpy(&v12, &qe[12], 8);
  std::memcpy(&v13, &qe[13], 8);
  EXPECT_TRUE(std::isnan(v12));
  EXPECT_TRUE(std::signbit(v13) && v13 == 0.0);
  EXPECT_EQ(h5.words("/channels/loop_time", H5T_NATIVE_INT64)[9999],
            std::uint64_t{9999} * 1'000'000U);
}

TEST_F(Hdf5ExportTest, TheSessionsMetadataParametersEventsAndChangesAreThere) {
  const auto file = dir_.file("s.h5");
  const Hdf5ExportResult r = exportTo(file);
  EXPECT_EQ(r.events, 2U);
  EXPECT_EQ(r.parameter_changes, 1U);
  const H5Reader h5(file);
  ASSERT_TRUE(h5.ok());
  EXPECT_EQ(h5.intAttribute("/", "session_id"), id_);
  EXPECT_EQ(h5.stringAttribute("/", "patient_code"), "P-0001");
  EXPECT_EQ(h5.stringAttribute("/", "patient_name"), "Anna Example");
  EXPECT_EQ(h5.stringAttribute("/", "therapist"), "Dr. Example");
  EXPECT_EQ(h5.stringAttribute("/", "end_reason"), "completed");
  EXPECT_EQ(h5.stringAttribute("/", "ended_utc"), formatUnixNs(1'797'000'003'000'000'000));
  EXPECT_EQ(h5.stringAttribute("/", "parameters_json"),
            R"({"controller":{"stiffness_nm_per_rad":2.5}})");
  EXPECT_EQ(h5.stringAttribute("/", "safety_limits_json"), R"({"velocity":{"limit_rad_s":3.14}})");
  EXPECT_EQ(h5.stringAttribute("/", "joint_names"), "J2,J3");
  EXPECT_EQ(h5.intAttribute("/", "samples_written"), 10000);
  const std::vector<Event> events = readEvents(h5.get());
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].t_ns, 1'000'000'000);
  EXPECT_EQ(events[0].kind, "note");
  EXPECT_EQ(events[0].has_code, 0);
  EXPECT_EQ(events[0].text, "patient reports pain, stop soon");
  EXPECT_EQ(events[0].actor_name, "Dr. Example");
  EXPECT_EQ(events[1].kind, "fault");
  EXPECT_EQ(events[1].code, 7);
  EXPECT_EQ(events[1].has_code, 1);
  EXPECT_EQ(events[1].text, "J2 over-pressure");
}

TEST_F(Hdf5ExportTest, PseudonymizedLeavesOutNamesAndNotesAsTheCsvDoes) {
  const auto file = dir_.file("p.h5");
  Hdf5ExportOptions options;
  options.pseudonymize = true;
  exportTo(file, options);
  const H5Reader h5(file);
  ASSERT_TRUE(h5.ok());
  EXPECT_FALSE(h5.hasAttribute("/", "patient_name"));
  EXPECT_FALSE(h5.hasAttribute("/", "therapist"));
  EXPECT_EQ(h5.stringAttribute("/", "patient_code"), "P-0001");
  const std::vector<Event> events = readEvents(h5.get());
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].text, "");
  EXPECT_EQ(events[0].actor_name, "");
  EXPECT_EQ(events[1].text, "J2 over-pressure");  // a fault's text is no free text
  // Nowhere in the file's bytes, whatever the layout: HDF5 keeps strings uncompressed.
  const std::string bytes = test::fileBytes(file);
  EXPECT_EQ(bytes.find("Example"), std::string::npos);
  EXPECT_EQ(bytes.find("patient reports pain"), std::string::npos);
}

TEST_F(Hdf5ExportTest, ChosenChannelsKeepTheTimeAxisAndAnUnknownOneCreatesNoFile) {
  const auto file = dir_.file("c.h5");
  Hdf5ExportOptions options;
  options.channels = {"J2.q"};
  exportTo(file, options);
  const H5Reader h5(file);
  ASSERT_TRUE(h5.ok());
  EXPECT_EQ(h5.words("/channels/J2.q", H5T_NATIVE_DOUBLE).size(), 10000U);
  EXPECT_EQ(h5.words("/channels/loop_time", H5T_NATIVE_INT64).size(), 10000U);
  EXPECT_LT(H5Lexists(h5.get(), "/channels/J3.q", H5P_DEFAULT), 1);
  const auto bad = dir_.file("bad.h5");
  options.channels = {"J2.nope"};
  try {
    exportTo(bad, options);
    ADD_FAILURE() << "an unknown channel was exported";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("J2.nope"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(Hdf5ExportTest, TheFileIs0600WhateverTheUmaskAndAWiderOneIsWarnedAbout) {  // #18
  const auto file = dir_.file("m.h5");
  const mode_t old = ::umask(0);
  const Hdf5ExportResult r = exportTo(file);
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  EXPECT_EQ(r.permission_warning, "");
  ASSERT_EQ(::chmod(file.c_str(), 0644), 0);
  const Hdf5ExportResult again = exportTo(file);
  EXPECT_NE(again.permission_warning.find(file.string() + " holds patient data"), std::string::npos)
      << again.permission_warning;
  EXPECT_TRUE(H5Reader(file).ok()) << "the file was still written";
}

TEST_F(Hdf5ExportTest, AnUnwritablePlaceIsAClearIoError) {
  try {
    exportTo(dir_.file("no-such-dir") / "s.h5");
    ADD_FAILURE() << "exported into a missing directory";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find("no-such-dir/s.h5"), std::string::npos) << e.what();
  }
}

// h5py, independent of our code and of HDF5's C API as used here, reads the values the CSV export
// writes (docs/storage.md's read_hdf5 snippet, run as printed).
TEST_F(Hdf5ExportTest, H5pyReadsWhatTheCsvExportHolds) {
  const std::string python = HYBRIDARM_PYTHON3_H5PY;
  if (python.empty()) GTEST_SKIP() << "no python3 with h5py was found at configure time";
  const std::string docs = test::fileBytes(std::string(HYBRIDARM_SOURCE_DIR) + "/docs/storage.md");
  const std::string marker = "<!-- snippet: read_hdf5 -->\n```python\n";
  const auto begin = docs.find(marker);
  ASSERT_NE(begin, std::string::npos) << "docs/storage.md lost its read_hdf5 snippet";
  const auto end = docs.find("```", begin + marker.size());
  const auto snippet = dir_.file("read_hdf5.py");
  test::writeBytes(snippet, docs.substr(begin + marker.size(), end - begin - marker.size()));
  for (const bool pseudonymize : {false, true}) {
    const auto h5 = dir_.file("s.h5");
    Hdf5ExportOptions options;
    options.pseudonymize = pseudonymize;
    exportTo(h5, options);
    CsvExportOptions csv_options;
    csv_options.pseudonymize = pseudonymize;
    std::ostringstream samples;
    std::ostringstream events;
    exportSamplesCsv(*review_, id_, csv_options, samples);
    exportEventsCsv(*review_, id_, csv_options, events);
    test::writeBytes(dir_.file("s.csv"), samples.str());
    test::writeBytes(dir_.file("e.csv"), events.str());
    const auto r = test::runProcess(
        {python, std::string(HYBRIDARM_SOURCE_DIR) + "/tests/core/store/python_hdf5_check.py",
         snippet.string(), h5.string(), dir_.file("s.csv").string(), dir_.file("e.csv").string()});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_EQ(r.out, "OK " + std::to_string(review_->channels(id_).size()) + " 10000 3\n") << r.err;
  }
}

}  // namespace
}  // namespace hybridarm::core
