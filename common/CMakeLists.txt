# Pure value types, field geometry, the Kalman track and the one parameter mechanism,
# shared by every library (no LCM).
add_library(navbench_common src/types.cpp src/field.cpp src/kalman.cpp src/param_tree.cpp
  src/params.cpp)
target_include_directories(navbench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# yaml-cpp is private: the parameter tree (param_tree.hpp) is what every library sees.
target_link_libraries(navbench_common PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
navbench_target_defaults(navbench_common)

# Helpers for the thin LCM nodes only: lockstep participant, status, bad-input reports.
add_subdirectory(node)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_common_tests test/field_test.cpp test/types_test.cpp test/kalman_test.cpp
    test/params_test.cpp)
  target_link_libraries(navbench_common_tests PRIVATE navbench_common GTest::gtest_main)
  navbench_target_defaults(navbench_common_tests)
  gtest_discover_tests(navbench_common_tests)
endif()
