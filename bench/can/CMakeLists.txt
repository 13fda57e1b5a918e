# The CANopen layer (#7): one cycle's codecs (Google Benchmark) and a wall-clock 1 kHz session over
# the socketpair with the emulated nodes (can_session_latency). Figures: docs/can-protocol.md.
hybridarm_add_bench(can_codec_bench can_codec_bench.cpp)
target_link_libraries(can_codec_bench PRIVATE hybridarm_can_emulation)

add_executable(can_session_latency can_session_latency.cpp)
target_link_libraries(can_session_latency PRIVATE hybridarm_can_emulation hybridarm_app_session hybridarm_warnings)
target_include_directories(can_session_latency PRIVATE ${PROJECT_SOURCE_DIR})
