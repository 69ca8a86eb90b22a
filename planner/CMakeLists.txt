# navbench_planner: trajectory primitives, obstacles, collision checking, the world model
# and the navigation strategies (no LCM). The nodes (navbench-planner, navbench-traj) live in
# node/.
#
# Sources are globbed so that adding a strategy is adding its files plus one registry line
# (docs/adding_a_strategy.md).
find_package(ompl 1.5 REQUIRED CONFIG)

file(GLOB NAVBENCH_PLANNER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
add_library(navbench_planner ${NAVBENCH_PLANNER_SOURCES})
target_include_directories(navbench_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OMPL stays private: only src/strategies/ompl_adapter.cpp includes it.
target_include_directories(navbench_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(navbench_planner PUBLIC navbench_common PRIVATE ${OMPL_LIBRARIES})
navbench_target_defaults(navbench_planner)

if(NAVBENCH_BUILD_TESTS)
  file(GLOB NAVBENCH_PLANNER_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  add_executable(navbench_planner_tests ${NAVBENCH_PLANNER_TEST_SOURCES})
  # The simulator library lets predictor and strategy tests run against real ODE physics.
  target_link_libraries(navbench_planner_tests PRIVATE navbench_planner navbench_sim
    GTest::gtest_main)
  # strategy_file_test reads the committed parameter files.
  target_compile_definitions(navbench_planner_tests PRIVATE
    NAVBENCH_PLANNER_PARAMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/params")
  navbench_target_defaults(navbench_planner_tests)
  gtest_discover_tests(navbench_planner_tests DISCOVERY_TIMEOUT 60)
endif()

if(NAVBENCH_BUILD_BENCHMARKS)
  file(GLOB NAVBENCH_PLANNER_BENCH_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(navbench_planner_bench ${NAVBENCH_PLANNER_BENCH_SOURCES})
  target_link_libraries(navbench_planner_bench PRIVATE navbench_planner benchmark::benchmark)
  navbench_target_defaults(navbench_planner_bench)
endif()

foreach(part node)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
