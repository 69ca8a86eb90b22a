#pragma once
// A plain parameter tree: what a configuration file or a command line says, before any part
// reads it. Libraries take this, never a YAML node; common/ alone parses YAML into it
// (yaml-cpp stays out of every public header). Each node remembers where it came from
// ("scenario.yaml:12", "--set"), so every error can name the file, the line and the key.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace navbench::params {

/// A bad configuration: the message is "WHERE: KEY: WHAT" (WHERE may be empty).
class Error : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Node {
  enum class Kind { kNull, kScalar, kList, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;                                ///< kScalar: the text as written
  std::vector<Node> items;                           ///< kList
  std::vector<std::pair<std::string, Node>> fields;  ///< kMap, in file order
  std::string where;                                 ///< "file:line", "--set", or ""

  static Node makeScalar(std::string text, std::string where = "");
  static Node makeMap(std::string where = "");
  static Node makeList(std::vector<Node> items, std::string where = "");

  bool isNull() const { return kind == Kind::kNull; }
  bool isScalar() const { return kind == Kind::kScalar; }
  bool isList() const { return kind == Kind::kList; }
  bool isMap() const { return kind == Kind::kMap; }
  /// The field `key` of a map, or nullptr (also for a non-map).
  const Node* find(const std::string& key) const;
  Node* find(const std::string& key);
  /// "a map", "a list", "'text'", "nothing": for error messages.
  std::string describe() const;
};

/// Parses YAML text; `source` names it in the nodes' `where` and in errors. Throws Error
/// ("SOURCE:LINE: not valid YAML (...)").
Node parseYaml(const std::string& text, const std::string& source);
/// Reads and parses a file. Throws Error, also when the file cannot be read.
Node loadYamlFile(const std::string& path);

/// Sets the dotted key `path` ("rules.bot_crash.cooldown_s") of `root` to `node`, creating
/// the maps on the way (root may be null). Throws Error when a step is not a map.
void set(Node& root, const std::string& path, Node node);
/// Applies one "--set KEY=VALUE" override (VALUE is YAML: "0.05", "[1, 2]", "true").
/// Throws Error naming the override when it has no '=' or the value is not YAML.
void applyOverride(Node& root, const std::string& assignment);
/// Copies every field of `overlay` onto `base`, map by map (lists and scalars replace).
void merge(Node& base, const Node& overlay);

}  // namespace navbench::params
