hybridarm_add_test(NAME core_safety_test LABELS "unit;core;threads"
  SOURCES safety_limits_test.cpp safety_components_test.cpp supervisor_state_test.cpp
          supervisor_rules_test.cpp supervisor_limits_test.cpp black_box_test.cpp
  LIBS hybridarm_safety)

# Its own binary: it replaces the global operator new.
hybridarm_add_test(NAME core_safety_alloc_test LABELS "unit;core"
  SOURCES supervisor_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS hybridarm_safety)

if(TARGET hybridarm_device_sim)
  hybridarm_add_test(NAME core_safety_sim_test LABELS "integration;core"
    SOURCES supervisor_sim_test.cpp
    LIBS hybridarm_safety hybridarm_device_sim)
endif()
