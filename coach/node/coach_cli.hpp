#pragma once
// navbench-coach's command line: its options, the scenario they select (the file with the
// --params, --realism and --set overrides applied), --check and --print-sim-args.

#include <ostream>
#include <string>
#include <vector>

#include "navbench/coach/scenario.hpp"
#include "navbench/node/args.hpp"

namespace navbench::coachnode {

/// Declares every navbench-coach option. The parameter options reach the scenario's own
/// fields: --set task_timeout_s=20 changes the file's value for this run.
void declareCoachOptions(node::Args& args);

/// The scenario of --scenario with the overrides applied in order: --params (a YAML file
/// merged into the scenario), --realism, then each --set. Throws ScenarioError or
/// std::invalid_argument with one line naming what is wrong.
coach::Scenario scenarioFrom(const node::Args& args);

/// The simulator options that make the simulator match the scenario (the experiment
/// runner parses them: "--division B --realism realistic --seed 1101 --vmax 3 ...").
std::string simArgs(const coach::Scenario& scenario);

/// `--check FILE...`: one "FILE: ok: ..." line per valid file on `out`, the error of each
/// other on `err`. Returns the exit code: 0 when every file loads, else 1.
int checkFiles(const std::vector<std::string>& files, std::ostream& out, std::ostream& err);

}  // namespace navbench::coachnode
