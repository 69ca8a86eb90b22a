#include "navbench/common/param_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace navbench::params {
namespace {

std::string lineOf(const std::string& source, const YAML::Mark& mark) {
  return mark.line >= 0 ? source + ":" + std::to_string(mark.line + 1) : source;
}

Node convert(const YAML::Node& yaml, const std::string& source) {
  Node out;
  out.where = lineOf(source, yaml.Mark());
  switch (yaml.Type()) {
    case YAML::NodeType::Scalar:
      out.kind = Node::Kind::kScalar;
      out.scalar = yaml.Scalar();
      break;
    case YAML::NodeType::Sequence:
      out.kind = Node::Kind::kList;
      for (const auto& item : yaml) out.items.push_back(convert(item, source));
      break;
    case YAML::NodeType::Map:
      out.kind = Node::Kind::kMap;
      for (const auto& entry : yaml) {
        if (!entry.first.IsScalar()) {
          throw Error(lineOf(source, entry.first.Mark()) + ": a key must be a plain word");
        }
        const std::string key = entry.first.Scalar();
        if (out.find(key) != nullptr) {
          throw Error(lineOf(source, entry.first.Mark()) + ": " + key + ": given twice");
        }
        out.fields.emplace_back(key, convert(entry.second, source));
      }
      break;
    default:
      break;  // null or undefined
  }
  return out;
}

}  // namespace

Node Node::makeScalar(std::string text, std::string where) {
  Node node;
  node.kind = Kind::kScalar;
  node.scalar = std::move(text);
  node.where = std::move(where);
  return node;
}

Node Node::makeMap(std::string where) {
  Node node;
  node.kind = Kind::kMap;
  node.where = std::move(where);
  return node;
}

Node Node::makeList(std::vector<Node> items, std::string where) {
  Node node;
  node.kind = Kind::kList;
  node.items = std::move(items);
  node.where = std::move(where);
  return node;
}

const Node* Node::find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& [name, value] : fields) {
    if (name == key) return &value;
  }
  return nullptr;
}

Node* Node::find(const std::string& key) {
  return const_cast<Node*>(static_cast<const Node*>(this)->find(key));
}

std::string Node::describe() const {
  switch (kind) {
    case Kind::kMap:
      return "a map";
    case Kind::kList:
      return "a list";
    case Kind::kScalar:
      return "'" + scalar + "'";
    default:
      return "nothing";
  }
}

Node parseYaml(const std::string& text, const std::string& source) {
  try {
    return convert(YAML::Load(text), source);
  } catch (const YAML::Exception& error) {
    throw Error(lineOf(source, error.mark) + ": not valid YAML (" + error.msg + ")");
  }
}

Node loadYamlFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw Error(path + ": cannot be read");
  std::stringstream text;
  text << file.rdbuf();
  return parseYaml(text.str(), path);
}

void set(Node& root, const std::string& path, Node node) {
  Node* at = &root;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot - start);
    if (key.empty()) throw Error(node.where + ": '" + path + "' is no dotted key");
    if (at->isNull()) *at = Node::makeMap(node.where);
    if (!at->isMap()) {
      throw Error(node.where + ": " + path + ": '" + path.substr(0, start - 1) +
                  "' is not a section");
    }
    Node* next = at->find(key);
    if (next == nullptr) {
      at->fields.emplace_back(key, Node{});
      next = &at->fields.back().second;
    }
    if (dot == std::string::npos) {
      *next = std::move(node);
      return;
    }
    at = next;
    start = dot + 1;
  }
}

void applyOverride(Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("--set " + assignment + ": expected KEY=VALUE, e.g. rules.bot_crash.cooldown_s=1");
  }
  const std::string where = "--set " + assignment;
  Node value = parseYaml(assignment.substr(eq + 1), where);
  // every node of the value says it came from this override
  std::vector<Node*> todo{&value};
  while (!todo.empty()) {
    Node* n = todo.back();
    todo.pop_back();
    n->where = where;
    for (auto& item : n->items) todo.push_back(&item);
    for (auto& [key, field] : n->fields) todo.push_back(&field);
  }
  if (eq + 1 == assignment.size()) value = Node::makeScalar("", where);  // KEY= : empty text
  set(root, assignment.substr(0, eq), std::move(value));
}

void merge(Node& base, const Node& overlay) {
  if (!overlay.isMap() || !base.isMap()) {
    if (!overlay.isNull()) base = overlay;
    return;
  }
  for (const auto& [key, value] : overlay.fields) {
    Node* existing = base.find(key);
    if (existing == nullptr) {
      base.fields.emplace_back(key, value);
    } else {
      merge(*existing, value);
    }
  }
}

}  // namespace navbench::params
