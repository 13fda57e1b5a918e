hybridarm_add_test(NAME core_model_test LABELS "unit;core"
  SOURCES model/pam_bundle_test.cpp model/drive_train_test.cpp model/load_test.cpp
          model/joint_model_test.cpp
  LIBS hybridarm_core)
