#include "core/store/csv_export.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/store/recorder.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"
#include "tests/support/run_process.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

std::vector<std::string> dataLines(const std::string& csv) {
  std::vector<std::string> out;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
    out.push_back(line.substr(start, comma - start));
  }
  out.push_back(line.substr(start));
  return out;
}

class CsvExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    id_ = test::beginTestSession(*store_, "P-0001", {"J2", "J3"});
    testing::SyntheticOptions o;
    o.joints = 2;
    testing::SyntheticTelemetry synth(o);
    SpscRing<TelemetrySample> ring(8192);
    Recorder recorder(*store_, id_, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 3000; ++i) {
      TelemetrySample s = synth.sample(i);
      if (i == 10) s.outputs.joints[0].qe_nm = -0.0;
      if (i == 11) s.outputs.joints[0].qe_nm = std::numeric_limits<double>::infinity();
      if (i == 12) s.outputs.joints[0].qe_nm = std::numeric_limits<double>::quiet_NaN();
      if (i == 13) s.outputs.joints[0].qe_nm = std::numeric_limits<double>::denorm_min();
      ASSERT_TRUE(test::waitFor([&] { return ring.sizeApprox() < ring.capacity(); }));
      ring.push(s);
    }
    recorder.stop();
    store_->logEvent(id_, {0, 1'000'000'000, EventKind::kNote, std::nullopt,
                           "patient reports pain, stop soon", Actor::kTherapist, "Dr. Example"});
    store_->logParameterChange(
        id_, {0, 2'000'000'000, "controller.gain", "1", "2", Actor::kTherapist, "Dr. Example"});
    store_->endSession(id_, EndReason::kCompleted, 1'797'000'003'000'000'000);
    review_ = SessionReview::open(path_);
  }

  std::string exportSamples(const CsvExportOptions& options) {
    std::ostringstream out;
    exportSamplesCsv(*review_, id_, options, out);
    return out.str();
  }

  TempDir dir_;
  fs::path path_ = dir_.file("csv.sqlite");
  std::unique_ptr<SessionStore> store_ = SessionStore::open(path_);
  std::unique_ptr<SessionReview> review_;
  std::int64_t id_ = 0;
};

TEST_F(CsvExportTest, TheHeaderCarriesEveryUnit) {
  const auto lines = dataLines(exportSamples({}));
  ASSERT_EQ(lines.size(), 3001U);
  const std::string& header = lines[0];
  EXPECT_EQ(header.rfind("t [s],cycle [-],loop_time [ns],plant_time [ns],wake_latency [ns]", 0), 0U)
      << header;
  for (const char* column :
       {"J2.q [rad]", "J2.pa [kPa]", "J2.motor_torque_actual [N m]", "J2.cmd.a.inlet [1]",
        "J2.Qh_estimate [N m]", "J2.truth.Qh [N m]", "J3.Qr [N m]", "state_code [-]"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  EXPECT_EQ(split(header).size(), review_->channels(id_).size() + 1);
}

TEST_F(CsvExportTest, ValuesReadBackToTheSameBits) {
  CsvExportOptions options;
  options.channels = {"J2.Qe", "cycle", "J2.q"};
  const auto lines = dataLines(exportSamples(options));
  ASSERT_EQ(lines[0], "t [s],J2.Qe [N m],cycle [-],J2.q [rad]");
  const RawSeries raw = review_->loadRaw(id_, options.channels);
  ASSERT_EQ(lines.size(), raw.t_ns.size() + 1);
  for (std::size_t i = 0; i < raw.t_ns.size(); ++i) {
    const auto cells = split(lines[i + 1]);
    ASSERT_EQ(cells[0], formatSeconds(raw.t_ns[i]));
    double qe = 0.0;
    std::from_chars(cells[1].data(), cells[1].data() + cells[1].size(), qe);
    if (!std::isnan(qe)) {
      ASSERT_TRUE(test::sameBits(qe, raw.channels[0].value(i))) << cells[1];
    }
    ASSERT_EQ(cells[2], std::to_string(raw.channels[1].words[i]));
  }
  EXPECT_EQ(split(lines[11])[1], "-0");
  EXPECT_EQ(split(lines[12])[1], "inf");
  EXPECT_EQ(split(lines[13])[1], "nan");
  options.channels = {"J9.q"};
  EXPECT_THROW((void)exportSamples(options), StoreError);
}

// "s.nnnnnnnnn" (formatSeconds) back to ns, exactly.
std::int64_t nsOf(std::string cell) {
  cell.erase(cell.find('.'), 1);
  return std::stoll(cell);
}

// #17: `sessions export --decimate N` is the review plot's API (loadDecimated); every bucket's
// min and max must be those of the raw samples between its start and its end, the buckets must
// tile the session's samples, and a bucket without a number leaves its cells empty.
TEST_F(CsvExportTest, DecimatedRowsAreTheMinAndMaxOfTheRawSamplesInEachBucket) {
  CsvExportOptions options;
  options.channels = {"J2.Qe", "J2.q"};
  const RawSeries raw = review_->loadRaw(id_, options.channels);
  for (const std::size_t buckets : {1UL, 7UL, 256UL, 5000UL}) {
    std::ostringstream out;
    ASSERT_EQ(exportDecimatedCsv(*review_, id_, options, buckets, out), buckets);
    const auto lines = dataLines(out.str());
    ASSERT_EQ(lines.size(), buckets + 1);
    ASSERT_EQ(lines[0],
              "bucket_start [s],bucket_end [s],samples [-],J2.Qe min [N m],J2.Qe max [N m],"
              "J2.q min [rad],J2.q max [rad]");
    std::int64_t next_start = raw.t_ns.front();
    std::uint64_t total = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      const auto cells = split(lines[b + 1]);
      ASSERT_EQ(cells.size(), 7U);
      const std::int64_t start = nsOf(cells[0]);
      const std::int64_t end = nsOf(cells[1]);
      ASSERT_EQ(start, next_start) << buckets << " buckets, bucket " << b;
      next_start = end + 1;
      std::uint64_t count = 0;
      for (std::size_t k = 0; k < 2; ++k) {
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        bool any = false;
        count = 0;
        for (std::size_t i = 0; i < raw.t_ns.size(); ++i) {
          if (raw.t_ns[i] < start || raw.t_ns[i] > end) continue;
          ++count;
          const double v = raw.channels[k].value(i);
          if (std::isnan(v)) continue;
          lo = any ? std::min(lo, v) : v;
          hi = any ? std::max(hi, v) : v;
          any = true;
        }
        const std::string& min_cell = cells[3 + 2 * k];
        const std::string& max_cell = cells[4 + 2 * k];
        if (!any) {
          EXPECT_TRUE(min_cell.empty() && max_cell.empty()) << "bucket " << b;
          continue;
        }
        double min_v = 0.0;
        double max_v = 0.0;
        std::from_chars(min_cell.data(), min_cell.data() + min_cell.size(), min_v);
        std::from_chars(max_cell.data(), max_cell.data() + max_cell.size(), max_v);
        ASSERT_EQ(min_v, lo) << buckets << " buckets, bucket " << b << ", " << min_cell;
        ASSERT_EQ(max_v, hi) << buckets << " buckets, bucket " << b << ", " << max_cell;
      }
      ASSERT_EQ(std::to_string(count), cells[2]) << buckets << " buckets, bucket " << b;
      total += count;
    }
    EXPECT_EQ(next_start, raw.t_ns.back() + 1) << "the last bucket ends at the last sample";
    EXPECT_EQ(total, raw.t_ns.size());
  }
  std::ostringstream out;
  EXPECT_THROW((void)exportDecimatedCsv(*review_, id_, options, 0, out), StoreError);
}

TEST_F(CsvExportTest, PseudonymizeLeavesOutNamesAndNotes) {
  std::ostringstream events;
  exportEventsCsv(*review_, id_, {}, events);
  const std::string plain = exportSamples({}) + events.str();
  for (const char* secret : {"Anna Example", "Dr. Example", "patient reports pain"}) {
    EXPECT_NE(plain.find(secret), std::string::npos) << secret;
  }
  CsvExportOptions pseudo;
  pseudo.pseudonymize = true;
  std::ostringstream pseudo_events;
  exportEventsCsv(*review_, id_, pseudo, pseudo_events);
  const std::string hidden = exportSamples(pseudo) + pseudo_events.str();
  for (const char* secret : {"Anna", "Example", "patient reports pain", "hemiparesis"}) {
    EXPECT_EQ(hidden.find(secret), std::string::npos) << secret;
  }
  EXPECT_NE(hidden.find("P-0001"), std::string::npos);
  EXPECT_NE(hidden.find("controller.gain"), std::string::npos);
  const auto rows = dataLines(pseudo_events.str());
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[0], "t [s],record,kind,code,text,old_value,new_value,actor,actor_name");
  EXPECT_EQ(rows[1], "1.000000000,event,note,,,,,therapist,");
  EXPECT_EQ(rows[2], "2.000000000,parameter,controller.gain,,,1,2,therapist,");
}

TEST(CsvFormat, SecondsAreExact) {
  EXPECT_EQ(formatSeconds(0), "0.000000000");
  EXPECT_EQ(formatSeconds(1'500'000'001), "1.500000001");
  EXPECT_EQ(formatSeconds(-1'500'000'001), "-1.500000001");
  EXPECT_EQ(formatSeconds(std::numeric_limits<std::int64_t>::min()), "-9223372036.854775808");
  EXPECT_EQ(formatUnixNs(1'797'000'003'250'000'000), "2026-12-11T14:40:03.250Z");
}

// #5: the Python reader that docs/storage.md gives researchers, run as printed there, reads the
// same values as the CSV export.
TEST_F(CsvExportTest, ThePythonReaderFromTheDocsMatchesTheExport) {
  const std::string python = HYBRIDARM_PYTHON3;
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy was found at configure time";
  const std::string docs = test::fileBytes(std::string(HYBRIDARM_SOURCE_DIR) + "/docs/storage.md");
  const std::string marker = "<!-- snippet: read_channel -->\n```python\n";
  const auto begin = docs.find(marker);
  ASSERT_NE(begin, std::string::npos) << "docs/storage.md lost its reader snippet";
  const auto end = docs.find("```", begin + marker.size());
  const auto snippet = dir_.file("read_channel.py");
  test::writeBytes(snippet, docs.substr(begin + marker.size(), end - begin - marker.size()));
  const auto csv = dir_.file("samples.csv");
  test::writeBytes(csv, exportSamples({}));
  const auto r = test::runProcess(
      {python, std::string(HYBRIDARM_SOURCE_DIR) + "/tests/core/store/python_reader_check.py",
       snippet.string(), path_.string(), std::to_string(id_), csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "OK " + std::to_string(review_->channels(id_).size()) + " 3000\n") << r.err;
}

// #19: the CSV reader that docs/researcher-guide.md gives researchers, run as printed there on an
// export, reads every channel with its unit and the database's values.
TEST_F(CsvExportTest, TheCsvReaderFromTheResearchersGuideMatchesTheDatabase) {
  const std::string python = HYBRIDARM_PYTHON3;
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy was found at configure time";
  const auto snippet = [&](const char* doc, const char* name) {
    const std::string text = test::fileBytes(std::string(HYBRIDARM_SOURCE_DIR) + "/docs/" + doc);
    const std::string marker = std::string("<!-- snippet: ") + name + " -->\n```python\n";
    const auto begin = text.find(marker);
    EXPECT_NE(begin, std::string::npos) << "docs/" << doc << " lost its snippet " << name;
    const auto end = text.find("```", begin + marker.size());
    const auto file = dir_.file(std::string(name) + ".py");
    test::writeBytes(file, begin == std::string::npos
                               ? std::string()
                               : text.substr(begin + marker.size(), end - begin - marker.size()));
    return file.string();
  };
  const std::string read_export = snippet("researcher-guide.md", "read_export");
  const std::string read_channel = snippet("storage.md", "read_channel");
  const auto csv = dir_.file("samples.csv");
  test::writeBytes(csv, exportSamples({}));
  const auto r = test::runProcess(
      {python, std::string(HYBRIDARM_SOURCE_DIR) + "/tests/core/store/python_csv_reader_check.py",
       read_export, read_channel, path_.string(), std::to_string(id_), csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "OK " + std::to_string(review_->channels(id_).size()) + " 3000\n") << r.err;
}

// The cells of one CSV line as a spreadsheet reads them (RFC 4180: quotes only at a cell's start).
std::vector<std::string> spreadsheetCells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  bool at_start = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == ',') {
      out.emplace_back();
      at_start = true;
      continue;
    } else if (c == '"' && at_start) {
      quoted = true;
    } else {
      out.back() += c;
    }
    at_start = false;
  }
  return out;
}

bool looksLikeANumber(const std::string& cell) {
  double v = 0.0;
  const char* first = cell.data() + (!cell.empty() && cell[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, cell.data() + cell.size(), v);
  return ec == std::errc() && end == cell.data() + cell.size();
}

// #18: names and free text typed by anyone end up in a spreadsheet; none of them may start a cell
// with = + - @ (a formula) unless it is a number, and the text itself is kept.
TEST_F(CsvExportTest, NoCellStartsLikeAFormulaUnlessItIsANumber) {
  PatientInfo p;
  p.code = "P-0002";
  p.name = "=HYPERLINK(\"http://x.example\",\"x\"),@SUM(1)";
  p.affected_side = AffectedSide::kRight;
  auto info = test::sessionInfoFor(store_->createPatient(p));
  info.therapist = "@Dr,=Evil\n=cmd|' /C calc'!A0";
  info.device_name = "sim,+1+1";
  const std::int64_t id = store_->beginSession(info);
  store_->logEvent(id, {0, 5, EventKind::kNote, std::nullopt, "=1+1", Actor::kTherapist, "-x"});
  store_->logParameterChange(id, {0, 6, "+gain", "-1.5", R"("=2+2")", Actor::kTherapist, "@me"});
  store_->endSession(id, EndReason::kCompleted, info.started_unix_ns + 1);
  review_ = SessionReview::open(path_);
  std::ostringstream samples;
  std::ostringstream events;
  CsvExportOptions o;
  o.channels = {"J2.q"};
  exportSamplesCsv(*review_, id, o, samples);
  exportEventsCsv(*review_, id, {}, events);
  const std::string all = samples.str() + events.str();
  std::istringstream in(all);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    for (const std::string& cell : spreadsheetCells(line)) {
      if (!cell.empty() && std::string_view("=+-@").find(cell[0]) != std::string_view::npos) {
        EXPECT_TRUE(looksLikeANumber(cell)) << "cell '" << cell << "' in line: " << line;
      }
    }
  }
  EXPECT_GE(lines, 10U);
  // The text is all there, behind its apostrophe, and a negative number stays a number.
  // Mid-cell, as the name in "# patient: P-0002 (=HYPERLINK..." or the therapist's second line
  // joined with a space, they stay as typed: no spreadsheet runs them.
  for (const char* kept : {"'=1+1", "'-x", "'+gain", "'@me", "'@SUM(1)", "'=Evil", "'+1+1",
                           "(=HYPERLINK", "'=Evil =cmd"}) {
    EXPECT_NE(all.find(kept), std::string::npos) << kept;
  }
  const auto rows = dataLines(events.str());
  ASSERT_EQ(rows.size(), 3U);
  const auto change = spreadsheetCells(rows[2]);
  ASSERT_EQ(change.size(), 9U);
  EXPECT_EQ(change[5], "-1.5");
  EXPECT_EQ(change[6], R"("=2+2")");  // a JSON string: the cell starts with its quote
}

}  // namespace
}  // namespace hybridarm::core
