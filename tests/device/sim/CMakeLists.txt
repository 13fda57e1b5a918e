# The simulated plant: component tests (unit), whole-plant physics validation (integration), and a
# binary of its own for the allocation check, whose replaced operator new must not count gtest.
hybridarm_add_test(NAME device_sim_unit_test LABELS "unit;device"
  SOURCES valve_flow_test.cpp pneumatic_bundle_sim_test.cpp human_model_test.cpp
          sim_config_test.cpp motor_drive_test.cpp sensor_test.cpp determinism_test.cpp
  LIBS hybridarm_device_sim)
hybridarm_add_test(NAME device_sim_physics_test LABELS "integration;device"
  SOURCES patient_in_charge_test.cpp energy_test.cpp pressure_step_test.cpp end_stop_test.cpp
          friction_test.cpp integrator_test.cpp
  LIBS hybridarm_device_sim)
hybridarm_add_test(NAME device_sim_realtime_test LABELS "unit;device"
  SOURCES no_allocation_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS hybridarm_device_sim)
