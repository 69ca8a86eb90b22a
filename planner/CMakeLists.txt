# navbench_planner: trajectory primitives, obstacles, collision checking and the visibility
# graph (no LCM; the node lives elsewhere).
add_library(navbench_planner
  src/motion_limits.cpp
  src/bang_bang_1d.cpp
  src/bang_bang_2d.cpp
  src/trajectory_path.cpp
  src/obstacles.cpp
  src/convex_polygon.cpp
  src/visibility_graph.cpp)
target_include_directories(navbench_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_planner PUBLIC navbench_common)
navbench_target_defaults(navbench_planner)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_planner_tests
    test/bang_bang_1d_test.cpp
    test/bang_bang_2d_test.cpp
    test/trajectory_path_test.cpp
    test/obstacles_test.cpp
    test/collision_checker_test.cpp
    test/convex_polygon_test.cpp
    test/visibility_graph_test.cpp)
  target_link_libraries(navbench_planner_tests PRIVATE navbench_planner GTest::gtest_main)
  navbench_target_defaults(navbench_planner_tests)
  gtest_discover_tests(navbench_planner_tests)
endif()

if(NAVBENCH_BUILD_BENCHMARKS)
  add_executable(navbench_planner_bench bench/trajectory_bench.cpp)
  target_link_libraries(navbench_planner_bench PRIVATE navbench_planner benchmark::benchmark)
  navbench_target_defaults(navbench_planner_bench)
endif()
