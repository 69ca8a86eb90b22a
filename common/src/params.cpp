#include "navbench/common/params.hpp"

#include <cstdio>
#include <sstream>

namespace navbench::params {

bool Range::contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (lo_open ? !(value > lo) : !(value >= lo)) return false;
  if (hi_open ? !(value < hi) : !(value <= hi)) return false;
  return true;
}

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  const auto num = [](double v) {
    std::ostringstream out;
    out.precision(15);
    out << v;
    return out.str();
  };
  if (has_lo && has_hi) {
    return "in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + num(hi);
  return "";
}

namespace detail {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string formatNumber(double value) {
  if (!std::isfinite(value)) return value != value ? ".nan" : (value > 0 ? ".inf" : "-.inf");
  // The shortest of 15 or 17 significant digits that reads back as the same double: a
  // file written by --print-defaults then gives exactly the defaults.
  std::ostringstream out;
  out.precision(15);
  out << value;
  std::string text = out.str();
  if (std::stod(text) != value) {
    std::ostringstream exact;
    exact.precision(17);
    exact << value;
    text = exact.str();
  }
  // "3.0", not "3": a reader sees which parameters are real numbers
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string formatText(const std::string& text) {
  const bool plain = !text.empty() &&
                     text.find_first_of(":#{}[],&*!|>'\"%@`\n") == std::string::npos &&
                     text.front() != ' ' && text.back() != ' ' && text != "null" &&
                     text != "true" && text != "false" && text != "~";
  if (plain) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c == '\n' ? 'n' : c;
  }
  return quoted + "\"";
}

double parseNumber(const Node& node) {
  if (!node.isScalar()) throw std::invalid_argument("expected a number, got " + node.describe());
  static const char* const kNotFinite[] = {".nan",  ".NaN",  ".NAN",  ".inf",  ".Inf", ".INF",
                                           "-.inf", "-.Inf", "-.INF", "+.inf", "nan",  "inf"};
  for (const char* spelling : kNotFinite) {
    if (node.scalar == spelling) throw std::invalid_argument("must be finite, got " + node.scalar);
  }
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(node.scalar, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != node.scalar.size() || node.scalar.empty()) {
    throw std::invalid_argument("expected a number, got '" + node.scalar + "'");
  }
  if (!std::isfinite(value)) throw std::invalid_argument("must be finite, got " + node.scalar);
  return value;
}

long long parseInteger(const Node& node) {
  if (!node.isScalar()) {
    throw std::invalid_argument("expected an integer, got " + node.describe());
  }
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(node.scalar, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != node.scalar.size() || node.scalar.empty()) {
    throw std::invalid_argument("expected an integer, got '" + node.scalar + "'");
  }
  return value;
}

bool parseFlag(const Node& node) {
  if (node.isScalar()) {
    const std::string& t = node.scalar;
    if (t == "true" || t == "True" || t == "TRUE" || t == "yes" || t == "on") return true;
    if (t == "false" || t == "False" || t == "FALSE" || t == "no" || t == "off") return false;
  }
  throw std::invalid_argument("expected true or false, got " + node.describe());
}

std::string parseText(const Node& node) {
  if (!node.isScalar()) throw std::invalid_argument("expected a word, got " + node.describe());
  return node.scalar;
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t hash) {
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  return hash;
}

void fail(const Node& node, const std::string& path, const std::string& what) {
  throw Error((node.where.empty() ? std::string() : node.where + ": ") +
              (path.empty() ? std::string() : path + ": ") + what);
}

}  // namespace detail

Reader::Reader(const Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (!node_.isNull() && !node_.isMap()) {
    detail::fail(node_, path_, "expected a map of key: value, got " + node_.describe());
  }
}

const Node* Reader::take(const char* key, Need need) {
  known_.emplace_back(key);
  const Node* found = node_.find(key);
  if (found == nullptr && need == kRequired) {
    detail::fail(node_, path(key), "missing (required)");
  }
  return found;
}

void Reader::checkRange(const Node& n, const char* key, double value, const Range& range,
                        const char* unit) const {
  if (range.contains(value)) return;
  const std::string u = unit != nullptr && *unit != '\0' ? std::string(" ") + unit : "";
  detail::fail(n, path(key), "must be " + range.text() + u + ", got " + n.scalar);
}

void Reader::flag(const char* key, bool& field, const char* /*doc*/, Need need) {
  if (const Node* n = take(key, need)) field = convert(*n, key, detail::parseFlag);
}

void Reader::text(const char* key, std::string& field, const char* /*doc*/, Need need) {
  if (const Node* n = take(key, need)) field = convert(*n, key, detail::parseText);
}

void Reader::finish() const {
  for (const auto& [key, value] : node_.fields) {
    bool claimed = false;
    for (const auto& name : known_) claimed = claimed || name == key;
    if (claimed) continue;
    std::string names;
    for (const auto& name : known_) names += (names.empty() ? "" : ", ") + name;
    detail::fail(value, path(key.c_str()), "unknown key (known here: " + names + ")");
  }
}

void Lister::add(const char* key, const char* kind, const char* unit, std::string default_text,
                 std::string range, const char* doc, Need need) {
  out_.push_back(FieldInfo{detail::join(path_, key), kind, unit != nullptr ? unit : "",
                           std::move(default_text), std::move(range), doc != nullptr ? doc : "",
                           need == kRequired});
}

namespace {

// "a.b[2].c" -> {"a", "b[2]", "c"}
std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    out.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) return out;
    start = dot + 1;
  }
}

std::string comment(const FieldInfo& f) {
  std::string text = f.doc;
  if (!f.unit.empty()) text += " [" + f.unit + "]";
  if (!f.range.empty()) text += " (" + f.range + ")";
  if (f.required) text += " (required)";
  return text.empty() ? "" : "  # " + text;
}

bool endsWith(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string toYaml(const std::vector<FieldInfo>& fields) {
  std::string out;
  std::vector<std::string> items_begun;  // "tasks[0]" once its first field is out
  for (const FieldInfo& f : fields) {
    const auto parts = segments(f.path);
    std::string key = parts.back();
    if (endsWith(key, "[]")) continue;  // a blank list item: its fields print as comments
    // A list item's first field takes the "- " (YAML allows the items of a block sequence
    // at the indentation of their key); the fields of a blank item print commented out.
    bool templated = false;
    bool dash = false;
    std::string prefix;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      prefix += (i > 0 ? "." : "") + parts[i];
      templated = templated || endsWith(parts[i], "[]");
      if (i + 2 == parts.size() && parts[i].back() == ']' && !endsWith(parts[i], "[]")) {
        bool begun = false;
        for (const auto& seen : items_begun) begun = begun || seen == prefix;
        if (!begun) {
          items_begun.push_back(prefix);
          dash = true;
        }
      }
    }
    std::string indent(2 * (parts.size() - 1), ' ');
    if (dash) indent.replace(indent.size() - 2, 2, "- ");
    if (templated) indent += "# ";
    const auto bracket = key.find('[');
    if (bracket != std::string::npos) key = key.substr(0, bracket);
    std::string line = indent + key + ":";
    if (f.kind == "list") {
      line += f.default_text.rfind("0 item", 0) == 0 ? " []" : "";
    } else if (f.kind != "section") {
      line += " " + f.default_text;
    }
    out += line + comment(f) + "\n";
  }
  return out;
}

std::string hashFields(const std::vector<FieldInfo>& fields) {
  std::uint64_t hash = detail::fnv1a("navbench-params-1\n");
  for (const FieldInfo& f : fields)
    hash = detail::fnv1a(f.path + "=" + f.default_text + "\n", hash);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace navbench::params
