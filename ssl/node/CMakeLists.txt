# The thin nodes over navbench_ssl: the gateway and the log converter. navbench_ssl_lcm is
# the only place where navbench's LCM types meet the ssl library's values (lcm_convert) and
# the converter's two directions, so tests run them without a bus.
add_library(navbench_ssl_lcm STATIC lcm_convert.cpp log_to_ssl.cpp log_to_lcm.cpp)
target_include_directories(navbench_ssl_lcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(navbench_ssl_lcm PUBLIC navbench_ssl navbench_node)
navbench_target_defaults(navbench_ssl_lcm)

add_executable(navbench-ssl-gateway gateway_main.cpp gateway_node.cpp serve_mode.cpp
  client_mode.cpp)
target_link_libraries(navbench-ssl-gateway PRIVATE navbench_ssl_lcm nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-ssl-gateway)

add_executable(navbench-ssl-log log_main.cpp)
target_link_libraries(navbench-ssl-log PRIVATE navbench_ssl_lcm nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-ssl-log)
