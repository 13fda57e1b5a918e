# The CANopen layer (#7): codecs and state machines (unit), the master against the emulated nodes
# over a socketpair (integration), and the guest program of the qemu/vcan test.
hybridarm_add_test(NAME device_can_canopen_unit_test LABELS "unit;device"
  SOURCES codec_test.cpp sdo_test.cpp dbc_test.cpp pneumatic_deadline_test.cpp
  LIBS hybridarm_can_emulation)
hybridarm_add_test(NAME device_can_canopen_integration_test LABELS "integration;device"
  SOURCES startup_test.cpp closed_loop_test.cpp fault_injection_test.cpp
  LIBS hybridarm_can_emulation hybridarm_app_session)
# Guest program of device_can_vcan_test (tests/device/can/vcan): master and emulated nodes on vcan0.
add_executable(hybridarm_vcan_session_check vcan_session_check.cpp)
target_link_libraries(hybridarm_vcan_session_check PRIVATE hybridarm_can_emulation hybridarm_app_session hybridarm_warnings)
target_include_directories(hybridarm_vcan_session_check PRIVATE ${PROJECT_SOURCE_DIR})
# Its own binary: the replaced operator new must not count gtest.
hybridarm_add_test(NAME device_can_realtime_test LABELS "unit;device"
  SOURCES no_allocation_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS hybridarm_can_emulation)
