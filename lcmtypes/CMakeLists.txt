# The bus contract. lcm-gen writes C++ headers into the build tree and Python modules
# into build/python (./navbench build puts that folder on the .venv's path).
file(GLOB NAVBENCH_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT NAVBENCH_LCM_FILES)

lcm_wrap_types(
  CPP_HEADERS navbench_lcm_cpp_headers
  CPP11
  DESTINATION ${CMAKE_BINARY_DIR}/lcmgen/cpp
  ${NAVBENCH_LCM_FILES})
lcm_add_library(navbench_lcmtypes CPP ${navbench_lcm_cpp_headers})
# SYSTEM: lcm-gen's code is not ours to warn about. (A warning GCC raises only after
# inlining a generated decode into our code is not silenced by it: see
# planner/test/node/planner_messages_test.cpp.)
target_include_directories(navbench_lcmtypes SYSTEM INTERFACE
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/lcmgen/cpp>)
target_link_libraries(navbench_lcmtypes INTERFACE lcm)

lcm_wrap_types(
  PYTHON_SOURCES navbench_lcm_py_sources
  DESTINATION ${CMAKE_BINARY_DIR}/python
  ${NAVBENCH_LCM_FILES})
add_custom_target(navbench_lcmtypes_py ALL DEPENDS ${navbench_lcm_py_sources})
