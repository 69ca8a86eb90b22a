#include "sim_options.hpp"

#include <stdexcept>

#include "navbench/node/param_options.hpp"
#include "navbench/sim/config.hpp"

namespace navbench::simnode {

const std::vector<Shorthand>& simShorthands() {
  static const std::vector<Shorthand> shorthands = {
      {"division", "world.division"},
      {"drive", "world.drive"},
      {"seed", "world.seed"},
      {"actuation-delay-s", "world.actuation_delay_s"},
      {"substeps", "world.substeps_per_frame"},
      {"vmax", "world.limits.vmax_mps"},
      {"accel", "world.limits.accel_mps2"},
      {"brake", "world.limits.brake_mps2"},
  };
  return shorthands;
}

namespace {

const params::FieldInfo& declared(const std::vector<params::FieldInfo>& fields,
                                  const std::string& key) {
  for (const auto& field : fields) {
    if (field.path == key) return field;
  }
  throw std::logic_error("shorthand for an undeclared parameter " + key);
}

void declareShorthands(node::Args& args) {
  const auto fields = params::describe(sim::SimConfig{});
  for (const auto& shorthand : simShorthands()) {
    const params::FieldInfo& field = declared(fields, shorthand.key);
    std::string help = field.doc;
    if (!field.unit.empty()) help += ", " + field.unit;
    help += " (sets " + std::string(shorthand.key) + ")";
    args.option(shorthand.option, field.default_text, help);
  }
}

}  // namespace

void declareSimOptions(node::Args& args) {
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("participants", "", "comma-separated lockstep participants to wait for");
  args.flag("realtime", "step on the wall clock instead of lockstep");
  args.option("duration-s", "0", "sim time to run, s (0: until SIM_CONTROL stop or SIGINT)");
  args.option("realism", "realistic",
              "vision preset, none or realistic; vision.* parameters apply on top");
  declareShorthands(args);
  node::declareParamOptions(args, "world and vision");
  args.option("deadline-ms", "5000", "wall-clock time a participant may take per frame");
  args.option("ready-timeout-s", "30", "wall-clock time to wait for every participant's READY");
  args.option("summary-json", "", "write a JSON run summary to this file");
}

params::Node simOverrides(const node::Args& args) {
  params::Node tree;
  if (!args.str("params").empty()) tree = params::loadYamlFile(args.str("params"));
  for (const auto& shorthand : simShorthands()) {
    if (!args.on(shorthand.option)) continue;
    const std::string value = args.str(shorthand.option);
    const std::string where = "--" + std::string(shorthand.option) + " " + value;
    params::set(tree, shorthand.key, params::Node::makeScalar(value, where));
  }
  for (const auto& assignment : args.values("set")) params::applyOverride(tree, assignment);
  return tree;
}

RunSettings runSettings(const node::Args& args) {
  RunSettings run;
  run.lockstep = !args.on("realtime");
  run.participants = args.list("participants");
  run.duration_s = args.num("duration-s");
  if (args.integer("deadline-ms") <= 0) {
    throw std::invalid_argument("--deadline-ms must be positive");
  }
  run.deadline = std::chrono::milliseconds(args.integer("deadline-ms"));
  run.ready_timeout =
      std::chrono::milliseconds(static_cast<long long>(args.num("ready-timeout-s") * 1000.0));
  run.summary_path = args.str("summary-json");
  run.lcm_url = args.str("lcm-url");
  run.realism_preset = args.str("realism");
  return run;
}

}  // namespace navbench::simnode
