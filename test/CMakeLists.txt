# Cross-process tests live in test/integration (pytest, on isolated buses). This folder
# also builds the C++ side of the bus-contract tests.
if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_lcmtypes_tests lcmtypes_test.cpp lcm_samples.cpp)
  target_link_libraries(navbench_lcmtypes_tests PRIVATE navbench_lcmtypes GTest::gtest_main)
  navbench_target_defaults(navbench_lcmtypes_tests)
  gtest_discover_tests(navbench_lcmtypes_tests)

  # Writes one sample of every type to an LCM log for the Python round-trip test.
  add_executable(navbench-write-samples write_samples.cpp lcm_samples.cpp)
  target_link_libraries(navbench-write-samples PRIVATE navbench_node navbench_lcmtypes lcm)
  navbench_target_defaults(navbench-write-samples)
endif()
