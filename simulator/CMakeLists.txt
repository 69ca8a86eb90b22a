# navbench_sim: the ODE world and the sensor model (no LCM). The node lives in node/.
add_library(navbench_sim
  src/config.cpp
  src/world.cpp
  src/world_build.cpp
  src/robot_drive.cpp
  src/ball_model.cpp
  src/contacts.cpp
  src/physics_step.cpp
  src/vision.cpp)
target_include_directories(navbench_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_sim PUBLIC navbench_common PRIVATE PkgConfig::ODE)
navbench_target_defaults(navbench_sim)

add_subdirectory(node)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_sim_tests
    test/config_test.cpp
    test/world_test.cpp
    test/robot_drive_test.cpp
    test/ball_model_test.cpp
    test/contacts_test.cpp
    test/vision_test.cpp)
  target_link_libraries(navbench_sim_tests PRIVATE navbench_sim GTest::gtest_main)
  navbench_target_defaults(navbench_sim_tests)
  gtest_discover_tests(navbench_sim_tests)

  # The node's pieces, without a bus.
  add_executable(navbench_sim_node_tests
    test/node/lockstep_barrier_test.cpp
    test/node/lockstep_wait_test.cpp
    test/node/sim_messages_test.cpp
    test/node/sim_inputs_test.cpp
    test/node/sim_options_test.cpp
    test/node/run_summary_test.cpp)
  target_link_libraries(navbench_sim_node_tests PRIVATE navbench_sim_node GTest::gtest_main)
  navbench_target_defaults(navbench_sim_node_tests)
  gtest_discover_tests(navbench_sim_node_tests)
endif()

if(NAVBENCH_BUILD_BENCHMARKS)
  add_executable(navbench_sim_bench bench/sim_bench.cpp)
  target_link_libraries(navbench_sim_bench PRIVATE navbench_sim benchmark::benchmark)
  navbench_target_defaults(navbench_sim_bench)
endif()
