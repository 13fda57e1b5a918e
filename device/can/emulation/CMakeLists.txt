# hybridarm_can_emulation: the drive and the pneumatic node emulated as CANopen nodes backed by the
# simulated plant, and `--plant can-emulated` (EmulatedCanPlant) over a socketpair.
add_library(hybridarm_can_emulation STATIC
  emulated_node.cpp
  emulated_exoskeleton.cpp
  pneumatic_deadline.cpp
  emulated_can_plant.cpp
)
add_library(hybridarm::can_emulation ALIAS hybridarm_can_emulation)
target_include_directories(hybridarm_can_emulation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_can_emulation
  PUBLIC hybridarm_can hybridarm_device_sim
  PRIVATE hybridarm_warnings)
