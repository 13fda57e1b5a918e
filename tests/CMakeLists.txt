# hybridarm_add_test(NAME <name> LABELS <labels...> SOURCES <files...> LIBS <targets...>)
function(hybridarm_add_test)
  cmake_parse_arguments(T "" "NAME" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hybridarm_warnings)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${T_NAME} PRIVATE HYBRIDARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             HYBRIDARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One CTest test per binary: GoogleTest reports each case in the output, and CTest properties
  # (labels, environment, timeout) apply plainly.
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                       TIMEOUT 300)
  # Label "threads": the tests whose code runs threads of its own; the tsan preset builds and runs
  # these only (target hybridarm_thread_tests).
  if("threads" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY HYBRIDARM_THREAD_TEST_TARGETS ${T_NAME})
  endif()
endfunction()

add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/device/CMakeLists.txt)
  add_subdirectory(device)
endif()
add_subdirectory(integration)
if(HYBRIDARM_BUILD_CLI)
  add_subdirectory(app)
endif()
if(HYBRIDARM_BUILD_UI)
  add_subdirectory(ui)
endif()

get_property(thread_tests GLOBAL PROPERTY HYBRIDARM_THREAD_TEST_TARGETS)
add_custom_target(hybridarm_thread_tests DEPENDS ${thread_tests})

# docs/safety.md names the test of every hazard; each named test must exist (#16).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME safety_traceability_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-safety-traceability.py
                 ${PROJECT_SOURCE_DIR}/docs/safety.md ${PROJECT_BINARY_DIR})
set_tests_properties(safety_traceability_test PROPERTIES LABELS "docs" TIMEOUT 300)
