# The executables: wiring only. Objects are built in main() and passed by constructor.
add_subdirectory(session)
if(NOT HYBRIDARM_BUILD_UI)
  return()
endif()

add_library(hybridarm_app_common STATIC common/profile_option.cpp)
target_include_directories(hybridarm_app_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_app_common PUBLIC hybridarm_core Qt6::Core PRIVATE hybridarm_warnings)

add_executable(hybridarm gui/main.cpp)
target_link_libraries(hybridarm PRIVATE hybridarm_ui hybridarm_app_common hybridarm_warnings)

add_executable(hybridarm-cli
  cli/main.cpp
  cli/reproduce_command.cpp
  cli/sweep_command.cpp
  cli/balance_command.cpp
  cli/run_command.cpp
  cli/sessions_command.cpp
)
target_link_libraries(hybridarm-cli PRIVATE hybridarm_ui hybridarm_app_common hybridarm_session hybridarm_store
                      hybridarm_warnings)

install(TARGETS hybridarm hybridarm-cli RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/resources/profiles/paper-j2.json DESTINATION share/hybridarm/profiles)
