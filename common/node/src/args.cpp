#include "navbench/node/args.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace navbench::node {

Args::Args(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void Args::option(const std::string& name, const std::string& default_value,
                  const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{default_value, help, false};
}

void Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, true};
}

void Args::repeated(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, false, true};
  repeated_values_[name];
}

bool Args::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2);
    std::string value;
    const auto eq = name.find('=');
    bool has_value = false;
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const auto it = specs_.find(name);
    if (it == specs_.end()) throw std::invalid_argument("unknown option '--" + name + "'");
    if (it->second.is_flag) {
      if (has_value) throw std::invalid_argument("flag '--" + name + "' takes no value");
      values_[name] = "1";
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) throw std::invalid_argument("option '--" + name + "' needs a value");
      value = argv[++i];
    }
    if (it->second.repeated) {
      repeated_values_[name].push_back(value);
    } else {
      values_[name] = value;
    }
  }
  return true;
}

std::string Args::str(const std::string& name) const {
  const auto spec = specs_.find(name);
  if (spec == specs_.end()) throw std::logic_error("undeclared option '" + name + "'");
  const auto it = values_.find(name);
  return it != values_.end() ? it->second : spec->second.default_value;
}

double Args::num(const std::string& name) const {
  const std::string text = str(name);
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(value)) {
    throw std::invalid_argument("option '--" + name + "' needs a finite number, got '" + text +
                                "'");
  }
  return value;
}

long long Args::integer(const std::string& name) const {
  const std::string text = str(name);
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) {
    throw std::invalid_argument("option '--" + name + "' needs an integer, got '" + text + "'");
  }
  return value;
}

bool Args::on(const std::string& name) const { return values_.count(name) > 0; }

const std::vector<std::string>& Args::values(const std::string& name) const {
  const auto it = repeated_values_.find(name);
  if (it == repeated_values_.end())
    throw std::logic_error("undeclared repeated option '" + name + "'");
  return it->second;
}

std::vector<std::string> Args::list(const std::string& name) const {
  std::vector<std::string> items;
  std::stringstream stream(str(name));
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

std::string Args::help() const {
  std::ostringstream out;
  out << "usage: " << program_ << " [options]\n\n" << summary_ << "\n\noptions:\n";
  for (const auto& name : order_) {
    const Spec& spec = specs_.at(name);
    std::string left = "  --" + name + (spec.is_flag ? "" : " VALUE");
    out << left;
    if (left.size() < 28)
      out << std::string(28 - left.size(), ' ');
    else
      out << "\n" << std::string(28, ' ');
    out << spec.help;
    if (spec.repeated) out << " (repeatable)";
    if (!spec.is_flag && !spec.default_value.empty())
      out << " (default: " << spec.default_value << ")";
    out << "\n";
  }
  out << "  --help                    show this help\n";
  return out.str();
}

}  // namespace navbench::node
