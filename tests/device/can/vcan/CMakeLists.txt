# device_can_vcan_test: the SocketCAN backend against the real Linux CAN stack. Boots Debian's own
# kernel under qemu with vcan (scripts/qemu-vcan/run-in-vcan-guest.py) and runs the guest programs
# there on vcan0, with candump capturing the bus as an independent peer; the host then decodes each
# capture with a DBC. Without qemu & co the test fails, saying what is missing (installer/setup.sh).
#
# Guest programs: hybridarm_vcan_transport_check (below) and, when its directory defines it,
# hybridarm_vcan_session_check (tests/device/can/canopen, processed before this folder), whose
# capture is decoded with resources/can/hybridarm.dbc. More guest programs can be added from any
# folder processed before this one:
#   set_property(GLOBAL APPEND PROPERTY HYBRIDARM_VCAN_GUEST_TARGETS <target>)
#   set_property(GLOBAL APPEND PROPERTY HYBRIDARM_VCAN_HOST_CHECKS "<target>=<command>")
# where <command> may use {dir}: the folder holding the program's candump.log and the files it
# wrote to $HYBRIDARM_GUEST_OUT (see scripts/qemu-vcan/run-in-vcan-guest.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(hybridarm_vcan_transport_check vcan_transport_check.cpp)
target_link_libraries(hybridarm_vcan_transport_check PRIVATE hybridarm_can_transport hybridarm_warnings)
add_executable(hybridarm_vcan_capture_check vcan_capture_check.cpp)
target_link_libraries(hybridarm_vcan_capture_check PRIVATE hybridarm_can_transport hybridarm_warnings)

get_property(extra_guest_targets GLOBAL PROPERTY HYBRIDARM_VCAN_GUEST_TARGETS)
get_property(extra_host_checks GLOBAL PROPERTY HYBRIDARM_VCAN_HOST_CHECKS)
set(vcan_guest_targets hybridarm_vcan_transport_check ${extra_guest_targets})
# The transport check's capture must be exactly the frames it sent, each one in its DBC.
set(transport_host_check
  "hybridarm_vcan_transport_check=$<TARGET_FILE:hybridarm_vcan_capture_check> --capture {dir}/candump.log --dbc ${CMAKE_CURRENT_SOURCE_DIR}/transport_check.dbc --all-known --sent {dir}/sent.log")
set(vcan_host_checks "${transport_host_check}" ${extra_host_checks})
if(TARGET hybridarm_vcan_session_check)
  list(APPEND vcan_guest_targets hybridarm_vcan_session_check)
  # The session's capture must decode with the project's DBC (frames it does not define, such as
  # SDO, are listed but allowed), unless the session's folder registered its own host check.
  if(EXISTS ${PROJECT_SOURCE_DIR}/resources/can/hybridarm.dbc AND
     NOT extra_host_checks MATCHES "^hybridarm_vcan_session_check=|;hybridarm_vcan_session_check=")
    list(APPEND vcan_host_checks
      "hybridarm_vcan_session_check=$<TARGET_FILE:hybridarm_vcan_capture_check> --capture {dir}/candump.log --dbc ${PROJECT_SOURCE_DIR}/resources/can/hybridarm.dbc")
  endif()
endif()
list(REMOVE_DUPLICATES vcan_guest_targets)

set(vcan_args)
foreach(check IN LISTS vcan_host_checks)
  list(APPEND vcan_args --host-check "${check}")
endforeach()
foreach(target IN LISTS vcan_guest_targets)
  list(APPEND vcan_args $<TARGET_FILE:${target}>)
endforeach()

add_test(NAME device_can_vcan_test
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/qemu-vcan/run-in-vcan-guest.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/guest --timeout 200 ${vcan_args})
set_tests_properties(device_can_vcan_test PROPERTIES LABELS "device;vcan" TIMEOUT 240)

# The accelerator's choice (scripts/qemu-vcan/qemu_accel.py) against fake qemus: one that hangs,
# one that fails at once, one that works. #14
add_test(NAME device_can_qemu_accel_test
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/qemu_accel_test.py -v)
set_tests_properties(device_can_qemu_accel_test PROPERTIES LABELS "device;unit" TIMEOUT 60)

# A machine whose /dev/kvm exists but whose KVM hangs (#14), simulated: a plain file stands in for
# the device node and the qemu hangs whenever it is given -enable-kvm. The runner must probe, fall
# back to software emulation within the probe's deadline and pass; a guest started on KVM would
# hang until the timeout. The transport check alone: the fallback, not the programs, is tested.
file(TOUCH ${CMAKE_CURRENT_BINARY_DIR}/fake-kvm)
add_test(NAME device_can_vcan_hanging_kvm_test
  COMMAND ${CMAKE_COMMAND} -E env
          HYBRIDARM_QEMU=${CMAKE_CURRENT_SOURCE_DIR}/hanging_kvm_qemu.sh
          HYBRIDARM_KVM_DEVICE=${CMAKE_CURRENT_BINARY_DIR}/fake-kvm
          HYBRIDARM_QEMU_ACCEL=auto
          ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/qemu-vcan/run-in-vcan-guest.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/guest-hanging-kvm --timeout 200
          --host-check "${transport_host_check}"
          $<TARGET_FILE:hybridarm_vcan_transport_check>)
set_tests_properties(device_can_vcan_hanging_kvm_test PROPERTIES LABELS "device;vcan" TIMEOUT 240
                     FAIL_REGULAR_EXPRESSION "accelerator: kvm")
