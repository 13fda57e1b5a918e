# device/can: the real exoskeleton over SocketCAN / CANopen, and its emulated nodes. No Qt.
#   transport/  SocketCAN channel, error frames, candump logs, DBC decoding, bus load (hybridarm_can_transport)
#   canopen/    CANopen master, CiA 402 drive, pneumatic node, CanPlant (hybridarm_can)
#   emulation/  emulated drive and pneumatic node backed by the simulated plant (hybridarm_can_emulation)
foreach(part transport canopen emulation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
