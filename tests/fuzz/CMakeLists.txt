# Fuzz targets for every reader. Always built: a GoogleTest replays the seed corpus and the
# malformed test files through them. With TRAJEX_BUILD_FUZZ (clang) each target is also a
# libFuzzer program that ctest runs for TRAJEX_FUZZ_SECONDS (label `fuzz`).

set(TRAJEX_FUZZ_SECONDS 60 CACHE STRING "Seconds each libFuzzer target runs under ctest")

add_library(trajex_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(trajex_fuzz_targets PUBLIC trajex::core)
target_include_directories(trajex_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
trajex_set_warnings(trajex_fuzz_targets)

trajex_add_test(fuzz_corpus_tests LABEL fuzz SOURCES corpus_replay_test.cpp LIBS trajex_fuzz_targets)
target_compile_definitions(fuzz_corpus_tests PRIVATE TRAJEX_FUZZ_SEEDS="${CMAKE_CURRENT_SOURCE_DIR}/seeds")

if(TRAJEX_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRAJEX_BUILD_FUZZ needs clang (CXX=clang++); libFuzzer is part of clang")
  endif()
  foreach(kind bvh asf amc)
    add_executable(fuzz_${kind} fuzz_${kind}_main.cpp)
    target_link_libraries(fuzz_${kind} PRIVATE trajex_fuzz_targets)
    target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${kind})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz.${kind}
             COMMAND fuzz_${kind} -max_total_time=${TRAJEX_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
                     ${work} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${kind}
                     ${PROJECT_SOURCE_DIR}/tests/data/malformed)
    set_tests_properties(fuzz.${kind} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()
