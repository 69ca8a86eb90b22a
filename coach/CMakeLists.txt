# navbench_coach: scenario loading and validation, the task sequencer and the marking
# assignment (no LCM). The node navbench-coach lives in node/.
add_library(navbench_coach src/scenario.cpp src/assignment.cpp src/coach.cpp)
target_include_directories(navbench_coach PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_coach PUBLIC navbench_common PRIVATE yaml-cpp)
navbench_target_defaults(navbench_coach)

add_subdirectory(node)

if(NAVBENCH_BUILD_TESTS)
  file(GLOB NAVBENCH_COACH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  add_executable(navbench_coach_tests ${NAVBENCH_COACH_TEST_SOURCES})
  target_link_libraries(navbench_coach_tests PRIVATE navbench_coach GTest::gtest_main)
  # the loader tests read the committed scenarios
  target_compile_definitions(navbench_coach_tests PRIVATE
    NAVBENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  navbench_target_defaults(navbench_coach_tests)
  gtest_discover_tests(navbench_coach_tests DISCOVERY_TIMEOUT 60)
endif()
