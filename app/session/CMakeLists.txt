# hybridarm_session: wiring of a headless session (plant, patient, handler). No Qt, so the
# acceptance tests and the asan build use it too.
add_library(hybridarm_session STATIC run_session.cpp)
target_include_directories(hybridarm_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_session PUBLIC hybridarm_control hybridarm_device_sim hybridarm_can_emulation PRIVATE hybridarm_warnings)
