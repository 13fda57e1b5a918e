# The session store's tests (issue #5). The crash tests run a child process of their own.
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)

# python3 with numpy and zstandard runs the reader snippet of docs/storage.md; the first
# interpreter that has both wins (a pyenv shim on PATH may lack them while /usr/bin/python3 has
# python3-numpy and python3-zstandard).
set(HYBRIDARM_PYTHON3 "")
find_program(HYBRIDARM_PYTHON3_ON_PATH NAMES python3)
foreach(candidate ${HYBRIDARM_PYTHON3_ON_PATH} /usr/bin/python3)
  if(NOT HYBRIDARM_PYTHON3 AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import numpy, zstandard" RESULT_VARIABLE numpy_rc OUTPUT_QUIET ERROR_QUIET)
    if(numpy_rc EQUAL 0)
      set(HYBRIDARM_PYTHON3 "${candidate}")
    endif()
  endif()
endforeach()
if(NOT HYBRIDARM_PYTHON3)
  message(STATUS "store tests: no python3 with numpy and zstandard; the docs' reader snippet test will be skipped")
endif()

# python3 with h5py and numpy checks the HDF5 export against the CSV export (#18).
set(HYBRIDARM_PYTHON3_H5PY "")
foreach(candidate ${HYBRIDARM_PYTHON3_ON_PATH} /usr/bin/python3)
  if(NOT HYBRIDARM_PYTHON3_H5PY AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import numpy, h5py" RESULT_VARIABLE h5py_rc OUTPUT_QUIET ERROR_QUIET)
    if(h5py_rc EQUAL 0)
      set(HYBRIDARM_PYTHON3_H5PY "${candidate}")
    endif()
  endif()
endforeach()
if(NOT HYBRIDARM_PYTHON3_H5PY)
  message(STATUS "store tests: no python3 with h5py; the HDF5 export's h5py check will be skipped")
endif()

hybridarm_add_test(NAME core_store_hdf5_test LABELS "unit;core"
  SOURCES hdf5_export_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  LIBS hybridarm_store_hdf5 hybridarm_hdf5_c hybridarm_store_testing)
target_compile_definitions(core_store_hdf5_test PRIVATE
  HYBRIDARM_PYTHON3_H5PY="${HYBRIDARM_PYTHON3_H5PY}")

hybridarm_add_test(NAME core_store_test LABELS "unit;core;threads"
  SOURCES sample_codec_test.cpp zlib_fixture_test.cpp chunk_encoder_test.cpp wal_checkpointer_test.cpp
          channels_test.cpp store_open_test.cpp session_store_test.cpp
          recorder_test.cpp session_review_test.cpp csv_export_test.cpp session_events_test.cpp
          file_permissions_test.cpp
          ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  LIBS hybridarm_store hybridarm_store_testing SQLite::SQLite3 ZLIB::ZLIB)
target_compile_definitions(core_store_test PRIVATE HYBRIDARM_PYTHON3="${HYBRIDARM_PYTHON3}")

add_executable(store_test_child store_test_child.cpp)
target_link_libraries(store_test_child PRIVATE hybridarm_store hybridarm_store_testing SQLite::SQLite3
                      hybridarm_warnings)

hybridarm_add_test(NAME core_store_crash_test LABELS "integration;core"
  SOURCES crash_test.cpp
  LIBS hybridarm_store hybridarm_store_testing SQLite::SQLite3)
target_compile_definitions(core_store_crash_test PRIVATE
  HYBRIDARM_STORE_TEST_CHILD="$<TARGET_FILE:store_test_child>")
add_dependencies(core_store_crash_test store_test_child)

if(TARGET hybridarm-cli)
  hybridarm_add_test(NAME core_store_cli_test LABELS "integration;core"
    SOURCES sessions_cli_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
    LIBS hybridarm_store)
  target_compile_definitions(core_store_cli_test PRIVATE HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>")
  add_dependencies(core_store_cli_test hybridarm-cli)
endif()

# #17: a patient's progress, with sessions run on the simulation clock by the session service.
if(TARGET hybridarm_app_session)
  hybridarm_add_test(NAME core_store_progress_test LABELS "unit;core"
    SOURCES patient_progress_test.cpp
    LIBS hybridarm_store hybridarm_app_session)
endif()
