# navbench_coach: scenario loading and validation, the task sequencer and the marking
# assignment (no LCM, no planner, no OMPL). The node navbench-coach lives in node/.
add_library(navbench_coach
  src/scenario.cpp
  src/scenario_codecs.cpp
  src/scenario_resolver.cpp
  src/scenario_obstacles.cpp
  src/assignment.cpp
  src/coach.cpp
  src/coach_tasks.cpp
  src/coach_obstacles.cpp)
target_include_directories(navbench_coach PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_coach PUBLIC navbench_common)
navbench_target_defaults(navbench_coach)

add_subdirectory(node)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_coach_tests
    test/scenario_test.cpp
    test/scenario_codecs_test.cpp
    test/scenario_resolver_test.cpp
    test/assignment_test.cpp
    test/coach_test.cpp
    test/coach_obstacles_test.cpp)
  target_link_libraries(navbench_coach_tests PRIVATE navbench_coach GTest::gtest_main)
  # the resolver's own test reaches its private header
  target_include_directories(navbench_coach_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # the loader tests read the committed scenarios
  target_compile_definitions(navbench_coach_tests PRIVATE
    NAVBENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  navbench_target_defaults(navbench_coach_tests)
  gtest_discover_tests(navbench_coach_tests DISCOVERY_TIMEOUT 60)

  # The node's pieces, without a bus.
  add_executable(navbench_coach_node_tests
    test/node/coach_messages_test.cpp
    test/node/coach_cli_test.cpp
    test/node/vision_observations_test.cpp)
  target_link_libraries(navbench_coach_node_tests PRIVATE navbench_coach_node GTest::gtest_main)
  target_compile_definitions(navbench_coach_node_tests PRIVATE
    NAVBENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  navbench_target_defaults(navbench_coach_node_tests)
  gtest_discover_tests(navbench_coach_node_tests)
endif()
