hybridarm_add_test(NAME core_rt_test LABELS "unit;core;threads"
  SOURCES spsc_ring_test.cpp latency_stats_test.cpp control_loop_test.cpp
          control_loop_realtime_test.cpp headless_run_test.cpp
  LIBS hybridarm_rt)

# Its own binary: it replaces the global operator new and interposes pthread_mutex_lock.
hybridarm_add_test(NAME core_rt_alloc_test LABELS "unit;core"
  SOURCES control_loop_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS hybridarm_rt ${CMAKE_DL_LIBS})
