# LCM-facing helpers for the thin nodes. Libraries must not link this.
add_library(navbench_node src/args.cpp src/bad_input.cpp src/bus.cpp src/lockstep.cpp)
target_include_directories(navbench_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(navbench_node PUBLIC navbench_lcmtypes lcm)
navbench_target_defaults(navbench_node)
