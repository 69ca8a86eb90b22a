// The obstacle sections of a scenario: swaps (others: swap) and marking (others: marking).

#include <set>

#include "scenario_resolver.hpp"

namespace navbench::coach {

namespace {

std::string indexed(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// A marking wave's default timeout: marking.task_timeout_s, else the top level's, else 10 s.
constexpr double kMarkingTimeoutS = 10.0;

}  // namespace

void ScenarioResolver::resolveSwaps() {
  if (file_.others != OthersBehaviour::kSwap) return;
  const auto& schedule = file_.swaps.schedule;
  if (schedule.empty()) fail("swaps.schedule", "must list at least one swap");
  s_.swaps.repeat = file_.swaps.repeat;
  double total_s = 0.0;
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    const std::string path = indexed("swaps.schedule", i) + ".swap";
    Swap swap;
    swap.after_s = schedule[i].after_s;
    total_s += swap.after_s;
    swap.a = schedule[i].swap.first;
    swap.b = schedule[i].swap.second;
    if (swap.a == swap.b) fail(path, "a robot cannot swap with itself");
    placed(indexed(path, 0), swap.a);
    notMeasured(indexed(path, 0), swap.a);
    placed(indexed(path, 1), swap.b);
    notMeasured(indexed(path, 1), swap.b);
    s_.swaps.swaps.push_back(swap);
  }
  if (s_.swaps.repeat && total_s <= 0.0) {
    fail("swaps.schedule", "a repeating schedule needs some after_s > 0");
  }
}

void ScenarioResolver::checkMarkingRobots(const MarkingSection& m) const {
  std::set<RobotKey> seen;
  for (const bool defenders : {true, false}) {
    const std::string role = defenders ? "defenders" : "attackers";
    const Team want = defenders ? Team::kBlue : Team::kYellow;
    const auto& robots = defenders ? m.defenders : m.attackers;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string path = indexed("marking." + role, i);
      placed(path, robots[i]);
      if (robots[i].team != want) fail(path, role + " must be " + teamName(want) + " robots");
      if (!seen.insert(robots[i]).second) {
        fail(path, robotRefName(robots[i]) + " is listed twice");
      }
    }
  }
  if (m.defenders.empty()) fail("marking.defenders", "must not be empty");
  if (m.attackers.size() < m.defenders.size()) {
    fail("marking.attackers", "needs at least as many attackers as defenders (" +
                                  std::to_string(m.defenders.size()) + ")");
  }
}

void ScenarioResolver::resolveMarking() {
  if (file_.others != OthersBehaviour::kMarking) return;
  const MarkingSection& m = file_.marking;
  checkMarkingRobots(m);
  if (m.risk_outer_m <= m.risk_inner_m) {
    fail("marking.risk_outer_m", "must be greater than risk_inner_m", "marking");
  }
  MarkingSetup setup;
  setup.defenders = m.defenders;
  setup.attackers = m.attackers;
  setup.mark_distance_m = m.mark_distance_m;
  setup.risk_inner_m = m.risk_inner_m;
  setup.risk_outer_m = m.risk_outer_m;
  setup.retarget_threshold_m = m.retarget_threshold_m;
  setup.task_timeout_s = m.task_timeout_s.value_or(file_.task_timeout_s.value_or(kMarkingTimeoutS));
  resolveWaves(setup);
  s_.marking = setup;
}

void ScenarioResolver::resolveWaves(MarkingSetup& setup) const {
  const auto& waves = file_.marking.waves;
  if (waves.empty()) fail("marking.waves", "must list at least one wave");
  const double min_gap_m = 2.0 * s_.field.robot_radius_m;
  for (std::size_t w = 0; w < waves.size(); ++w) {
    const std::string path = indexed("marking.waves", w);
    if (waves[w].size() != setup.attackers.size()) {
      fail(path, "expected one point per attacker (" + std::to_string(setup.attackers.size()) +
                     "), got " + std::to_string(waves[w].size()));
    }
    for (std::size_t i = 0; i < waves[w].size(); ++i) {
      const std::string point_path = indexed(path, i);
      const Vec2& p = waves[w][i];
      inField(point_path, p);
      outsideDefenseAreas(point_path, p);
      for (std::size_t j = 0; j < i; ++j) {
        if ((waves[w][j] - p).norm() < min_gap_m) {
          fail(point_path, formatForMessage(p) + " overlaps the point of attacker " +
                               std::to_string(j) + " " + formatForMessage(waves[w][j]));
        }
      }
    }
    setup.waves.push_back(waves[w]);
  }
}

}  // namespace navbench::coach
