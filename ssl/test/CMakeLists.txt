# Unit tests of navbench_ssl (no network) and of the LCM boundary (no bus), plus one
# bus-level smoke test in a private network namespace (bus_smoke.sh; skipped where a
# namespace cannot be made).
add_executable(navbench_ssl_tests proto_test.cpp proto_control_test.cpp decode_test.cpp
  vision_out_test.cpp vision_in_test.cpp wheels_test.cpp robot_control_test.cpp
  sim_control_test.cpp referee_test.cpp log_file_test.cpp task_out_test.cpp)
target_link_libraries(navbench_ssl_tests PRIVATE navbench_ssl ZLIB::ZLIB GTest::gtest_main)
# Only the header with navbench-sim's wheel defaults, to keep the two equal.
target_include_directories(navbench_ssl_tests PRIVATE ${PROJECT_SOURCE_DIR}/simulator/include)
navbench_target_defaults(navbench_ssl_tests)
gtest_discover_tests(navbench_ssl_tests)

add_executable(navbench_ssl_lcm_tests lcm_convert_test.cpp log_convert_test.cpp)
target_link_libraries(navbench_ssl_lcm_tests PRIVATE navbench_ssl_lcm GTest::gtest_main)
navbench_target_defaults(navbench_ssl_lcm_tests)
gtest_discover_tests(navbench_ssl_lcm_tests)

add_test(NAME ssl_gateway_bus_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus_smoke.sh $<TARGET_FILE:navbench-ssl-gateway>
          $<TARGET_FILE:navbench-ssl-probe>)
set_tests_properties(ssl_gateway_bus_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
