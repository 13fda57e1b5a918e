# The executables: wiring only. Objects are built in main() and passed by constructor.
include(GNUInstallDirs)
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
    cli/progress_command.cpp
    cli/figure_commands.cpp
    cli/can_command.cpp
    cli/identify_command.cpp
    cli/run_support.cpp
    cli/calibrate_command.cpp
  )
  # The CAN tools' headers have members called `signals` (DBC signals): no Qt keyword macros there.
  set_source_files_properties(cli/can_command.cpp PROPERTIES COMPILE_DEFINITIONS QT_NO_KEYWORDS)
  # Qt Core for the command line; Widgets only through hybridarm_figures, for `reproduce`.
  target_link_libraries(hybridarm-cli PRIVATE hybridarm_figures hybridarm_app_common
                        hybridarm_app_session hybridarm_store hybridarm_store_hdf5 hybridarm_warnings)
  install(TARGETS hybridarm-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(NOT HYBRIDARM_BUILD_UI)
  return()
endif()

# The GUI's composition (the objects main() wires) is a library so that the UI tests and
# benchmarks build exactly what the application runs.
add_library(hybridarm_gui STATIC gui/gui_app.cpp gui/stop_signals.cpp)
target_include_directories(hybridarm_gui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_gui PUBLIC hybridarm_ui hybridarm_app_session PRIVATE hybridarm_warnings)

# The icon in the hicolor sizes, rendered from the one SVG at build time: the window icon and the
# package's icons cannot drift from it.
find_program(HYBRIDARM_RSVG_CONVERT rsvg-convert)
if(NOT HYBRIDARM_RSVG_CONVERT)
  message(FATAL_ERROR "rsvg-convert renders the application's icon (Debian package librsvg2-bin; "
                      "installer/setup.sh installs it)")
endif()
set(icon_svg ${PROJECT_SOURCE_DIR}/resources/icons/hybridarm.svg)
set(icon_pngs)
foreach(size ${HYBRIDARM_ICON_SIZES})
  set(png ${HYBRIDARM_ICON_DIR}/hicolor/${size}x${size}/apps/hybridarm.png)
  add_custom_command(OUTPUT ${png}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HYBRIDARM_ICON_DIR}/hicolor/${size}x${size}/apps
    COMMAND ${HYBRIDARM_RSVG_CONVERT} --width=${size} --height=${size} --output=${png} ${icon_svg}
    DEPENDS ${icon_svg}
    VERBATIM)
  list(APPEND icon_pngs ${png})
endforeach()
add_custom_target(hybridarm_icons ALL DEPENDS ${icon_pngs})

add_executable(hybridarm gui/main.cpp)
qt_add_resources(hybridarm hybridarm_window_icon PREFIX /icons
                 BASE ${HYBRIDARM_ICON_DIR}/hicolor/256x256/apps
                 FILES ${HYBRIDARM_ICON_DIR}/hicolor/256x256/apps/hybridarm.png)
add_dependencies(hybridarm hybridarm_icons)
target_compile_definitions(hybridarm PRIVATE HYBRIDARM_APP_ID="${HYBRIDARM_APP_ID}")
target_link_libraries(hybridarm PRIVATE hybridarm_gui hybridarm_app_common hybridarm_warnings)
install(TARGETS hybridarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
