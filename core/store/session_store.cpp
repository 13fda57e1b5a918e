#include "core/store/session_store.h"

#include <cmath>
#include <string>

#include "core/store/sample_chunk.h"
#include "core/version.h"

namespace hybridarm::core {
namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw StoreError(StoreErrorKind::kInvalidArgument, what);
}

void requireJson(sqlite::Database& db, std::string_view json, const char* field) {
  auto& st = db.cached("SELECT json_valid(?1)");
  st.bind(1, json);
  const bool ok = st.step() && st.columnInt(0) == 1;
  st.reset();
  if (!ok) invalid(std::string(field) + " is not valid JSON");
}

void validatePatient(const PatientInfo& info) {
  if (info.code.empty() || info.code.size() > 64)
    invalid("patient code must have 1 to 64 characters");
  if (info.birth_year && (*info.birth_year < 1900 || *info.birth_year > 2200)) {
    invalid("birth year " + std::to_string(*info.birth_year) + " is outside 1900..2200");
  }
}

void bindActor(sqlite::Statement& st, int index, Actor actor, std::string_view name) {
  st.bind(index, toString(actor)).bindTextOrNull(index + 1, name);
}

std::int64_t insertEvent(sqlite::Database& db, std::int64_t session_id, const SessionEvent& e) {
  auto& st = db.cached(
      "INSERT INTO event (session_id, t_ns, kind, code, text, actor, actor_name) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  st.bind(1, session_id)
      .bind(2, e.t_ns)
      .bind(3, toString(e.kind))
      .bind(4, e.code)
      .bind(5, std::string_view(e.text));
  bindActor(st, 6, e.actor, e.actor_name);
  st.run();
  return db.lastInsertRowid();
}

void validateArmModel(const ArmModel& m) {
  const auto require = [](double v, bool ok, const char* field) {
    if (!std::isfinite(v) || !ok)
      invalid(std::string("arm calibration: ") + field + " " + std::to_string(v) +
              " is out of range");
  };
  require(m.inertia_kgm2, m.inertia_kgm2 > 0.0 && m.inertia_kgm2 <= 10.0, "inertia_kgm2 (0, 10]");
  require(m.mass_com_x_kgm, std::abs(m.mass_com_x_kgm) <= 50.0, "mass_com_x_kgm [-50, 50]");
  require(m.mass_com_y_kgm, std::abs(m.mass_com_y_kgm) <= 50.0, "mass_com_y_kgm [-50, 50]");
  require(m.viscous_friction_nms, m.viscous_friction_nms >= 0.0 && m.viscous_friction_nms <= 50.0,
          "viscous_friction_nms [0, 50]");
  require(m.coulomb_friction_nm, m.coulomb_friction_nm >= 0.0 && m.coulomb_friction_nm <= 50.0,
          "coulomb_friction_nm [0, 50]");
}

}  // namespace

SessionStore::SessionStore(OpenedDatabase opened, std::filesystem::path path)
    : path_(std::move(path)),
      created_(opened.created),
      lock_(std::move(opened.lock)),
      db_(std::move(opened.db)) {}

SessionStore::~SessionStore() = default;

std::unique_ptr<SessionStore> SessionStore::open(const std::filesystem::path& path,
                                                 OpenOptions options) {
  options.mode = OpenMode::kReadWrite;
  OpenedDatabase opened = openStoreDatabase(path, options);
  return std::unique_ptr<SessionStore>(new SessionStore(std::move(opened), path));
}

void SessionStore::requireSession(sqlite::Database& db, std::int64_t session_id) const {
  auto& st = db.cached("SELECT 1 FROM session WHERE id = ?1");
  st.bind(1, session_id);
  const bool found = st.step();
  st.reset();
  if (!found)
    throw StoreError(StoreErrorKind::kNotFound,
                     path_.string() + ": no session " + std::to_string(session_id));
}

std::int64_t SessionStore::createPatient(const PatientInfo& info) {
  validatePatient(info);
  std::lock_guard lock(mutex_);
  auto& st = db_.cached(
      "INSERT INTO patient (code, name, birth_year, affected_side, notes) VALUES (?1, ?2, ?3, ?4, "
      "?5)");
  st.bind(1, std::string_view(info.code)).bindTextOrNull(2, info.name);
  st.bind(3, info.birth_year ? std::optional<std::int64_t>(*info.birth_year) : std::nullopt);
  st.bind(4, toString(info.affected_side)).bindTextOrNull(5, info.notes);
  try {
    st.run();
  } catch (const StoreError& e) {
    if (e.kind() == StoreErrorKind::kConflict) {
      throw StoreError(StoreErrorKind::kConflict,
                       "a patient with the code '" + info.code + "' exists already");
    }
    throw;
  }
  return db_.lastInsertRowid();
}

std::optional<Patient> SessionStore::findPatient(std::string_view code) {
  std::lock_guard lock(mutex_);
  auto& st = db_.cached(
      "SELECT id, code, name, birth_year, affected_side, notes FROM patient WHERE code = ?1");
  st.bind(1, code);
  if (!st.step()) return std::nullopt;
  Patient p;
  p.id = st.columnInt(0);
  p.info.code = st.columnText(1);
  p.info.name = st.columnText(2);
  if (!st.isNull(3)) p.info.birth_year = static_cast<int>(st.columnInt(3));
  p.info.affected_side = parseAffectedSide(st.columnText(4)).value_or(AffectedSide::kUnknown);
  p.info.notes = st.columnText(5);
  st.reset();
  return p;
}

std::int64_t SessionStore::beginSession(const SessionInfo& info) {
  if (info.therapist.empty()) invalid("a session needs its therapist");
  if (info.device_kind.empty()) invalid("a session needs its device kind (sim or can)");
  if (!(std::isfinite(info.rate_hz) && info.rate_hz > 0.0))
    invalid("the control rate must be positive");
  const std::vector<SessionChannel> channels = makeSessionChannels(info.joint_names);
  std::lock_guard lock(mutex_);
  requireJson(db_, info.profile_json, "profile_json");
  requireJson(db_, info.parameters_json, "parameters_json");
  if (!info.safety_limits_json.empty())
    requireJson(db_, info.safety_limits_json, "safety_limits_json");
  if (!info.profile_sha256.empty() &&
      (info.profile_sha256.size() != 64 ||
       info.profile_sha256.find_first_not_of("0123456789abcdef") != std::string::npos))
    invalid("profile_sha256 must be 64 lower-case hex digits");
  sqlite::Transaction tx(db_);
  {
    auto& st = db_.cached("SELECT 1 FROM patient WHERE id = ?1");
    st.bind(1, info.patient_id);
    const bool found = st.step();
    st.reset();
    if (!found)
      throw StoreError(StoreErrorKind::kNotFound,
                       "no patient with id " + std::to_string(info.patient_id));
  }
  auto& st = db_.cached(
      "INSERT INTO session (patient_id, therapist, started_unix_ns, device_kind, device_name, "
      "profile_name, "
      "profile_json, parameters_json, mode, rate_hz, software_version, profile_sha256, "
      "safety_limits_json) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
  st.bind(1, info.patient_id)
      .bind(2, std::string_view(info.therapist))
      .bind(3, info.started_unix_ns);
  st.bind(4, std::string_view(info.device_kind)).bind(5, std::string_view(info.device_name));
  st.bind(6, std::string_view(info.profile_name)).bind(7, std::string_view(info.profile_json));
  st.bind(8, std::string_view(info.parameters_json))
      .bind(9, std::string_view(info.mode))
      .bind(10, info.rate_hz);
  st.bind(11, kSoftwareVersion)
      .bindTextOrNull(12, info.profile_sha256)
      .bindTextOrNull(13, info.safety_limits_json)
      .run();
  const std::int64_t id = db_.lastInsertRowid();
  auto& ch = db_.cached(
      "INSERT INTO session_channel (session_id, channel_index, name, unit, dtype, description) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  for (const SessionChannel& c : channels) {
    ch.reset();
    ch.bind(1, id).bind(2, static_cast<std::int64_t>(c.index)).bind(3, std::string_view(c.name));
    ch.bind(4, std::string_view(c.unit))
        .bind(5, dtypeName(c.type))
        .bind(6, std::string_view(c.description))
        .run();
  }
  tx.commit();
  return id;
}

void SessionStore::endSession(std::int64_t session_id, EndReason reason,
                              std::int64_t ended_unix_ns) {
  if (reason == EndReason::kCrashed)
    invalid("'crashed' is set by recoverCrashedSessions(), not by endSession()");
  std::lock_guard lock(mutex_);
  if (recording_.count(session_id) != 0) {
    throw StoreError(StoreErrorKind::kConflict,
                     "session " + std::to_string(session_id) +
                         " is still being recorded: stop its recorder first");
  }
  sqlite::Transaction tx(db_);
  auto& q = db_.cached("SELECT end_reason FROM session WHERE id = ?1");
  q.bind(1, session_id);
  if (!q.step())
    throw StoreError(StoreErrorKind::kNotFound,
                     path_.string() + ": no session " + std::to_string(session_id));
  if (!q.isNull(0)) {
    const std::string previous = q.columnText(0);
    q.reset();
    throw StoreError(StoreErrorKind::kConflict, "session " + std::to_string(session_id) +
                                                    " has ended already (" + previous + ")");
  }
  q.reset();
  auto& st = db_.cached("UPDATE session SET end_reason = ?2, ended_unix_ns = ?3 WHERE id = ?1");
  st.bind(1, session_id).bind(2, toString(reason)).bind(3, ended_unix_ns).run();
  tx.commit();
}

void SessionStore::markIncomplete(std::int64_t session_id, std::string_view reason) {
  if (reason.empty()) invalid("an incomplete session needs its reason");
  std::lock_guard lock(mutex_);
  requireSession(db_, session_id);
  auto& st = db_.cached(
      "UPDATE session SET incomplete_reason = coalesce(incomplete_reason, ?2) WHERE id = ?1");
  st.bind(1, session_id).bind(2, reason).run();
}

std::int64_t SessionStore::logEvent(std::int64_t session_id, const SessionEvent& event) {
  std::lock_guard lock(mutex_);
  requireSession(db_, session_id);
  return insertEvent(db_, session_id, event);
}

std::int64_t SessionStore::logFault(std::int64_t session_id, const SessionEvent& event,
                                    std::span<const TelemetrySample> black_box) {
  if (event.kind != EventKind::kFault) invalid("a black box comes with a fault event");
  if (black_box.size() > kMaxStoredSamples) {
    invalid("a black box holds at most " + std::to_string(kMaxStoredSamples) + " samples, not " +
            std::to_string(black_box.size()));
  }
  std::lock_guard lock(mutex_);
  const std::vector<SessionChannel> channels = readSessionChannels(db_, session_id);
  ColumnEncoder encoder;
  EncodedChunk encoded;
  encodeSamples(black_box, channels, encoder, encoded);
  sqlite::Transaction tx(db_);
  const std::int64_t event_id = insertEvent(db_, session_id, event);
  auto& st =
      db_.cached("INSERT INTO black_box (session_id, event_id, sample_count) VALUES (?1, ?2, ?3)");
  st.bind(1, session_id)
      .bind(2, event_id)
      .bind(3, static_cast<std::int64_t>(black_box.size()))
      .run();
  writeBlackBoxColumns(db_, db_.lastInsertRowid(), encoded);
  tx.commit();
  return event_id;
}

std::int64_t SessionStore::logParameterChange(std::int64_t session_id,
                                              const ParameterChange& change) {
  if (change.name.empty()) invalid("a parameter change needs the parameter's name");
  std::lock_guard lock(mutex_);
  requireSession(db_, session_id);
  requireJson(db_, change.new_value_json, "new_value_json");
  if (!change.old_value_json.empty()) requireJson(db_, change.old_value_json, "old_value_json");
  auto& st = db_.cached(
      "INSERT INTO parameter_change (session_id, t_ns, name, old_value, new_value, actor, "
      "actor_name) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  st.bind(1, session_id).bind(2, change.t_ns).bind(3, std::string_view(change.name));
  st.bindTextOrNull(4, change.old_value_json).bind(5, std::string_view(change.new_value_json));
  bindActor(st, 6, change.actor, change.actor_name);
  st.run();
  return db_.lastInsertRowid();
}

std::vector<std::int64_t> SessionStore::recoverCrashedSessions() {
  std::lock_guard lock(mutex_);
  sqlite::Transaction tx(db_);
  std::vector<std::int64_t> open;
  {
    auto& st = db_.cached("SELECT id FROM session WHERE end_reason IS NULL ORDER BY id");
    while (st.step()) {
      if (recording_.count(st.columnInt(0)) == 0) open.push_back(st.columnInt(0));
    }
    st.reset();
  }
  auto& update = db_.cached(
      "UPDATE session SET end_reason = 'crashed', "
      "ended_unix_ns = started_unix_ns + coalesce((SELECT max(t_last_ns) FROM sample_chunk WHERE "
      "session_id = ?1), 0), "
      "samples_written = coalesce((SELECT sum(sample_count) FROM sample_chunk WHERE session_id = "
      "?1), 0), "
      "incomplete_reason = coalesce(incomplete_reason, ?2) WHERE id = ?1");
  for (const std::int64_t id : open) {
    update.reset();
    update.bind(1, id)
        .bind(2, std::string_view(
                     "the application ended without closing the session (crash or power loss); "
                     "the samples up to its last commit are kept"))
        .run();
  }
  tx.commit();
  return open;
}

std::vector<SessionChannel> SessionStore::sessionChannels(std::int64_t session_id) {
  std::lock_guard lock(mutex_);
  return readSessionChannels(db_, session_id);
}

void SessionStore::beginRecording(std::int64_t session_id) {
  std::lock_guard lock(mutex_);
  auto& st = db_.cached("SELECT end_reason FROM session WHERE id = ?1");
  st.bind(1, session_id);
  if (!st.step())
    throw StoreError(StoreErrorKind::kNotFound,
                     path_.string() + ": no session " + std::to_string(session_id));
  const bool ended = !st.isNull(0);
  st.reset();
  if (ended)
    throw StoreError(StoreErrorKind::kConflict, "session " + std::to_string(session_id) +
                                                    " has ended: it cannot be recorded into");
  if (!recording_.insert(session_id).second) {
    throw StoreError(StoreErrorKind::kConflict,
                     "session " + std::to_string(session_id) + " has a recorder already");
  }
}

void SessionStore::endRecording(std::int64_t session_id) noexcept {
  std::lock_guard lock(mutex_);
  recording_.erase(session_id);
}

std::int64_t SessionStore::saveArmCalibration(const ArmCalibration& c) {
  validateArmModel(c.model);
  std::lock_guard lock(mutex_);
  requireJson(db_, c.result_json, "result_json");
  requireSession(db_, c.session_id);
  auto& owner = db_.cached("SELECT patient_id FROM session WHERE id = ?1");
  owner.bind(1, c.session_id);
  owner.step();
  const std::int64_t session_patient = owner.columnInt(0);
  owner.reset();
  if (session_patient != c.patient_id) {
    invalid("session " + std::to_string(c.session_id) + " is not patient " +
            std::to_string(c.patient_id) + "'s: a calibration belongs to the patient it moved");
  }
  auto& st = db_.cached(
      "INSERT INTO arm_calibration (patient_id, session_id, created_unix_ns, inertia_kgm2, "
      "mass_com_x_kgm, mass_com_y_kgm, viscous_friction_nms, coulomb_friction_nm, result_json) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  st.bind(1, c.patient_id).bind(2, c.session_id).bind(3, c.created_unix_ns);
  st.bind(4, c.model.inertia_kgm2).bind(5, c.model.mass_com_x_kgm).bind(6, c.model.mass_com_y_kgm);
  st.bind(7, c.model.viscous_friction_nms).bind(8, c.model.coulomb_friction_nm);
  st.bind(9, std::string_view(c.result_json));
  st.run();
  return db_.lastInsertRowid();
}

std::optional<ArmCalibration> SessionStore::latestArmCalibration(std::int64_t patient_id) {
  std::lock_guard lock(mutex_);
  auto& st = db_.cached(
      "SELECT id, session_id, created_unix_ns, inertia_kgm2, mass_com_x_kgm, mass_com_y_kgm, "
      "viscous_friction_nms, coulomb_friction_nm, result_json FROM arm_calibration "
      "WHERE patient_id = ?1 ORDER BY created_unix_ns DESC, id DESC LIMIT 1");
  st.bind(1, patient_id);
  if (!st.step()) return std::nullopt;
  ArmCalibration c;
  c.id = st.columnInt(0);
  c.patient_id = patient_id;
  c.session_id = st.columnInt(1);
  c.created_unix_ns = st.columnInt(2);
  c.model = {st.columnDouble(3), st.columnDouble(4), st.columnDouble(5), st.columnDouble(6),
             st.columnDouble(7)};
  c.result_json = st.columnText(8);
  st.reset();
  return c;
}

}  // namespace hybridarm::core
