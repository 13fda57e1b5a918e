# Closed-loop acceptance on the simulated exoskeleton (issue #4), on the simulation clock, and the
# control facade over a real loop thread.
hybridarm_add_test(NAME therapy_acceptance_test LABELS "integration;device"
  SOURCES therapy_acceptance_test.cpp
  LIBS hybridarm_app_session)
hybridarm_add_test(NAME control_facade_test LABELS "integration;device;threads"
  SOURCES control_facade_test.cpp
  LIBS hybridarm_app_session)
# The session service (#15): limits by the device's rule, the profile's period, the record.
hybridarm_add_test(NAME session_service_test LABELS "integration;core;threads"
  SOURCES session_service_test.cpp
  LIBS hybridarm_app_session nlohmann_json::nlohmann_json)
# The interaction-torque reflex (#16): yields to the patient, a spasm within 20 ms.
hybridarm_add_test(NAME interaction_reflex_test LABELS "integration;device"
  SOURCES interaction_reflex_test.cpp
  LIBS hybridarm_app_session)
# The simulated plant's own arm and friction (#20): the truth the controller does not know.
hybridarm_add_test(NAME plant_truth_test LABELS "integration;device"
  SOURCES plant_truth_test.cpp
  LIBS hybridarm_app_session nlohmann_json::nlohmann_json)
# Calibrating the arm (#20): the motion, its refusals, the controller's calibrated profile.
hybridarm_add_test(NAME arm_calibration_test LABELS "integration;core"
  SOURCES arm_calibration_test.cpp
  LIBS hybridarm_session nlohmann_json::nlohmann_json)
