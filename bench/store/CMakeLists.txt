# The session store's benchmarks (issue #5). Figures and commands: docs/storage.md.
find_package(SQLite3 REQUIRED)

hybridarm_add_bench(store_bench store_bench.cpp)
target_link_libraries(store_bench PRIVATE hybridarm_store hybridarm_store_testing SQLite::SQLite3)

# Not a Google Benchmark: runs the recorder for some seconds of wall time at 1 kHz and reports the
# recorder thread's CPU time.
add_executable(store_recorder_cpu store_recorder_cpu.cpp)
target_link_libraries(store_recorder_cpu PRIVATE hybridarm_store hybridarm_store_testing hybridarm_warnings)
target_include_directories(store_recorder_cpu PRIVATE ${PROJECT_SOURCE_DIR})
