# hybridarm_control: the hybrid impedance controller, its estimator, trajectories, pressure
# allocation and pressure loops, and the therapy cycle handler. C++20 only, real-time safe.
add_library(hybridarm_control STATIC
  state_estimator.cpp
  trajectory.cpp
  pressure_allocation.cpp
  pressure_controller.cpp
  controller_config.cpp
  controller_config_json.cpp
  hybrid_controller.cpp
  control_figures.cpp
  therapy_handler.cpp
  control_facade.cpp
)
add_library(hybridarm::control ALIAS hybridarm_control)
target_link_libraries(hybridarm_control PUBLIC hybridarm_core hybridarm_rt hybridarm_safety PRIVATE hybridarm_warnings)
