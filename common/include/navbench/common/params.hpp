#pragma once
// The one way to declare configurable parameters (docs/parameters.md). A part lists each
// field once, with its name, unit, range and doc, in a `declare` member; reading a
// parameter tree, printing the documented defaults, checking values and the config hash
// all come from that one list:
//
//   struct BotCrashConfig {
//     bool enabled = true;
//     double crash_speed_mps = 1.5;
//     template <class V> void declare(V& v) {
//       v.flag("enabled", enabled, "judge this rule");
//       v.number("crash_speed_mps", crash_speed_mps, "m/s", atLeast(0.0),
//                "SSL rules, Crashing: a foul above this relative speed");
//     }
//   };
//
//   read(config, tree);        // Error "file:12: crash_speed_mps: must be >= 0, got -1"
//   defaultsYaml(config);      // "crash_speed_mps: 1.5  # SSL rules, ... [m/s] (>= 0)"
//   configHash(config);        // 16 hex digits of the effective values
//
// A struct may also have `void validate() const` for checks across fields (throwing
// std::invalid_argument); read() and check() call it. The in-class initialisers are the
// defaults: a part configured in code needs no file.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "navbench/common/param_tree.hpp"

namespace navbench::params {

/// The values a number may take.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double value) const;
  std::string text() const;  ///< "", ">= 0", "> 0", "<= 1", "in [0, 1]"
};
inline Range any() { return {}; }
inline Range atLeast(double lo) { return {lo, Range{}.hi, false, false}; }
inline Range above(double lo) { return {lo, Range{}.hi, true, false}; }
inline Range atMost(double hi) { return {Range{}.lo, hi, false, false}; }
inline Range between(double lo, double hi) { return {lo, hi, false, false}; }

/// The names of an enum field's values, in the order help lists them.
template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

/// How to read and write a value that is no plain number or word (a position [x, y], a
/// robot "blue 3", a list of them): parse throws std::invalid_argument saying what is
/// wrong; format gives the value as one line of YAML.
template <class T>
struct Codec {
  std::function<T(const Node&)> parse;
  std::function<std::string(const T&)> format;
};

enum Need { kOptional = 0, kRequired = 1 };

/// One declared field, as describe() lists it.
struct FieldInfo {
  std::string path;  ///< "rules.bot_crash.crash_speed_mps"; list items as "tasks[]"
  std::string kind;  ///< number, integer, flag, text, choice, value, section, list
  std::string unit;
  std::string default_text;
  std::string range;  ///< Range::text(), or the choices "own|opponent|both"
  std::string doc;
  bool required = false;
};

namespace detail {

std::string join(const std::string& path, const std::string& key);
std::string index(const std::string& path, std::size_t i);
std::string formatNumber(double value);
std::string formatText(const std::string& text);
// Each throws std::invalid_argument saying what was expected and what was found.
double parseNumber(const Node& node);
long long parseInteger(const Node& node);
bool parseFlag(const Node& node);
std::string parseText(const Node& node);
std::uint64_t fnv1a(const std::string& text, std::uint64_t hash = 1469598103934665603ULL);
[[noreturn]] void fail(const Node& node, const std::string& path, const std::string& what);

template <class S, class = void>
struct HasValidate : std::false_type {};
template <class S>
struct HasValidate<S, std::void_t<decltype(std::declval<const S&>().validate())>> : std::true_type {
};

template <class S>
void validateStruct(const S& value, const Node& node, const std::string& path) {
  if constexpr (HasValidate<S>::value) {
    try {
      value.validate();
    } catch (const std::invalid_argument& error) {
      fail(node, path, error.what());
    }
  }
}

template <class T>
std::string formatInteger(T value) {
  return std::to_string(value);
}

}  // namespace detail

/// Reads a map node into declared fields; the visitor behind read().
class Reader {
 public:
  Reader(const Node& node, std::string path);

  template <class T>
  void number(const char* key, T& field, const char* unit, Range range, const char* doc,
              Need need = kOptional) {
    if (const Node* n = take(key, need)) {
      const double value = convert(*n, key, detail::parseNumber);
      checkRange(*n, key, value, range, unit);
      field = static_cast<T>(value);
    }
    (void)doc;
  }
  template <class T>
  void integer(const char* key, T& field, const char* unit, Range range, const char* doc,
               Need need = kOptional) {
    if (const Node* n = take(key, need)) {
      const long long value = convert(*n, key, detail::parseInteger);
      checkRange(*n, key, static_cast<double>(value), range, unit);
      field = static_cast<T>(value);
    }
    (void)doc;
  }
  void flag(const char* key, bool& field, const char* doc, Need need = kOptional);
  void text(const char* key, std::string& field, const char* doc, Need need = kOptional);
  template <class E>
  void choice(const char* key, E& field, const Choices<E>& choices, const char* doc,
              Need need = kOptional) {
    if (const Node* n = take(key, need)) {
      const std::string name = convert(*n, key, detail::parseText);
      for (const auto& [choice_name, value] : choices) {
        if (choice_name == name) {
          field = value;
          return;
        }
      }
      std::string names;
      for (const auto& entry : choices) names += (names.empty() ? "" : ", ") + entry.first;
      detail::fail(*n, path(key), "expected one of " + names + ", got '" + name + "'");
    }
    (void)doc;
  }
  template <class T>
  void optional(const char* key, std::optional<T>& field, const char* unit, Range range,
                const char* doc) {
    if (const Node* n = take(key, kOptional)) {
      if (n->isNull()) {
        field.reset();
        return;
      }
      T value{};
      integer(key, value, unit, range, doc);
      field = value;
    }
  }
  template <class T>
  void value(const char* key, T& field, const Codec<T>& codec, const char* doc,
             Need need = kOptional) {
    if (const Node* n = take(key, need)) field = convert(*n, key, codec.parse);
    (void)doc;
  }
  template <class S>
  void section(const char* key, S& field, const char* doc, Need need = kOptional) {
    if (const Node* n = take(key, need)) readInto(field, *n, path(key));
    (void)doc;
  }
  template <class S>
  void list(const char* key, std::vector<S>& field, const char* doc, Need need = kOptional) {
    const Node* n = take(key, need);
    if (n == nullptr) return;
    if (!n->isList()) detail::fail(*n, path(key), "expected a list, got " + n->describe());
    field.clear();
    for (std::size_t i = 0; i < n->items.size(); ++i) {
      S item{};
      readInto(item, n->items[i], detail::index(path(key), i));
      field.push_back(std::move(item));
    }
    (void)doc;
  }

  /// Throws Error for every key of the map no field claimed (naming the known ones).
  void finish() const;

  template <class S>
  static void readInto(S& target, const Node& node, const std::string& path) {
    Reader reader(node, path);
    target.declare(reader);
    reader.finish();
    detail::validateStruct(target, node, path);
  }

 private:
  const Node* take(const char* key, Need need);
  std::string path(const char* key) const { return detail::join(path_, key); }
  void checkRange(const Node& n, const char* key, double value, const Range& range,
                  const char* unit) const;
  template <class F>
  auto convert(const Node& n, const char* key, const F& parse) const -> decltype(parse(n)) {
    try {
      return parse(n);
    } catch (const Error&) {
      throw;
    } catch (const std::invalid_argument& error) {
      detail::fail(n, path(key), error.what());
    }
  }

  const Node& node_;
  std::string path_;
  std::vector<std::string> known_;
};

/// Walks declared fields with their current values; the visitor behind describe(),
/// defaultsYaml() and configHash().
class Lister {
 public:
  explicit Lister(std::string path, std::vector<FieldInfo>& out)
      : path_(std::move(path)), out_(out) {}

  template <class T>
  void number(const char* key, T& field, const char* unit, Range range, const char* doc,
              Need need = kOptional) {
    add(key, "number", unit, detail::formatNumber(static_cast<double>(field)), range.text(), doc,
        need);
  }
  template <class T>
  void integer(const char* key, T& field, const char* unit, Range range, const char* doc,
               Need need = kOptional) {
    add(key, "integer", unit, detail::formatInteger(field), range.text(), doc, need);
  }
  void flag(const char* key, bool& field, const char* doc, Need need = kOptional) {
    add(key, "flag", "", field ? "true" : "false", "true|false", doc, need);
  }
  void text(const char* key, std::string& field, const char* doc, Need need = kOptional) {
    add(key, "text", "", detail::formatText(field), "", doc, need);
  }
  template <class E>
  void choice(const char* key, E& field, const Choices<E>& choices, const char* doc,
              Need need = kOptional) {
    std::string names, current;
    for (const auto& [name, value] : choices) {
      names += (names.empty() ? "" : "|") + name;
      if (value == field) current = name;
    }
    add(key, "choice", "", current, names, doc, need);
  }
  template <class T>
  void optional(const char* key, std::optional<T>& field, const char* unit, Range range,
                const char* doc) {
    add(key, "integer", unit, field ? detail::formatInteger(*field) : "null",
        range.text().empty() ? "or null" : range.text() + " or null", doc, kOptional);
  }
  template <class T>
  void value(const char* key, T& field, const Codec<T>& codec, const char* doc,
             Need need = kOptional) {
    add(key, "value", "", codec.format(field), "", doc, need);
  }
  template <class S>
  void section(const char* key, S& field, const char* doc, Need need = kOptional) {
    add(key, "section", "", "", "", doc, need);
    Lister inner(detail::join(path_, key), out_);
    field.declare(inner);
  }
  template <class S>
  void list(const char* key, std::vector<S>& field, const char* doc, Need need = kOptional) {
    add(key, "list", "", std::to_string(field.size()) + " item(s)", "", doc, need);
    for (std::size_t i = 0; i < field.size(); ++i) {
      Lister inner(detail::index(detail::join(path_, key), i), out_);
      field[i].declare(inner);
    }
    S blank{};  // the fields an item may have, with their defaults
    Lister inner(detail::join(path_, key) + "[]", out_);
    blank.declare(inner);
  }

 private:
  void add(const char* key, const char* kind, const char* unit, std::string default_text,
           std::string range, const char* doc, Need need);
  std::string path_;
  std::vector<FieldInfo>& out_;
};

/// Reads the map `tree` into `target`, whose current values are the defaults. Throws Error
/// ("WHERE: KEY: WHAT") for an unknown key, a value of the wrong kind or out of range, a
/// missing required key, or a failed validate().
template <class S>
void read(S& target, const Node& tree, const std::string& path = "") {
  Reader::readInto(target, tree, path);
}

/// Every field of `value` (sections and list items expanded), in declaration order.
template <class S>
std::vector<FieldInfo> describe(const S& value) {
  S copy = value;
  std::vector<FieldInfo> out;
  Lister lister("", out);
  copy.declare(lister);
  return out;
}

/// The current values as YAML, one `key: value  # doc [unit] (range)` line per field and a
/// nested block per section: what --print-defaults prints, and a valid file to start from.
std::string toYaml(const std::vector<FieldInfo>& fields);
template <class S>
std::string defaultsYaml(const S& value) {
  return toYaml(describe(value));
}

/// 16 hex digits over every field's path and value: equal configurations hash equal.
std::string hashFields(const std::vector<FieldInfo>& fields);
template <class S>
std::string configHash(const S& value) {
  return hashFields(describe(value));
}

/// Checks the current values against the declared ranges and validate() (for a
/// configuration built in code). Throws Error naming `what` and the field.
template <class S>
void check(const S& value, const std::string& what) {
  // Writing the values out and reading them back applies every declared check once.
  S copy{};
  read(copy, parseYaml(defaultsYaml(value), what));
}

}  // namespace navbench::params
