# The thin coach node: SIM_TRUTH / NAV_TELEMETRY / REFEREE in, SIM_CONTROL / NAV_TASK /
# REFEREE_COMMAND / TASK_EVENT out, one Coach step per lockstep frame.
add_executable(navbench-coach coach_node.cpp)
target_link_libraries(navbench-coach PRIVATE navbench_coach navbench_node navbench_common
  nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-coach)
