# navbench_recorder: LCM's UDP multicast wire format, per-sender accounting and the
# recorder's settings (no sockets, no LCM API); node/: navbench-record, the recorder every run and replay uses.
add_library(navbench_recorder src/lcm_wire.cpp)
target_include_directories(navbench_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_recorder PUBLIC navbench_common)
navbench_target_defaults(navbench_recorder)

add_executable(navbench-record node/record_node.cpp)
target_link_libraries(navbench-record PRIVATE navbench_recorder navbench_node
                      nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-record)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_recorder_tests test/lcm_wire_test.cpp)
  target_link_libraries(navbench_recorder_tests PRIVATE navbench_recorder GTest::gtest_main)
  navbench_target_defaults(navbench_recorder_tests)
  gtest_discover_tests(navbench_recorder_tests)
endif()
