# hybridarm_rt: the real-time control loop (issue 3, section 3). Threads and timers live here so
# that hybridarm_core's models stay pure. C++20, the STL and pthread only.
find_package(Threads REQUIRED)

add_library(hybridarm_rt STATIC
  latency_stats.cpp
  loop_status.cpp
  passive_handler.cpp
  control_loop.cpp
  headless_run.cpp
)
add_library(hybridarm::rt ALIAS hybridarm_rt)
target_link_libraries(hybridarm_rt
  PUBLIC hybridarm_core Threads::Threads
  PRIVATE hybridarm_warnings)
