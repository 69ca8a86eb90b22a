# navbench-referee: the thin node over navbench_referee, live (lockstep participant) and
# offline (--replay LOG). judge.cpp is shared by both so they give the same events.
add_executable(navbench-referee referee_node.cpp judge.cpp live_inputs.cpp replay.cpp
               settings_options.cpp)
target_link_libraries(navbench-referee PRIVATE navbench_referee navbench_node
                      nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-referee)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_referee_node_tests test/settings_options_test.cpp settings_options.cpp)
  target_include_directories(navbench_referee_node_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(navbench_referee_node_tests PRIVATE navbench_referee navbench_node
                        GTest::gtest_main)
  navbench_target_defaults(navbench_referee_node_tests)
  gtest_discover_tests(navbench_referee_node_tests)
endif()
