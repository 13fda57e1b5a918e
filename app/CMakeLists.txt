# The executables: wiring only. Objects are built in main() and passed by constructor.
add_subdirectory(session)
if(NOT HYBRIDARM_BUILD_UI AND NOT HYBRIDARM_BUILD_CLI)
  return()
endif()

add_library(hybridarm_app_common STATIC common/profile_option.cpp)
target_include_directories(hybridarm_app_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_app_common PUBLIC hybridarm_core Qt6::Core PRIVATE hybridarm_warnings)

if(HYBRIDARM_BUILD_CLI)
  add_executable(hybridarm-cli
    cli/main.cpp
    cli/reproduce_command.cpp
    cli/sweep_command.cpp
    cli/balance_command.cpp
    cli/run_command.cpp
    cli/sessions_command.cpp
    cli/can_command.cpp
  )
  # The CAN tools' headers have members called `signals` (DBC signals): no Qt keyword macros there.
  set_source_files_properties(cli/can_command.cpp PROPERTIES COMPILE_DEFINITIONS QT_NO_KEYWORDS)
  # Qt Core for the command line; Widgets only through hybridarm_figures, for `reproduce`.
  target_link_libraries(hybridarm-cli PRIVATE hybridarm_figures hybridarm_app_common
                        hybridarm_app_session hybridarm_store hybridarm_warnings)
  install(TARGETS hybridarm-cli RUNTIME DESTINATION bin)
endif()

if(NOT HYBRIDARM_BUILD_UI)
  return()
endif()

# The GUI's composition (the objects main() wires) is a library so that the UI tests and
# benchmarks build exactly what the application runs.
add_library(hybridarm_gui STATIC gui/gui_app.cpp)
target_include_directories(hybridarm_gui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_gui PUBLIC hybridarm_ui hybridarm_app_session PRIVATE hybridarm_warnings)

add_executable(hybridarm gui/main.cpp gui/hybridarm.qrc)
set_target_properties(hybridarm PROPERTIES AUTORCC ON)
target_link_libraries(hybridarm PRIVATE hybridarm_gui hybridarm_app_common hybridarm_warnings)
install(FILES ${PROJECT_SOURCE_DIR}/resources/hybridarm.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/hybridarm.svg DESTINATION share/icons/hicolor/scalable/apps)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/hybridarm.png DESTINATION share/icons/hicolor/256x256/apps)

install(TARGETS hybridarm RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/resources/profiles/paper-j2.json DESTINATION share/hybridarm/profiles)
