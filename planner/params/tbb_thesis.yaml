# Plain TBB as the thesis ran it: no delay margin on the static obstacles, so on a fast
# approach it brakes late and can enter a defense area (the thesis's Table 4 counts 28 TBB
# invasions). navbench's default TBB grows the walls and areas by that late braking
# (docs/strategies.md, "TBB's delay margin"). Use with
#   ./navbench matrix --strategies tbb --params tbb=planner/params/tbb_thesis.yaml
#   ./navbench run --strategy tbb --params planner/params/tbb_thesis.yaml ...
delay_margin: false
