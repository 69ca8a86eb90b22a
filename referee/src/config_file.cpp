#include "navbench/referee/config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace navbench::referee {

namespace {

// A mapping whose keys must all be known: each key is read by one handler, and any key
// left over is an error (a typo must not silently fall back to the default).
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& where)
      : node_(node), path_(std::move(path)), where_(where) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(path_, "must be a mapping");
  }

  void number(const std::string& key, double& out) {
    handlers_[key] = [this, key, &out](const YAML::Node& value) { out = as<double>(key, value); };
  }
  void integer(const std::string& key, int& out) {
    handlers_[key] = [this, key, &out](const YAML::Node& value) { out = as<int>(key, value); };
  }
  void boolean(const std::string& key, bool& out) {
    handlers_[key] = [this, key, &out](const YAML::Node& value) { out = as<bool>(key, value); };
  }
  void optionalInteger(const std::string& key, std::optional<int>& out) {
    handlers_[key] = [this, key, &out](const YAML::Node& value) {
      if (value.IsNull()) {
        out.reset();
      } else {
        out = as<int>(key, value);
      }
    };
  }
  void text(const std::string& key, std::function<void(const std::string&)> apply) {
    handlers_[key] = [this, key, apply](const YAML::Node& value) {
      const std::string s = as<std::string>(key, value);
      try {
        apply(s);
      } catch (const std::invalid_argument& error) {
        fail(full(key), error.what());
      }
    };
  }
  void section(const std::string& key, std::function<void(Section&)> fill) {
    handlers_[key] = [this, key, fill](const YAML::Node& value) {
      Section child(value, full(key), where_);
      fill(child);
      child.apply();
    };
  }

  void apply() {
    if (!node_ || node_.IsNull()) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      const auto handler = handlers_.find(key);
      if (handler == handlers_.end()) {
        std::string known;
        for (const auto& [name, unused] : handlers_) known += (known.empty() ? "" : ", ") + name;
        fail(full(key), "unknown key (known here: " + known + ")");
      }
      handler->second(entry.second);
    }
  }

 private:
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw std::invalid_argument(where_ + ": " + key + ": " + why);
  }

  template <class T>
  T as(const std::string& key, const YAML::Node& value) const {
    try {
      if (!value.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      return value.as<T>();
    } catch (const YAML::Exception&) {
      const std::string shown = value.IsScalar() ? value.Scalar() : std::string("<map/list>");
      fail(full(key), "bad value '" + shown + "'");
    }
  }

  YAML::Node node_;
  std::string path_;
  const std::string& where_;
  std::map<std::string, std::function<void(const YAML::Node&)>> handlers_;
};

GamePhase parsePhase(const std::string& name) {
  if (name == "HALT") return GamePhase::kHalt;
  if (name == "STOP") return GamePhase::kStop;
  if (name == "RUNNING") return GamePhase::kRunning;
  throw std::invalid_argument("expected HALT, STOP or RUNNING, got '" + name + "'");
}

InvasionAreas parseAreas(const std::string& name) {
  if (name == "own") return InvasionAreas::kOwn;
  if (name == "opponent") return InvasionAreas::kOpponent;
  if (name == "both") return InvasionAreas::kBoth;
  throw std::invalid_argument("expected own, opponent or both, got '" + name + "'");
}

}  // namespace

RefereeSettings parseRefereeSettings(const std::string& yaml_text, const std::string& where,
                                     const FieldGeometry& field) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(where + ": not valid YAML (" + error.msg + ", line " +
                                std::to_string(error.mark.line + 1) + ")");
  }
  RefereeSettings settings;
  RefereeConfig& c = settings.referee;
  c.field = field;
  Section top(root, "", where);
  top.number("contact_distance_m", c.contact_distance_m);
  top.text("initial_phase", [&c](const std::string& s) { c.initial_phase = parsePhase(s); });
  top.section("reducer", [&c](Section& s) {
    s.integer("fouls_per_yellow_card", c.reducer.fouls_per_yellow_card);
    s.number("yellow_card_duration_s", c.reducer.yellow_card_duration_s);
    s.integer("active_yellow_cards_for_red", c.reducer.active_yellow_cards_for_red);
    s.boolean("invasion_is_foul", c.reducer.invasion_is_foul);
    s.boolean("halt_motion_is_foul", c.reducer.halt_motion_is_foul);
  });
  top.section("rules", [&c](Section& rules) {
    rules.section("bot_crash", [&c](Section& s) {
      BotCrashConfig& r = c.rules.bot_crash;
      s.boolean("enabled", r.enabled);
      s.number("crash_speed_mps", r.crash_speed_mps);
      s.number("drawn_speed_diff_mps", r.drawn_speed_diff_mps);
      s.number("cooldown_s", r.cooldown_s);
      s.boolean("include_same_team", r.include_same_team);
    });
    rules.section("defense_area_invasion", [&c](Section& s) {
      DefenseAreaInvasionConfig& r = c.rules.defense_area_invasion;
      s.boolean("enabled", r.enabled);
      s.text("areas", [&r](const std::string& v) { r.areas = parseAreas(v); });
      s.number("recount_period_s", r.recount_period_s);
      s.number("tolerance_m", r.tolerance_m);
      s.number("exit_hysteresis_m", r.exit_hysteresis_m);
      s.optionalInteger("keeper_id_blue", r.keeper_id_blue);
      s.optionalInteger("keeper_id_yellow", r.keeper_id_yellow);
    });
    rules.section("attacker_too_close_to_defense_area", [&c](Section& s) {
      AttackerTooCloseToDefenseAreaConfig& r = c.rules.attacker_too_close_to_defense_area;
      s.boolean("enabled", r.enabled);
      s.number("margin_m", r.margin_m);
      s.number("grace_s", r.grace_s);
    });
    rules.section("bot_too_fast_in_stop", [&c](Section& s) {
      BotTooFastInStopConfig& r = c.rules.bot_too_fast_in_stop;
      s.boolean("enabled", r.enabled);
      s.number("speed_limit_mps", r.speed_limit_mps);
      s.number("grace_s", r.grace_s);
      s.number("persistence_s", r.persistence_s);
    });
    rules.section("halt_motion", [&c](Section& s) {
      HaltMotionConfig& r = c.rules.halt_motion;
      s.boolean("enabled", r.enabled);
      s.number("speed_threshold_mps", r.speed_threshold_mps);
      s.number("grace_s", r.grace_s);
    });
  });
  top.section("vision_filter", [&settings](Section& s) {
    VisionFilterConfig& f = settings.vision_filter;
    s.number("measurement_sigma_m", f.measurement_sigma_m);
    s.number("acceleration_sigma_mps2", f.acceleration_sigma_mps2);
    s.number("initial_velocity_sigma_mps", f.initial_velocity_sigma_mps);
    s.number("max_coast_s", f.max_coast_s);
  });
  top.apply();
  try {
    validate(settings.referee);
    validate(settings.vision_filter);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(where + ": " + error.what());
  }
  return settings;
}

RefereeSettings loadRefereeSettings(const std::string& path, const FieldGeometry& field) {
  std::ifstream file(path);
  if (!file) throw std::invalid_argument("cannot read referee config " + path);
  std::stringstream text;
  text << file.rdbuf();
  return parseRefereeSettings(text.str(), path, field);
}

}  // namespace navbench::referee
