# libFuzzer targets (HYBRIDARM_FUZZ=ON, clang; cmake/HybridArmFuzz.cmake). One target per decoder of
# untrusted bytes; scripts/fuzz.sh builds them in build/fuzz and runs each for a while.
# Seeds: fuzz/corpus/<target>/ (small, hand-written, in git); the growing corpus lives in the build
# tree, never in git.

# --- CAN transport (device/can/transport) ---
hybridarm_add_fuzzer(NAME fuzz_can_error_frame SOURCES can_error_frame_fuzz.cpp
  LIBS hybridarm_can_transport)
hybridarm_add_fuzzer(NAME fuzz_candump_line SOURCES candump_line_fuzz.cpp
  LIBS hybridarm_can_transport)
hybridarm_add_fuzzer(NAME fuzz_dbc_parse SOURCES dbc_parse_fuzz.cpp
  LIBS hybridarm_can_transport DICT ${CMAKE_CURRENT_SOURCE_DIR}/dbc.dict)
hybridarm_add_fuzzer(NAME fuzz_dbc_decode SOURCES dbc_decode_fuzz.cpp
  LIBS hybridarm_can_transport)

# --- CANopen decoders (device/can/canopen): SDO, EMCY, PDO, heartbeat, NMT ---
hybridarm_add_fuzzer(NAME fuzz_canopen_sdo SOURCES canopen_sdo_fuzz.cpp LIBS hybridarm_can_emulation)
hybridarm_add_fuzzer(NAME fuzz_canopen_nmt_heartbeat_emcy SOURCES canopen_nmt_heartbeat_emcy_fuzz.cpp
  LIBS hybridarm_can)
hybridarm_add_fuzzer(NAME fuzz_canopen_pdo SOURCES canopen_pdo_fuzz.cpp LIBS hybridarm_can)
hybridarm_add_fuzzer(NAME fuzz_canopen_master SOURCES canopen_master_fuzz.cpp LIBS hybridarm_can_emulation)

# --- Session store (core/store): the column codec, lossless both ways, and its decoder of blobs
# from a file that may be damaged ---
hybridarm_add_fuzzer(NAME fuzz_column_codec_roundtrip SOURCES column_codec_roundtrip_fuzz.cpp
  LIBS hybridarm_store)
hybridarm_add_fuzzer(NAME fuzz_column_decode SOURCES column_decode_fuzz.cpp LIBS hybridarm_store)
# A real session file with pages overwritten, opened, listed, reviewed and exported (#18).
hybridarm_add_fuzzer(NAME fuzz_session_file SOURCES session_file_fuzz.cpp
  LIBS hybridarm_store hybridarm_store_testing)

# The list scripts/fuzz.sh reads: name|binary|seed folder|dictionary, one fuzzer a line.
get_property(fuzzers GLOBAL PROPERTY HYBRIDARM_FUZZERS)
get_property(fuzzer_targets GLOBAL PROPERTY HYBRIDARM_FUZZER_TARGETS)
list(JOIN fuzzers "\n" fuzzers_text)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt CONTENT "${fuzzers_text}\n")
add_custom_target(hybridarm_fuzzers DEPENDS ${fuzzer_targets})
