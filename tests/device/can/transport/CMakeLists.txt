# The CAN transport: frames through a socketpair that carries the kernel's struct can_frame bytes,
# error-frame decoding, open() errors on this kernel, candump logs, DBC, bus load.
hybridarm_add_test(NAME device_can_transport_test LABELS "unit;device;threads"
  SOURCES socketcan_channel_test.cpp can_error_test.cpp candump_log_test.cpp
          candump_recorder_test.cpp dbc_test.cpp bus_load_test.cpp
  LIBS hybridarm_can_transport)
# A binary of its own: it replaces operator new, which must not count gtest.
hybridarm_add_test(NAME device_can_transport_realtime_test LABELS "unit;device"
  SOURCES realtime_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS hybridarm_can_transport)
