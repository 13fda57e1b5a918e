# libFuzzer support (HYBRIDARM_FUZZ=ON, clang only): every target of the build is compiled with
# coverage instrumentation and ASan + UBSan, and hybridarm_add_fuzzer() links a fuzz target against
# libFuzzer's main. scripts/fuzz.sh configures build/fuzz this way and runs the targets.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HYBRIDARM_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++, or use scripts/fuzz.sh")
endif()
# fuzzer-no-link: the libraries under test get the coverage hooks libFuzzer steers by, without a
# second main(). Sanitizers everywhere so a bad read in a library is a finding, not luck.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=all)
add_link_options(-fsanitize=address,undefined)

# hybridarm_add_fuzzer(NAME <name> SOURCES <files...> LIBS <targets...>
#                      [SEEDS <folder>] [DICT <file>])
# A libFuzzer target fuzz/<name>; SEEDS (default fuzz/corpus/<name>) and DICT are handed to
# scripts/fuzz.sh through fuzz/fuzzers.txt in the build tree.
function(hybridarm_add_fuzzer)
  cmake_parse_arguments(F "" "NAME;SEEDS;DICT" "SOURCES;LIBS" ${ARGN})
  if(NOT F_NAME OR NOT F_SOURCES)
    message(FATAL_ERROR "hybridarm_add_fuzzer: NAME and SOURCES are required")
  endif()
  add_executable(${F_NAME} ${F_SOURCES})
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS} hybridarm_warnings)
  target_include_directories(${F_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  if(NOT F_SEEDS)
    set(F_SEEDS ${PROJECT_SOURCE_DIR}/fuzz/corpus/${F_NAME})
  endif()
  set_property(GLOBAL APPEND PROPERTY HYBRIDARM_FUZZERS
               "${F_NAME}|$<TARGET_FILE:${F_NAME}>|${F_SEEDS}|${F_DICT}")
  set_property(GLOBAL APPEND PROPERTY HYBRIDARM_FUZZER_TARGETS ${F_NAME})
endfunction()
