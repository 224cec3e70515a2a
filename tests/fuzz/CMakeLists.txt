# libFuzzer targets (clang only, in the sanitizer build): the WebSocket and REST parsers of the
# protocol, the map file parser and the ROS map importer. One file per target, each a
# LLVMFuzzerTestOneInput. For each target ctest runs
#   fuzz_<target>_regressions  every input in regressions/<target>/ once (each a crash that was
#                              found and fixed), and
#   fuzz_<target>_run          a bounded fuzzing run from the seed corpus, new inputs written into
#                              the build tree.
# scripts/fuzz runs them for longer.

# Coverage feedback: only the libraries the targets exercise are instrumented, and only in this
# configuration. The hooks resolve to no-ops (the sanitizer runtime's weak definitions) in every
# other test that links them.
target_compile_options(cdp_engine PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(cdp_session PRIVATE -fsanitize=fuzzer-no-link)

# Seconds of fuzzing per target in ctest; the three together stay well under a minute.
set(CDP_FUZZ_SECONDS 10 CACHE STRING "Seconds of each bounded fuzzing run in ctest")

function(cdp_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS;SEED_DIRS;FLAGS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS} cdp_warnings)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)

  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  # Each input of regressions/<target>/ run once (libFuzzer runs the files it is given and
  # stops); the first crash fails the test. The folder is globbed again at each build, so an
  # input added there is a test from the next build on.
  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(regressions)
    add_test(NAME fuzz_${name}_regressions
             COMMAND ${name}_fuzz ${ARG_FLAGS} -artifact_prefix=${work}/artifacts/ ${regressions})
  endif()
  # The first corpus folder takes the new inputs: the build tree's; the seeds are read only. A
  # fixed seed: the test suite's run goes the same way each time, so a find is not a matter of
  # luck there; scripts/fuzz explores at random.
  add_test(NAME fuzz_${name}_run
           COMMAND ${name}_fuzz ${ARG_FLAGS} -seed=1 -max_total_time=${CDP_FUZZ_SECONDS} -timeout=20
                   -artifact_prefix=${work}/artifacts/ -print_final_stats=1 ${work}/corpus
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${ARG_SEED_DIRS})
  set_tests_properties(fuzz_${name}_run PROPERTIES TIMEOUT 120)
endfunction()

set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict)
cdp_fuzz_target(protocol LIBS cdp_session FLAGS -dict=${dict}/protocol.dict -max_len=4096)
cdp_fuzz_target(map_file LIBS cdp_engine SEED_DIRS ${CDP_MAPS_DIR}
                FLAGS -dict=${dict}/map_file.dict -max_len=16384)
cdp_fuzz_target(ros_import LIBS cdp_engine FLAGS -dict=${dict}/ros_import.dict -max_len=8192)
