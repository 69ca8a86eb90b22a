# navbench-referee: the thin node over navbench_referee, live (lockstep participant) and
# offline (--replay LOG). judge.cpp is shared by both so they give the same events.
add_executable(navbench-referee referee_node.cpp judge.cpp live_inputs.cpp replay.cpp)
target_link_libraries(navbench-referee PRIVATE navbench_referee navbench_node
                      nlohmann_json::nlohmann_json)
navbench_target_defaults(navbench-referee)
