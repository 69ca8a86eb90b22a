# The thin simulator node, and a scripted lockstep participant for demos, benchmarks,
# the delay calibration and the lockstep tests.
add_executable(navbench-sim sim_node.cpp)
target_link_libraries(navbench-sim PRIVATE navbench_sim navbench_node nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-sim)

add_executable(navbench-scripted scripted_participant.cpp)
target_link_libraries(navbench-scripted PRIVATE navbench_node navbench_common)
navbench_target_defaults(navbench-scripted)
