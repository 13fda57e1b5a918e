# Google Benchmark binaries. Figures and the commands that produced them: docs/performance.md.
function(hybridarm_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark hybridarm_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

hybridarm_add_bench(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE hybridarm_core)

foreach(part sim rt control safety store can ui)
  if(part STREQUAL "ui" AND NOT HYBRIDARM_BUILD_UI)
    continue()  # the UI's benchmarks need Qt
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
