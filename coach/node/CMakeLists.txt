# The thin coach node: SIM_TRUTH / NAV_TELEMETRY / REFEREE in, SIM_CONTROL / NAV_TASK /
# REFEREE_COMMAND / TASK_EVENT out, one Coach step per frame (SIM_TRUTH, or VISION with
# --tick vision, observed through VisionObservations). Its pieces
# (navbench_coach_node: message conversion, the command line) are tested in ../test/node.
add_library(navbench_coach_node coach_messages.cpp coach_cli.cpp vision_observations.cpp)
target_include_directories(navbench_coach_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(navbench_coach_node PUBLIC navbench_coach navbench_node)
navbench_target_defaults(navbench_coach_node)

add_executable(navbench-coach coach_node.cpp)
target_link_libraries(navbench-coach PRIVATE navbench_coach_node nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-coach)
