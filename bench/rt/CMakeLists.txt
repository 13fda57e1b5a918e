# The loop's cycle overhead on the simulated clock (Google Benchmark) and its wake-up latency at
# 1 kHz on the real clock (loop_latency, compared with cyclictest by
# scripts/latency_vs_cyclictest.sh). Figures: docs/realtime.md.
hybridarm_add_bench(loop_cycle_bench loop_cycle_bench.cpp)
target_link_libraries(loop_cycle_bench PRIVATE hybridarm_rt)

add_executable(loop_latency loop_latency.cpp)
target_link_libraries(loop_latency PRIVATE hybridarm_rt hybridarm_warnings)
target_include_directories(loop_latency PRIVATE ${PROJECT_SOURCE_DIR})
