# Decoder fuzz targets (libFuzzer), one per node: `./navbench fuzz-decoders` configures a
# separate clang build with -DNAVBENCH_FUZZ=ON, builds these and runs each for a bounded
# time (docs/reliability.md, "Decoder fuzzing"). The root CMakeLists.txt applies
# -fsanitize=address,undefined,fuzzer-no-link to the whole tree in that build, so the node
# code under test is instrumented too; here only the link adds libFuzzer's main.
set(NAVBENCH_FUZZ_REFEREE_NODE ${PROJECT_SOURCE_DIR}/referee/node)

function(navbench_fuzz_target name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE navbench_node navbench_common)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  navbench_target_defaults(${name})
endfunction()

navbench_fuzz_target(navbench-fuzz-sim fuzz_sim.cpp)
navbench_fuzz_target(navbench-fuzz-planner fuzz_planner.cpp)
navbench_fuzz_target(navbench-fuzz-coach fuzz_coach.cpp)
if(TARGET navbench_referee)
  navbench_fuzz_target(navbench-fuzz-referee fuzz_referee.cpp)
  # The node's own Judge, compiled in: the target runs the code navbench-referee runs.
  target_sources(navbench-fuzz-referee PRIVATE ${NAVBENCH_FUZZ_REFEREE_NODE}/judge.cpp
                                              ${NAVBENCH_FUZZ_REFEREE_NODE}/live_inputs.cpp)
  target_include_directories(navbench-fuzz-referee PRIVATE ${NAVBENCH_FUZZ_REFEREE_NODE})
  target_link_libraries(navbench-fuzz-referee PRIVATE navbench_referee nlohmann_json::nlohmann_json)
endif()

# The seed corpora, from the same samples as the bus-contract tests.
add_executable(navbench-fuzz-seeds write_seeds.cpp ${PROJECT_SOURCE_DIR}/test/lcm_samples.cpp)
target_include_directories(navbench-fuzz-seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(navbench-fuzz-seeds PRIVATE navbench_node)
navbench_target_defaults(navbench-fuzz-seeds)
