# hybridarm_safety: the safety supervisor (issue 4, section 2; docs/safety.md). Core types only:
# the models, the plant interface and the loop's CycleInput/TelemetrySample.
add_library(hybridarm_safety STATIC
  encoder_cross_check.cpp
  fault_code.cpp
  interaction_monitor.cpp
  safety_limits.cpp
  safety_limits_json.cpp
  supervisor_status.cpp
  joint_velocity_estimator.cpp
  motor_thermal_budget.cpp
  sensor_monitor.cpp
  pneumatic_hold_monitor.cpp
  exchange_watchdog.cpp
  command_limiter.cpp
  safe_state_sequencer.cpp
  safety_supervisor.cpp
  black_box.cpp
)
add_library(hybridarm::safety ALIAS hybridarm_safety)
target_link_libraries(hybridarm_safety
  PUBLIC hybridarm_core hybridarm_rt
  PRIVATE hybridarm_warnings)
