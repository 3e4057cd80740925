# Fuzz targets for every reader, the sidecar files and the command line. Always built: a
# GoogleTest replays the seed corpus and the malformed test files through them. With
# TRAJEX_BUILD_FUZZ (clang) each target is also a libFuzzer program that ctest runs for
# TRAJEX_FUZZ_SECONDS (label `fuzz`).

set(TRAJEX_FUZZ_SECONDS 30 CACHE STRING "Seconds each libFuzzer target runs under ctest")

set(fuzz_kinds bvh asf amc scene targets labels segments)
add_library(trajex_fuzz_targets STATIC fuzz_targets.cpp fuzz_sidecars.cpp)
target_link_libraries(trajex_fuzz_targets PUBLIC trajex::core trajex::ops)
target_include_directories(trajex_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET trajex_cli_commands)
  list(APPEND fuzz_kinds cli)
  target_sources(trajex_fuzz_targets PRIVATE fuzz_cli.cpp)
  target_link_libraries(trajex_fuzz_targets PUBLIC trajex_cli_commands)
  target_compile_definitions(trajex_fuzz_targets PUBLIC TRAJEX_FUZZ_HAS_CLI=1)
endif()
trajex_set_warnings(trajex_fuzz_targets)

trajex_add_test(fuzz_corpus_tests LABEL fuzz SOURCES corpus_replay_test.cpp LIBS trajex_fuzz_targets)
target_compile_definitions(fuzz_corpus_tests PRIVATE TRAJEX_FUZZ_SEEDS="${CMAKE_CURRENT_SOURCE_DIR}/seeds")

if(TRAJEX_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRAJEX_BUILD_FUZZ needs clang (CXX=clang++); libFuzzer is part of clang")
  endif()
  foreach(kind ${fuzz_kinds})
    add_executable(fuzz_${kind} fuzz_${kind}_main.cpp)
    target_link_libraries(fuzz_${kind} PRIVATE trajex_fuzz_targets)
    target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${kind})
    file(MAKE_DIRECTORY ${work})
    set(corpora ${work} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${kind})
    # The take readers also start from the malformed takes the I/O tests use.
    if(kind MATCHES "^(bvh|asf|amc)$")
      list(APPEND corpora ${PROJECT_SOURCE_DIR}/tests/data/malformed)
    endif()
    add_test(NAME fuzz.${kind}
             COMMAND fuzz_${kind} -max_total_time=${TRAJEX_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 ${corpora})
    set_tests_properties(fuzz.${kind} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()
