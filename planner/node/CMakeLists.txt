# The planner's thin nodes: the planner service and the trajectory query tool.
add_executable(navbench-planner planner_node.cpp planner_config.cpp)
target_link_libraries(navbench-planner PRIVATE navbench_planner navbench_node)
navbench_target_defaults(navbench-planner)

add_executable(navbench-traj traj_tool.cpp)
target_link_libraries(navbench-traj PRIVATE navbench_planner navbench_node nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-traj)
