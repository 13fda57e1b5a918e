hybridarm_add_test(NAME core_control_test LABELS "unit;core"
  SOURCES state_estimator_test.cpp trajectory_test.cpp pressure_allocation_test.cpp
          pressure_controller_test.cpp hybrid_controller_test.cpp controller_config_json_test.cpp
  LIBS hybridarm_control)
