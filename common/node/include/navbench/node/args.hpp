#pragma once
// A small command-line parser for the nodes: `--name value` options and `--flag`s, each
// declared with its help text, so every node has the same --help and error style.

#include <map>
#include <string>
#include <vector>

namespace navbench::node {

class Args {
 public:
  Args(std::string program, std::string summary);

  // Declares an option with a default value (empty string: no default shown).
  void option(const std::string& name, const std::string& default_value, const std::string& help);
  void flag(const std::string& name, const std::string& help);
  // Declares an option that may be given several times (values() has them in order).
  void repeated(const std::string& name, const std::string& help);

  // Parses argv. Returns false after printing help for --help. Throws
  // std::invalid_argument naming the offending argument otherwise.
  bool parse(int argc, char** argv);

  std::string str(const std::string& name) const;
  double num(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool on(const std::string& name) const;
  // Comma-separated list; empty string gives an empty list.
  std::vector<std::string> list(const std::string& name) const;
  // Every value of a repeated option, in the order given.
  const std::vector<std::string>& values(const std::string& name) const;

  std::string help() const;

 private:
  struct Spec {
    std::string default_value;
    std::string help;
    bool is_flag = false;
    bool repeated = false;
  };
  std::string program_;
  std::string summary_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> repeated_values_;
};

}  // namespace navbench::node
