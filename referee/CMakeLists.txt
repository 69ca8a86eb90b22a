# navbench_referee: the automatic referee as a plain library (no LCM); node/ is the
# navbench-referee executable (live and --replay).
add_library(navbench_referee
  src/game_event.cpp
  src/game_state.cpp
  src/frame.cpp
  src/bot_crash.cpp
  src/defense_area_invasion.cpp
  src/attacker_too_close_to_defense_area.cpp
  src/bot_too_fast_in_stop.cpp
  src/halt_motion.cpp
  src/rule_registry.cpp
  src/referee.cpp
  src/vision_filter.cpp
  src/config_file.cpp)
target_include_directories(navbench_referee PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_referee PUBLIC navbench_common)
navbench_target_defaults(navbench_referee)

if(NAVBENCH_BUILD_TESTS)
  add_executable(navbench_referee_tests
    test/game_state_test.cpp
    test/frame_test.cpp
    test/bot_crash_test.cpp
    test/defense_area_invasion_test.cpp
    test/attacker_too_close_to_defense_area_test.cpp
    test/bot_too_fast_in_stop_test.cpp
    test/halt_motion_test.cpp
    test/rule_registry_test.cpp
    test/referee_test.cpp
    test/vision_filter_test.cpp
    test/config_file_test.cpp)
  target_link_libraries(navbench_referee_tests PRIVATE navbench_referee GTest::gtest_main)
  navbench_target_defaults(navbench_referee_tests)
  gtest_discover_tests(navbench_referee_tests)
endif()

add_subdirectory(node)
