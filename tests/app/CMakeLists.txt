add_library(hybridarm_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp)
target_include_directories(hybridarm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_test_support PRIVATE hybridarm_warnings)

hybridarm_add_test(NAME app_cli_test LABELS "integration;app"
  SOURCES cli_reproduce_test.cpp cli_sweep_test.cpp cli_balance_test.cpp cli_run_test.cpp cli_can_test.cpp executables_test.cpp
          cli_identify_test.cpp cli_calibrate_test.cpp
  LIBS hybridarm_core hybridarm_control hybridarm_can hybridarm_app_session hybridarm_test_support
       nlohmann_json::nlohmann_json)
target_compile_definitions(app_cli_test PRIVATE HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>")
add_dependencies(app_cli_test hybridarm-cli)

if(HYBRIDARM_BUILD_UI)
  hybridarm_add_test(NAME app_gui_test LABELS "integration;app;ui"
    SOURCES gui_executables_test.cpp
    LIBS hybridarm_core hybridarm_store hybridarm_test_support)
  target_compile_definitions(app_gui_test PRIVATE
    HYBRIDARM_CLI="$<TARGET_FILE:hybridarm-cli>" HYBRIDARM_GUI="$<TARGET_FILE:hybridarm>")
  add_dependencies(app_gui_test hybridarm-cli hybridarm)
endif()
