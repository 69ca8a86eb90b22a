# LCM-facing helpers for the thin nodes. Libraries must not link this.
add_library(navbench_node src/args.cpp src/bad_input.cpp src/bus.cpp src/lockstep.cpp
  src/multicast_socket.cpp src/param_options.cpp src/udp_queues.cpp)
target_include_directories(navbench_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# navbench_recorder: LCM's wire format (the Bus reads the multicast socket itself).
target_link_libraries(navbench_node PUBLIC navbench_common navbench_recorder navbench_lcmtypes lcm)
navbench_target_defaults(navbench_node)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_node_tests test/udp_queues_test.cpp test/args_test.cpp test/bus_test.cpp
    test/decode_test.cpp test/next_frame_queue_test.cpp test/lockstep_test.cpp)
  target_link_libraries(navbench_node_tests PRIVATE navbench_node GTest::gtest_main)
  navbench_target_defaults(navbench_node_tests)
  gtest_discover_tests(navbench_node_tests)
endif()
