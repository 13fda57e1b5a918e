# hybridarm_device_sim: the simulated exoskeleton, a core::Plant (docs/simulation.md).
add_library(hybridarm_device_sim STATIC
  sim_config.cpp
  valve_flow.cpp
  pneumatic_bundle_sim.cpp
  human_model.cpp
  motor_drive_sim.cpp
  joint_dynamics.cpp
  sensor_model.cpp
  simulated_plant.cpp
)
add_library(hybridarm::device_sim ALIAS hybridarm_device_sim)
# hybridarm_control for core::TrajectorySpec only: the active patient can follow the controller's
# own reference motion (TargetKind::kTrajectory).
target_link_libraries(hybridarm_device_sim
  PUBLIC hybridarm_core hybridarm_control
  PRIVATE hybridarm_warnings)
