# navbench-ssl-probe: a client of both sides of the gateway (LCM and the league's UDP), for
# the latency and CPU measurement of docs/ssl_protocols.md and the bus smoke test.
add_executable(navbench-ssl-probe probe_main.cpp probe_serve.cpp probe_client.cpp)
target_link_libraries(navbench-ssl-probe PRIVATE navbench_ssl_lcm nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-ssl-probe)

if(NAVBENCH_BUILD_BENCHMARKS)
  add_executable(navbench_ssl_bench ssl_bench.cpp)
  target_link_libraries(navbench_ssl_bench PRIVATE navbench_ssl_lcm benchmark::benchmark)
  navbench_target_defaults(navbench_ssl_bench)
endif()
