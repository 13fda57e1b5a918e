# UI tests. Widgets are tested with QtTest on the offscreen platform (QT_QPA_PLATFORM=offscreen);
# the data structures without widgets with GoogleTest. Screenshots go to
# ${PROJECT_BINARY_DIR}/test-artifacts for review.
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
set(HYBRIDARM_TEST_ARTIFACTS ${PROJECT_BINARY_DIR}/test-artifacts)

# hybridarm_add_qt_test(NAME <name> SOURCES <files...> LIBS <targets...>)
function(hybridarm_add_qt_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES AUTOMOC ON)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Qt6::Test hybridarm_warnings)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${T_NAME} PRIVATE HYBRIDARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             HYBRIDARM_TEST_ARTIFACTS="${HYBRIDARM_TEST_ARTIFACTS}")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "ui" ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
endfunction()

hybridarm_add_test(NAME ui_model_test LABELS "unit;ui"
  SOURCES live_trace_buffer_test.cpp controller_defaults_test.cpp
  LIBS hybridarm_ui)

hybridarm_add_qt_test(NAME ui_parameters_panel_test SOURCES parameters_panel_test.cpp LIBS hybridarm_ui)

hybridarm_add_qt_test(NAME ui_therapist_session_test
  SOURCES therapist_session_test.cpp session_driver.cpp stored_session.cpp LIBS hybridarm_gui)

# #16: the profile in force and its confirmation, the settings' ranges, closing during a session.
hybridarm_add_qt_test(NAME ui_main_window_test SOURCES main_window_test.cpp session_driver.cpp
  LIBS hybridarm_gui hybridarm_store nlohmann_json::nlohmann_json)
# #17: every pixel column of the review plot is the min..max of its samples; the review, the list
# and the CLI show one duration and the same figures for a session.
hybridarm_add_qt_test(NAME ui_review_test SOURCES review_test.cpp
  LIBS hybridarm_gui hybridarm_test_support)
target_compile_definitions(ui_review_test PRIVATE HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>")
add_dependencies(ui_review_test hybridarm-cli)

hybridarm_add_qt_test(NAME ui_quick_start_test SOURCES quick_start_test.cpp session_driver.cpp
  LIBS hybridarm_gui)

# #15: the same session through the GUI's adapter and the CLI's executable, the same record.
hybridarm_add_qt_test(NAME ui_session_adapters_test SOURCES session_adapters_test.cpp
  LIBS hybridarm_gui hybridarm_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(ui_session_adapters_test PRIVATE HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>")
add_dependencies(ui_session_adapters_test hybridarm-cli)

# #19: docs/images holds the screenshots the quick start's test takes, copied by
# scripts/update-doc-images.py; the check fails when they are missing, of another size, not shown
# by the docs, or not that test's.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set_tests_properties(ui_quick_start_test PROPERTIES FIXTURES_SETUP doc_screenshots)
add_test(NAME docs_images_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/update-doc-images.py --check
                 --build ${PROJECT_BINARY_DIR})
set_tests_properties(docs_images_test PROPERTIES LABELS "ui;docs" FIXTURES_REQUIRED doc_screenshots
                     TIMEOUT 60)

# #17: a patient's progress: the table's rows, the trend's points and the overlay's min/max per
# bucket against the raw samples; test-artifacts/progress-view.png.
hybridarm_add_qt_test(NAME ui_progress_test SOURCES progress_test.cpp LIBS hybridarm_gui)

# #17: the session report and the CLI's plots, read back with poppler's pdftotext and pdftoppm
# (Debian poppler-utils, installer/setup.sh) and compared with `sessions show` and the raw samples.
find_program(HYBRIDARM_PDFTOTEXT pdftotext)
find_program(HYBRIDARM_PDFTOPPM pdftoppm)
if(NOT HYBRIDARM_PDFTOTEXT OR NOT HYBRIDARM_PDFTOPPM)
  message(STATUS "ui tests: no pdftotext/pdftoppm (poppler-utils); the report test will be skipped")
  set(HYBRIDARM_PDFTOTEXT "")
  set(HYBRIDARM_PDFTOPPM "")
endif()
hybridarm_add_qt_test(NAME ui_session_report_test SOURCES session_report_test.cpp
  LIBS hybridarm_gui hybridarm_test_support)
target_compile_definitions(ui_session_report_test PRIVATE HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>"
  HYBRIDARM_PDFTOTEXT="${HYBRIDARM_PDFTOTEXT}" HYBRIDARM_PDFTOPPM="${HYBRIDARM_PDFTOPPM}")
add_dependencies(ui_session_report_test hybridarm-cli)
