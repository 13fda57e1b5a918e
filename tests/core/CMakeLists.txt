hybridarm_add_test(NAME core_model_test LABELS "unit;core"
  SOURCES model/pam_bundle_test.cpp model/drive_train_test.cpp model/load_test.cpp
          model/joint_model_test.cpp
  LIBS hybridarm_core)

hybridarm_add_test(NAME core_profile_test LABELS "unit;core"
  SOURCES profile/device_profile_test.cpp
  LIBS hybridarm_core nlohmann_json::nlohmann_json)

hybridarm_add_test(NAME core_analysis_test LABELS "unit;core"
  SOURCES analysis/arm_identification_test.cpp analysis/imposed_motion_test.cpp
          analysis/reproduction_test.cpp analysis/sweep_test.cpp
  LIBS hybridarm_core)

foreach(part rt control safety store)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
