# Device tests: the simulated plant (sim/) and the CAN plant (can/transport, can/canopen, can/vcan).
foreach(part sim can/transport can/canopen can/vcan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
