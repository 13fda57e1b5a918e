# hybridarm_app_session: the application's side of the session service (core/session): the plant
# factory for the three devices (the simulation, the emulated CAN bus, the real one) and the CLI's
# run request. No Qt, so the acceptance tests and the sanitizer builds use it too.
add_library(hybridarm_app_session STATIC device_plant_factory.cpp run_request.cpp)
target_include_directories(hybridarm_app_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_app_session
  PUBLIC hybridarm_session hybridarm_device_sim hybridarm_can_emulation
  PRIVATE hybridarm_warnings)
