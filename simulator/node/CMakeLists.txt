# The thin simulator node and its pieces (navbench_sim_node: options, lockstep barrier and
# waits, message conversion, inputs into library calls, run summary; each tested in
# ../test/node), and a scripted lockstep participant for demos, benchmarks, the delay
# calibration and the lockstep tests.
add_library(navbench_sim_node
  lockstep_barrier.cpp
  lockstep_wait.cpp
  sim_messages.cpp
  sim_inputs.cpp
  sim_options.cpp
  run_summary.cpp)
target_include_directories(navbench_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(navbench_sim_node PUBLIC navbench_sim navbench_node
  PRIVATE nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench_sim_node)

add_executable(navbench-sim sim_node.cpp)
target_link_libraries(navbench-sim PRIVATE navbench_sim_node)
navbench_target_defaults(navbench-sim)

add_executable(navbench-scripted scripted_participant.cpp)
target_link_libraries(navbench-scripted PRIVATE navbench_node navbench_common)
navbench_target_defaults(navbench-scripted)
