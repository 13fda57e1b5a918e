#include "core/store/session_review.h"

#include "core/store/sample_chunk.h"
#include "core/store/sample_codec.h"

namespace hybridarm::core {
namespace {

constexpr const char* kSummaryColumns =
    "s.id, s.patient_id, p.code, s.therapist, s.started_unix_ns, s.ended_unix_ns, s.device_kind, "
    "s.device_name, s.profile_name, s.mode, s.rate_hz, s.software_version, s.end_reason, "
    "s.incomplete_reason, s.samples_written, s.samples_dropped, s.samples_lost";

SessionSummary readSummary(const sqlite::Statement& st) {
  SessionSummary s;
  s.id = st.columnInt(0);
  s.patient_id = st.columnInt(1);
  s.patient_code = st.columnText(2);
  s.therapist = st.columnText(3);
  s.started_unix_ns = st.columnInt(4);
  s.ended_unix_ns = st.columnOptionalInt(5);
  s.device_kind = st.columnText(6);
  s.device_name = st.columnText(7);
  s.profile_name = st.columnText(8);
  s.mode = st.columnText(9);
  s.rate_hz = st.columnDouble(10);
  s.software_version = st.columnText(11);
  if (!st.isNull(12)) s.end_reason = parseEndReason(st.columnText(12));
  s.incomplete_reason = st.columnText(13);
  s.samples_written = st.columnInt(14);
  s.samples_dropped = st.columnInt(15);
  s.samples_lost = st.columnInt(16);
  return s;
}

Patient readPatient(const sqlite::Statement& st) {
  Patient p;
  p.id = st.columnInt(0);
  p.info.code = st.columnText(1);
  p.info.name = st.columnText(2);
  if (!st.isNull(3)) p.info.birth_year = static_cast<int>(st.columnInt(3));
  p.info.affected_side = parseAffectedSide(st.columnText(4)).value_or(AffectedSide::kUnknown);
  p.info.notes = st.columnText(5);
  return p;
}

[[noreturn]] void noSession(const sqlite::Database& db, std::int64_t id) {
  throw StoreError(StoreErrorKind::kNotFound, db.path() + ": no session " + std::to_string(id));
}

}  // namespace

SessionReview::SessionReview(sqlite::Database db) : db_(std::move(db)) {}

SessionReview::~SessionReview() = default;

std::unique_ptr<SessionReview> SessionReview::open(const std::filesystem::path& path,
                                                   OpenOptions options) {
  options.mode = OpenMode::kReadOnly;
  return std::unique_ptr<SessionReview>(new SessionReview(openStoreDatabase(path, options).db));
}

std::vector<Patient> SessionReview::patients() {
  auto& st = db_.cached(
      "SELECT id, code, name, birth_year, affected_side, notes FROM patient ORDER BY code");
  std::vector<Patient> out;
  while (st.step()) out.push_back(readPatient(st));
  return out;
}

std::optional<Patient> SessionReview::patient(std::int64_t patient_id) {
  auto& st = db_.cached(
      "SELECT id, code, name, birth_year, affected_side, notes FROM patient WHERE id = ?1");
  st.bind(1, patient_id);
  if (!st.step()) return std::nullopt;
  Patient p = readPatient(st);
  st.reset();
  return p;
}

std::vector<SessionSummary> SessionReview::listSessions(const SessionFilter& filter) {
  // One constant statement: each criterion is a bound parameter that is NULL when unset.
  auto& st = db_.cached(
      std::string("SELECT ") + kSummaryColumns +
      " FROM session s JOIN patient p ON p.id = s.patient_id WHERE "
      "(?1 IS NULL OR p.code = ?1) AND "
      "(?2 IS NULL OR s.started_unix_ns >= ?2) AND (?3 IS NULL OR s.started_unix_ns <= ?3) AND "
      "(?4 IS NULL OR s.mode = ?4 OR EXISTS (SELECT 1 FROM event e WHERE e.session_id = s.id "
      "AND e.kind = 'mode_switch' AND e.text = ?4)) AND "
      "(?5 IS NULL OR s.end_reason = ?5) AND (?6 = 0 OR s.end_reason IS NULL) "
      "ORDER BY s.started_unix_ns, s.id");
  if (filter.patient_code) st.bind(1, std::string_view(*filter.patient_code));
  st.bind(2, filter.started_from_unix_ns).bind(3, filter.started_to_unix_ns);
  if (filter.mode) st.bind(4, std::string_view(*filter.mode));
  if (filter.end_reason) st.bind(5, toString(*filter.end_reason));
  st.bind(6, static_cast<std::int64_t>(filter.open_only ? 1 : 0));
  std::vector<SessionSummary> out;
  while (st.step()) out.push_back(readSummary(st));
  return out;
}

SessionDetails SessionReview::session(std::int64_t session_id) {
  auto& st =
      db_.cached(std::string("SELECT ") + kSummaryColumns +
                 ", s.profile_json, s.parameters_json, s.profile_sha256, s.safety_limits_json "
                 "FROM session s JOIN patient p ON p.id = s.patient_id "
                 "WHERE s.id = ?1");
  st.bind(1, session_id);
  if (!st.step()) noSession(db_, session_id);
  SessionDetails d;
  d.summary = readSummary(st);
  d.profile_json = st.columnText(17);
  d.parameters_json = st.columnText(18);
  d.profile_sha256 = st.columnText(19);
  d.safety_limits_json = st.columnText(20);
  st.reset();
  d.joint_names = jointNamesOf(readSessionChannels(db_, session_id));
  return d;
}

std::vector<SessionChannel> SessionReview::channels(std::int64_t session_id) {
  return readSessionChannels(db_, session_id);
}

std::optional<TimeRange> SessionReview::sampleSpan(std::int64_t session_id) {
  auto& st =
      db_.cached("SELECT min(t_first_ns), max(t_last_ns) FROM sample_chunk WHERE session_id = ?1");
  st.bind(1, session_id);
  st.step();
  std::optional<TimeRange> span;
  if (!st.isNull(0)) span = TimeRange{st.columnInt(0), st.columnInt(1)};
  st.reset();
  return span;
}

std::size_t SessionReview::chunkCount(std::int64_t session_id, TimeRange range) {
  auto& st = db_.cached(
      "SELECT count(*) FROM sample_chunk WHERE session_id = ?1 AND t_last_ns >= ?2 AND t_first_ns "
      "<= ?3");
  st.bind(1, session_id).bind(2, range.from_ns).bind(3, range.to_ns);
  st.step();
  const auto n = static_cast<std::size_t>(st.columnInt(0));
  st.reset();
  return n;
}

std::vector<SessionEvent> SessionReview::events(std::int64_t session_id, TimeRange range) {
  auto& st = db_.cached(
      "SELECT id, t_ns, kind, code, text, actor, actor_name FROM event "
      "WHERE session_id = ?1 AND t_ns BETWEEN ?2 AND ?3 ORDER BY t_ns, id");
  st.bind(1, session_id).bind(2, range.from_ns).bind(3, range.to_ns);
  std::vector<SessionEvent> out;
  while (st.step()) {
    SessionEvent e;
    e.id = st.columnInt(0);
    e.t_ns = st.columnInt(1);
    e.kind = parseEventKind(st.columnText(2)).value_or(EventKind::kNote);
    e.code = st.columnOptionalInt(3);
    e.text = st.columnText(4);
    e.actor = parseActor(st.columnText(5)).value_or(Actor::kSystem);
    e.actor_name = st.columnText(6);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<ParameterChange> SessionReview::parameterChanges(std::int64_t session_id,
                                                             TimeRange range) {
  auto& st = db_.cached(
      "SELECT id, t_ns, name, old_value, new_value, actor, actor_name FROM parameter_change "
      "WHERE session_id = ?1 AND t_ns BETWEEN ?2 AND ?3 ORDER BY t_ns, id");
  st.bind(1, session_id).bind(2, range.from_ns).bind(3, range.to_ns);
  std::vector<ParameterChange> out;
  while (st.step()) {
    ParameterChange c;
    c.id = st.columnInt(0);
    c.t_ns = st.columnInt(1);
    c.name = st.columnText(2);
    c.old_value_json = st.columnText(3);
    c.new_value_json = st.columnText(4);
    c.actor = parseActor(st.columnText(5)).value_or(Actor::kSystem);
    c.actor_name = st.columnText(6);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<RecordedBlackBox> SessionReview::blackBoxes(std::int64_t session_id) {
  const std::vector<SessionChannel> chans = readSessionChannels(db_, session_id);
  std::vector<RecordedBlackBox> out;
  std::vector<std::pair<std::int64_t, std::size_t>> boxes;
  {
    auto& st = db_.cached(
        "SELECT id, event_id, sample_count FROM black_box WHERE session_id = ?1 ORDER BY event_id");
    st.bind(1, session_id);
    while (st.step()) {
      const std::int64_t count = st.columnInt(2);
      if (count < 0 || static_cast<std::uint64_t>(count) > kMaxStoredSamples) {  // #18
        throw StoreError(StoreErrorKind::kCorrupt,
                         db_.path() + ": black box " + std::to_string(st.columnInt(0)) +
                             " says it holds " + std::to_string(count) + " samples; at most " +
                             std::to_string(kMaxStoredSamples) + " are stored");
      }
      boxes.emplace_back(st.columnInt(0), static_cast<std::size_t>(count));
      out.push_back(
          RecordedBlackBox{st.columnInt(1), std::vector<TelemetrySample>(boxes.back().second)});
    }
  }
  ColumnDecoder decoder;
  std::vector<std::uint64_t> words;
  auto& col =
      db_.cached("SELECT channel_index, data FROM black_box_column WHERE black_box_id = ?1");
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    col.reset();
    col.bind(1, boxes[b].first);
    while (col.step()) {
      const auto index = static_cast<std::size_t>(col.columnInt(0));
      if (index >= chans.size() || !chans[index].known) continue;
      decoder.decode(col.columnBlob(1), boxes[b].second, words);
      for (std::size_t i = 0; i < words.size(); ++i)
        writeWord(out[b].samples[i], chans[index].field, words[i]);
    }
  }
  return out;
}

std::vector<SessionChannel> SessionReview::select(std::int64_t session_id,
                                                  std::span<const std::string> names) {
  std::vector<SessionChannel> all = readSessionChannels(db_, session_id);
  if (names.empty()) return all;
  std::vector<SessionChannel> out;
  for (const std::string& n : names) {
    bool found = false;
    for (const SessionChannel& c : all) {
      if (c.name == n) {
        out.push_back(c);
        found = true;
        break;
      }
    }
    if (!found) {
      std::string known;
      for (const SessionChannel& c : all) {
        if (!known.empty()) known += ", ";
        known += c.name;
      }
      throw StoreError(StoreErrorKind::kNotFound, "session " + std::to_string(session_id) +
                                                      " has no channel '" + n +
                                                      "' (it has: " + known + ")");
    }
  }
  return out;
}

}  // namespace hybridarm::core
