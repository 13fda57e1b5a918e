# hybridarm_core: models, profile, analysis. C++20 + Eigen only: no Qt, no CAN, no SQLite.

# The default profile is compiled in so that every executable has it, whatever the install layout.
set(HYBRIDARM_DEFAULT_PROFILE ${PROJECT_SOURCE_DIR}/resources/profiles/paper-j2.json)
file(READ ${HYBRIDARM_DEFAULT_PROFILE} HYBRIDARM_DEFAULT_PROFILE_TEXT)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)
configure_file(profile/default_profile.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_profile.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HYBRIDARM_DEFAULT_PROFILE})

add_library(hybridarm_core STATIC
  model/pam_bundle.cpp
  model/pneumatic_drive.cpp
  model/drive_train.cpp
  model/load.cpp
  model/joint_model.cpp
  profile/device_profile.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_profile.cpp
  analysis/arm_identification.cpp
  analysis/imposed_motion.cpp
  analysis/reproduction.cpp
  analysis/sweep.cpp
  analysis/summary_figures.cpp
)
add_library(hybridarm::core ALIAS hybridarm_core)
target_include_directories(hybridarm_core PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_features(hybridarm_core PUBLIC cxx_std_20)
target_link_libraries(hybridarm_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE hybridarm_warnings)

# The real-time loop (core/rt), the controller (core/control), the supervisor (core/safety), the
# session store (core/store, SQLite) and the session service (core/session) are targets of their
# own so the models stay pure.
foreach(part rt safety control store session)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
