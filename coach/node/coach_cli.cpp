#include "coach_cli.hpp"

#include <sstream>
#include <stdexcept>

#include "navbench/node/lockstep.hpp"
#include "navbench/node/param_options.hpp"

namespace navbench::coachnode {

void declareCoachOptions(node::Args& args) {
  args.option("scenario", "", "scenario YAML file (scenarios/README.md)");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("name", "coach", "participant name used in READY and SYNC");
  args.flag("keep-sim", "do not ask the simulator to stop when the scenario is done");
  args.flag("quiet", "do not print one line per ended task");
  args.flag("print-sim-args", "print the simulator options matching the scenario and exit");
  args.option("summary-json", "", "write the task summary to this JSON file");
  args.option("settle-timeout-s", "5", "sim time the placed robots may take to settle, s");
  args.option("realism", "",
              "override the scenario's realism preset (none or realistic); sets realism");
  // The coach draws nothing at random (the scenario holds every target); the run's seed
  // is accepted so that every node takes the same options, and recorded in the summary.
  args.option("seed", "", "the run's seed (recorded in --summary-json)");
  args.flag("finish-on-arrival",
            "a task also ends with Finish when its robot stands at the last target (within "
            "5 cm, below 0.1 m/s): for a team AI that sends no NAV_TELEMETRY (serve-ssl)");
  node::declareParamOptions(args, "scenario");
  node::declareTickOptions(args);
}

coach::Scenario scenarioFrom(const node::Args& args) {
  if (args.str("scenario").empty()) throw std::invalid_argument("--scenario FILE is required");
  params::Node overrides;
  if (!args.str("params").empty()) overrides = params::loadYamlFile(args.str("params"));
  if (!args.str("realism").empty()) {
    params::set(overrides, "realism",
                params::Node::makeScalar(args.str("realism"), "--realism " + args.str("realism")));
  }
  for (const auto& assignment : args.values("set")) params::applyOverride(overrides, assignment);
  return coach::loadScenario(args.str("scenario"), overrides);
}

std::string simArgs(const coach::Scenario& s) {
  std::ostringstream out;
  out << "--division " << s.field.division << " --realism " << s.realism << " --seed " << s.seed
      << " --vmax " << s.limits.vmax_mps << " --accel " << s.limits.accel_mps2 << " --brake "
      << s.limits.brake_mps2;
  return out.str();
}

int checkFiles(const std::vector<std::string>& files, std::ostream& out, std::ostream& err) {
  if (files.empty()) {
    err << "navbench-coach: error: --check needs at least one scenario file" << std::endl;
    return 1;
  }
  int failures = 0;
  for (const auto& file : files) {
    try {
      const coach::Scenario scenario = coach::loadScenario(file);
      out << file << ": ok: " << scenario.name << ", " << scenario.taskCount() << " tasks, others "
          << coach::othersBehaviourName(scenario.others) << std::endl;
    } catch (const coach::ScenarioError& error) {
      err << error.what() << std::endl;
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace navbench::coachnode
