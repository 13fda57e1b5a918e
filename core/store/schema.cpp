#include "core/store/schema.h"

#include <array>
#include <string>

namespace hybridarm::core {
namespace {

// Plain (not STRICT) tables so that any SQLite 3.9+ — a researcher's Python included — reads the
// file; the store binds every value with its type, and CHECKs guard the enumerations.
// Samples are column chunks: one row per (session, channel, chunk of up to kDefaultChunkSamples
// cycles) holding that channel's values encoded by core/store/sample_codec.h. Why: docs/storage.md.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE patient (
  id            INTEGER PRIMARY KEY,
  code          TEXT NOT NULL UNIQUE CHECK (length(code) BETWEEN 1 AND 64),
  name          TEXT,
  birth_year    INTEGER CHECK (birth_year IS NULL OR birth_year BETWEEN 1900 AND 2200),
  affected_side TEXT NOT NULL CHECK (affected_side IN ('left', 'right', 'both', 'unknown')),
  notes         TEXT
);

CREATE TABLE session (
  id                INTEGER PRIMARY KEY,
  patient_id        INTEGER NOT NULL REFERENCES patient(id),
  therapist         TEXT NOT NULL,
  started_unix_ns   INTEGER NOT NULL,
  ended_unix_ns     INTEGER,
  device_kind       TEXT NOT NULL,
  device_name       TEXT NOT NULL,
  profile_name      TEXT NOT NULL,
  profile_json      TEXT NOT NULL CHECK (json_valid(profile_json)),
  parameters_json   TEXT NOT NULL CHECK (json_valid(parameters_json)),
  mode              TEXT NOT NULL,
  rate_hz           REAL NOT NULL CHECK (rate_hz > 0),
  software_version  TEXT NOT NULL,
  end_reason        TEXT CHECK (end_reason IN ('completed', 'stopped', 'fault', 'crashed')),
  incomplete_reason TEXT,
  samples_written   INTEGER NOT NULL DEFAULT 0,
  samples_dropped   INTEGER NOT NULL DEFAULT 0,
  samples_lost      INTEGER NOT NULL DEFAULT 0,
  CHECK ((end_reason IS NULL) = (ended_unix_ns IS NULL))
);
CREATE INDEX session_by_patient ON session(patient_id, started_unix_ns);
CREATE INDEX session_by_start ON session(started_unix_ns);

CREATE TABLE session_channel (
  session_id    INTEGER NOT NULL REFERENCES session(id),
  channel_index INTEGER NOT NULL,
  name          TEXT NOT NULL,
  unit          TEXT NOT NULL,
  dtype         TEXT NOT NULL CHECK (dtype IN ('f8', 'i8', 'u8')),
  description   TEXT NOT NULL,
  PRIMARY KEY (session_id, channel_index),
  UNIQUE (session_id, name)
) WITHOUT ROWID;

CREATE TABLE sample_chunk (
  session_id   INTEGER NOT NULL REFERENCES session(id),
  chunk_index  INTEGER NOT NULL,
  first_cycle  INTEGER NOT NULL,
  sample_count INTEGER NOT NULL CHECK (sample_count > 0),
  t_first_ns   INTEGER NOT NULL,
  t_last_ns    INTEGER NOT NULL,
  PRIMARY KEY (session_id, chunk_index)
) WITHOUT ROWID;

CREATE TABLE chunk_column (
  id            INTEGER PRIMARY KEY,
  session_id    INTEGER NOT NULL,
  channel_index INTEGER NOT NULL,
  chunk_index   INTEGER NOT NULL,
  vmin          REAL,
  vmax          REAL,
  data          BLOB NOT NULL,
  UNIQUE (session_id, channel_index, chunk_index),
  FOREIGN KEY (session_id, chunk_index) REFERENCES sample_chunk(session_id, chunk_index),
  FOREIGN KEY (session_id, channel_index) REFERENCES session_channel(session_id, channel_index)
);

CREATE TABLE event (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES session(id),
  t_ns       INTEGER NOT NULL,
  kind       TEXT NOT NULL
             CHECK (kind IN ('mode_switch', 'limit_hit', 'fault', 'emergency_stop', 'note')),
  code       INTEGER,
  text       TEXT NOT NULL,
  actor      TEXT NOT NULL CHECK (actor IN ('therapist', 'supervisor', 'controller', 'system')),
  actor_name TEXT
);
CREATE INDEX event_by_time ON event(session_id, t_ns, id);

CREATE TABLE parameter_change (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES session(id),
  t_ns       INTEGER NOT NULL,
  name       TEXT NOT NULL CHECK (length(name) > 0),
  old_value  TEXT CHECK (old_value IS NULL OR json_valid(old_value)),
  new_value  TEXT NOT NULL CHECK (json_valid(new_value)),
  actor      TEXT NOT NULL CHECK (actor IN ('therapist', 'supervisor', 'controller', 'system')),
  actor_name TEXT
);
CREATE INDEX parameter_change_by_time ON parameter_change(session_id, t_ns, id);

CREATE TABLE black_box (
  id           INTEGER PRIMARY KEY,
  session_id   INTEGER NOT NULL REFERENCES session(id),
  event_id     INTEGER NOT NULL UNIQUE REFERENCES event(id),
  sample_count INTEGER NOT NULL CHECK (sample_count >= 0)
);

CREATE TABLE black_box_column (
  black_box_id  INTEGER NOT NULL REFERENCES black_box(id),
  channel_index INTEGER NOT NULL,
  data          BLOB NOT NULL,
  PRIMARY KEY (black_box_id, channel_index)
);
)sql";

// #15: the record says which limits were in force and which profile text it ran with. NULL for
// sessions recorded before.
constexpr const char* kSchemaV2 = R"sql(
ALTER TABLE session ADD COLUMN profile_sha256 TEXT
  CHECK (profile_sha256 IS NULL OR (length(profile_sha256) = 64 AND profile_sha256 NOT GLOB '*[^0-9a-f]*'));
ALTER TABLE session ADD COLUMN safety_limits_json TEXT
  CHECK (safety_limits_json IS NULL OR json_valid(safety_limits_json));
)sql";

// #20: a patient's arm calibrations, each with the session whose motion it was identified from.
// The controller of that patient's later sessions models the arm and the joint's friction by the
// latest one (docs/control.md "Calibrating the arm").
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE arm_calibration (
  id                   INTEGER PRIMARY KEY,
  patient_id           INTEGER NOT NULL REFERENCES patient(id),
  session_id           INTEGER NOT NULL REFERENCES session(id),
  created_unix_ns      INTEGER NOT NULL,
  inertia_kgm2         REAL NOT NULL CHECK (inertia_kgm2 > 0),
  mass_com_x_kgm       REAL NOT NULL,
  mass_com_y_kgm       REAL NOT NULL,
  viscous_friction_nms REAL NOT NULL CHECK (viscous_friction_nms >= 0),
  coulomb_friction_nm  REAL NOT NULL CHECK (coulomb_friction_nm >= 0),
  result_json          TEXT NOT NULL CHECK (json_valid(result_json))
);
CREATE INDEX arm_calibration_by_patient ON arm_calibration(patient_id, created_unix_ns, id);
)sql";

constexpr std::array kMigrations{Migration{1, kSchemaV1}, Migration{2, kSchemaV2},
                                 Migration{3, kSchemaV3}};
static_assert(kMigrations.back().version == kSchemaVersion);

}  // namespace

std::span<const Migration> schemaMigrations() noexcept { return kMigrations; }

void applyMigrations(sqlite::Database& db, std::span<const Migration> migrations) {
  auto version = static_cast<std::int32_t>(db.queryInt("PRAGMA user_version"));
  for (const Migration& m : migrations) {
    if (m.version <= version) continue;
    if (m.version != version + 1) {
      throw StoreError(StoreErrorKind::kDatabase,
                       db.path() + ": no migration from schema version " + std::to_string(version) +
                           " to " + std::to_string(version + 1));
    }
    db.exec(m.sql);
    // PRAGMAs take no bound parameters; the values are the store's own integer constants.
    db.exec(("PRAGMA user_version = " + std::to_string(m.version)).c_str());
    version = m.version;
  }
  if (db.queryInt("PRAGMA application_id") != kApplicationId) {
    db.exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
  }
}

}  // namespace hybridarm::core
