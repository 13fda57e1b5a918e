# hybridarm_session: the session service (#15): one therapy session from one request, for the GUI
# and the CLI alike: safety limits by the device's named rule, the control period from the
# profile, the handler and the loop behind the facade, the record with the limits in force and
# the profile's hash, and the event pump that records supervisor events on a thread of its own.
# The plants come from a PlantFactory the application provides (app/session): core knows no
# device. No Qt. docs/architecture.md draws a session's path.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMD REQUIRED IMPORTED_TARGET libmd)

add_library(hybridarm_session STATIC
  session_request.cpp
  device_safety_rules.cpp
  event_pump.cpp
  session_record.cpp
  plant_truth.cpp
  arm_calibration.cpp
  therapy_session.cpp
)
add_library(hybridarm::session ALIAS hybridarm_session)
target_link_libraries(hybridarm_session
  PUBLIC hybridarm_control hybridarm_store nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::LIBMD hybridarm_warnings)
