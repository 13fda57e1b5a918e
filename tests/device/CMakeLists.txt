# Device tests: the simulated plant (sim/); the CAN plant's tests join here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
