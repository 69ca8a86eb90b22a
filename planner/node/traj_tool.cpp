// navbench-traj: the planner's query tool. One JSON object per input line, one JSON object
// per output line, in the same order: the trajectory a strategy would plan in the given
// situation. "bangbang" is the obstacle-free time-optimal 2D primitive, which the analysis
// uses as the physical lower bound of each task.
//
// A bad line never stops the stream: its output line is {"error": "..."} so that output
// line k still answers input line k, and the exit status is 2 when any line was bad.

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "navbench/common/field.hpp"
#include "navbench/common/param_tree.hpp"
#include "navbench/node/args.hpp"
#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace nb = navbench;
namespace planner = navbench::planner;
using nlohmann::json;

namespace {

constexpr const char* kProgram = "navbench-traj";

// Reads a finite number at `key` of `object`, or `fallback` when absent.
double number(const json& object, const char* key, double fallback) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_number())
    throw std::invalid_argument(std::string("\"") + key + "\" must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw std::invalid_argument(std::string("\"") + key + "\" is not finite");
  return x;
}

nb::Vec2 vec2(const json& object, const char* key, bool required) {
  if (!object.contains(key)) {
    if (required) throw std::invalid_argument(std::string("missing \"") + key + "\"");
    return nb::Vec2::Zero();
  }
  const json& value = object.at(key);
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    throw std::invalid_argument(std::string("\"") + key + "\" must be [x, y]");
  }
  nb::Vec2 v(value[0].get<double>(), value[1].get<double>());
  if (!v.allFinite()) throw std::invalid_argument(std::string("\"") + key + "\" is not finite");
  return v;
}

planner::State2D state(const json& query, const char* key) {
  if (!query.contains(key) || !query.at(key).is_object()) {
    throw std::invalid_argument(std::string("missing object \"") + key +
                                "\" {\"p\":[x,y],\"v\":[vx,vy]}");
  }
  const json& object = query.at(key);
  return {vec2(object, "p", true), vec2(object, "v", false)};
}

planner::MotionLimits limits(const json& query) {
  planner::MotionLimits out;
  if (query.contains("limits")) {
    const json& object = query.at("limits");
    if (!object.is_object()) throw std::invalid_argument("\"limits\" must be an object");
    out.vmax_mps = number(object, "vmax", out.vmax_mps);
    out.accel_mps2 = number(object, "amax", out.accel_mps2);
    out.brake_mps2 = number(object, "brake", out.accel_mps2);
  }
  planner::validate(out);
  return out;
}

// Obstacles are physical geometry; ObstacleSet inflates them by the robot radius once.
planner::ObstacleSet obstacles(const json& query, double robot_radius_m) {
  planner::ObstacleSet set(robot_radius_m);
  if (!query.contains("obstacles")) return set;
  const json& list = query.at("obstacles");
  if (!list.is_array()) throw std::invalid_argument("\"obstacles\" must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& o = list[i];
    const std::string where = "obstacle " + std::to_string(i) + ": ";
    if (!o.is_object() || !o.contains("type") || !o.at("type").is_string()) {
      throw std::invalid_argument(where + "needs \"type\": circle, rectangle or moving_circle");
    }
    const std::string type = o.at("type").get<std::string>();
    try {
      if (type == "circle") {
        set.add(planner::StaticCircle{vec2(o, "center", true),
                                      number(o, "radius", nb::FieldGeometry{}.robot_radius_m)});
      } else if (type == "rectangle") {
        set.add(planner::StaticRectangle{vec2(o, "min", true), vec2(o, "max", true), 0.0});
      } else if (type == "moving_circle") {
        planner::MovingCircle moving;
        moving.center_m = vec2(o, "center", true);
        moving.velocity_mps = vec2(o, "velocity", false);
        moving.radius_m = number(o, "radius", nb::FieldGeometry{}.robot_radius_m);
        moving.horizon_s = number(o, "horizon", moving.horizon_s);
        set.add(moving);
      } else {
        throw std::invalid_argument("unknown type \"" + type +
                                    "\" (circle, rectangle, moving_circle)");
      }
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(where + error.what());
    }
  }
  return set;
}

// A JSON value as a parameter tree: objects are maps, arrays lists, and numbers, strings and
// booleans scalars in their JSON spelling (which parses back to the same double). Every node
// is "where" the query's params are; the parameter reader adds the key.
nb::params::Node paramTree(const json& value, const std::string& where) {
  if (value.is_object()) {
    nb::params::Node map = nb::params::Node::makeMap(where);
    for (const auto& [key, item] : value.items()) {
      map.fields.emplace_back(key, paramTree(item, where));
    }
    return map;
  }
  if (value.is_array()) {
    std::vector<nb::params::Node> items;
    for (std::size_t i = 0; i < value.size(); ++i) {
      items.push_back(paramTree(value[i], where));
    }
    return nb::params::Node::makeList(std::move(items), where);
  }
  if (value.is_null()) return nb::params::Node{};
  return nb::params::Node::makeScalar(value.is_string() ? value.get<std::string>() : value.dump(),
                                      where);
}

json samplesJson(const std::vector<planner::TrajectoryPoint>& points) {
  json out = json::array();
  for (const auto& p : points) {
    out.push_back(
        {p.t_s, p.position_m.x(), p.position_m.y(), p.velocity_mps.x(), p.velocity_mps.y()});
  }
  return out;
}

json answer(const json& query, double default_dt_s) {
  if (!query.is_object()) throw std::invalid_argument("a query must be a JSON object");
  const std::string strategy = query.contains("strategy") && query.at("strategy").is_string()
                                   ? query.at("strategy").get<std::string>()
                                   : "bangbang";
  const planner::State2D start = state(query, "start");
  const planner::State2D target = state(query, "target");
  const planner::MotionLimits motion = limits(query);
  const double dt_s = number(query, "dt", default_dt_s);
  if (!(dt_s > 0.0)) throw std::invalid_argument("\"dt\" must be > 0");

  if (strategy == "bangbang") {
    const planner::BangBang2D trajectory(start, target, motion);
    return {{"strategy", strategy},
            {"duration", trajectory.duration()},
            {"samples", samplesJson(planner::sampleTrajectory(trajectory, dt_s))}};
  }

  // Any registered strategy, planned once from rest-of-the-world = the given obstacles.
  const nb::params::Node params =
      query.contains("params") ? paramTree(query.at("params"), "\"params\"") : nb::params::Node{};
  const auto seed = static_cast<std::uint64_t>(number(query, "seed", 1.0));
  auto navigation = planner::makeStrategy(strategy, params, seed);
  planner::PlanningInput input;
  input.field =
      nb::FieldGeometry::byDivision(query.contains("division") && query.at("division").is_string()
                                        ? query.at("division").get<std::string>()
                                        : "B");
  const double robot_radius_m = number(query, "robot_radius", input.field.robot_radius_m);
  input.vision.position_m = input.filtered.position_m = start.position_m;
  input.vision.velocity_mps = input.filtered.velocity_mps = start.velocity_mps;
  input.target_position_m = target.position_m;
  input.target_velocity_mps = target.velocity_mps;
  input.limits = motion;
  input.obstacles = obstacles(query, robot_radius_m);
  const planner::PlanningOutput plan = navigation->plan(input);
  const double duration_s = plan.samples.empty() ? 0.0 : plan.samples.back().t_s;
  return {{"strategy", strategy},
          {"duration", duration_s},
          {"estimated_time_to_goal", plan.estimated_time_to_goal_s},
          {"goal_moved", plan.goal_moved},
          {"start_escaped", plan.start_escaped},
          {"plan_status", planner::planStatusName(plan.status)},
          {"command", {plan.command_velocity_mps.x(), plan.command_velocity_mps.y()}},
          {"samples", samplesJson(plan.samples)}};
}

}  // namespace

int main(int argc, char** argv) {
  nb::node::Args args(
      kProgram,
      "Reads one JSON query per line on stdin and writes one JSON plan per line:\n"
      "  in:  {\"start\":{\"p\":[x,y],\"v\":[vx,vy]}, \"target\":{\"p\":[x,y],\"v\":[vx,vy]},\n"
      "        \"limits\":{\"vmax\":3,\"amax\":3,\"brake\":3}, \"strategy\":\"bangbang\",\n"
      "        \"obstacles\":[{\"type\":\"circle\",\"center\":[x,y],\"radius\":r},\n"
      "                      {\"type\":\"rectangle\",\"min\":[x,y],\"max\":[x,y]},\n"
      "                      "
      "{\"type\":\"moving_circle\",\"center\":[x,y],\"velocity\":[vx,vy],\"radius\":r}],\n"
      "        optional \"dt\", \"params\" (strategy parameters), \"seed\", \"robot_radius\"}\n"
      "  out: {\"duration\": s, \"samples\": [[t,x,y,vx,vy], ...], ...}\n"
      "A bad line gives {\"error\": \"...\"} on its output line; the exit status is then 2.");
  args.option("dt", "0.02", "default sample spacing of the output, s");
  args.flag("list", "print the strategy names and exit (bangbang plus every registered strategy)");
  args.option("print-defaults", "",
              "STRATEGY: print its parameters (what a query's \"params\" may set) and exit");
  try {
    if (!args.parse(argc, argv)) return 0;
    if (!args.str("print-defaults").empty()) {
      std::cout << planner::strategyDefaultsYaml(args.str("print-defaults"));
      return 0;
    }
    if (args.on("list")) {
      std::cout << "bangbang\n";
      for (const auto& name : planner::strategyNames()) std::cout << name << "\n";
      return 0;
    }
    const double default_dt_s = args.num("dt");
    if (!(default_dt_s > 0.0)) throw std::invalid_argument("--dt must be > 0");
    std::string line;
    long line_number = 0;
    long bad_lines = 0;
    while (std::getline(std::cin, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      json out;
      try {
        out = answer(json::parse(line), default_dt_s);
      } catch (const std::exception& error) {
        // json::parse_error and our own invalid_argument both land here: the line is bad,
        // the stream goes on.
        const std::string message = "line " + std::to_string(line_number) + ": " + error.what();
        if (bad_lines == 0) std::cerr << kProgram << ": " << message << std::endl;
        ++bad_lines;
        out = {{"error", message}};
      }
      std::cout << out.dump() << '\n';
    }
    std::cout.flush();
    if (bad_lines > 0) {
      std::cerr << kProgram << ": " << bad_lines << " of " << line_number << " lines were bad"
                << std::endl;
      return 2;
    }
    return 0;
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
