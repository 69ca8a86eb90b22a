# The planner's thin nodes: the planner service and the trajectory query tool. The service's
# message conversion (navbench_planner_node) is tested in ../test/node.
add_library(navbench_planner_node planner_messages.cpp)
target_include_directories(navbench_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(navbench_planner_node PUBLIC navbench_planner navbench_node)
navbench_target_defaults(navbench_planner_node)

add_executable(navbench-planner planner_node.cpp planner_config.cpp)
target_link_libraries(navbench-planner PRIVATE navbench_planner_node)
navbench_target_defaults(navbench-planner)

add_executable(navbench-traj traj_tool.cpp)
target_link_libraries(navbench-traj PRIVATE navbench_planner navbench_node nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-traj)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_planner_node_tests ../test/node/planner_messages_test.cpp)
  target_link_libraries(navbench_planner_node_tests PRIVATE navbench_planner_node
    GTest::gtest_main)
  navbench_target_defaults(navbench_planner_node_tests)
  gtest_discover_tests(navbench_planner_node_tests)
endif()
