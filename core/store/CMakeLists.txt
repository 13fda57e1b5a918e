# hybridarm_store: sessions in SQLite (issue #5): the schema and its migrations, the recorder that
# drains the loop's telemetry ring, the review queries, the CSV export, and SessionRecording
# (one session's record: events, parameter changes, faults with their black box) shared by the GUI
# and the CLI. The sqlite3 C API, libzstd (the columns' byte planes) and zlib (reads the
# deflate columns of databases written before #18) only: no Qt. Layout and figures:
# docs/storage.md.
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(Threads REQUIRED)

add_library(hybridarm_store STATIC
  sqlite_db.cpp
  schema.cpp
  schema_check.cpp
  database_open.cpp
  store_types.cpp
  channels.cpp
  column_transforms.cpp
  sample_codec.cpp
  sample_chunk.cpp
  chunk_encoder.cpp
  session_store.cpp
  recorder.cpp
  wal_checkpointer.cpp
  session_review.cpp
  sample_reader.cpp
  csv_export.cpp
  file_permissions.cpp
  session_recording.cpp
  recorded_motion.cpp
  session_figures.cpp
  patient_progress.cpp
  session_report.cpp
)
add_library(hybridarm::store ALIAS hybridarm_store)
target_link_libraries(hybridarm_store
  PUBLIC hybridarm_core hybridarm_rt hybridarm_safety
  PRIVATE SQLite::SQLite3 ZLIB::ZLIB PkgConfig::ZSTD Threads::Threads hybridarm_warnings)

# Deterministic synthetic telemetry for the store's tests, benchmarks and the kill-test child.
# Not linked into any executable that ships.
add_library(hybridarm_store_testing STATIC testing/synthetic_telemetry.cpp)
target_link_libraries(hybridarm_store_testing PUBLIC hybridarm_store PRIVATE hybridarm_warnings)

# The HDF5 export (#18): its own target, so that only what exports (the CLI, its tests) links
# libhdf5. The HDF5 C API only; FindHDF5 compiles a C probe, hence the C language here.
# hybridarm_hdf5_c carries what FindHDF5 found, for the export and for the tests that read back.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(hybridarm_hdf5_c INTERFACE)
target_include_directories(hybridarm_hdf5_c SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(hybridarm_hdf5_c INTERFACE ${HDF5_C_DEFINITIONS})
target_link_libraries(hybridarm_hdf5_c INTERFACE ${HDF5_C_LIBRARIES})
add_library(hybridarm_store_hdf5 STATIC hdf5_export.cpp)
target_link_libraries(hybridarm_store_hdf5
  PUBLIC hybridarm_store
  PRIVATE hybridarm_hdf5_c hybridarm_warnings)
