#include "drnsim/core/yaml_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "drnsim/core/error.h"

namespace drnsim {
namespace {

std::string TypeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

}  // namespace

std::string DescribeNode(const YAML::Node& node) {
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  return TypeName(node);
}

YamlMap YamlMap::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, 0, "", "a file that cannot be opened", "a readable YAML file");
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadString(ss.str(), path);
}

YamlMap YamlMap::LoadString(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                    fmt::format("invalid YAML ({})", e.msg), "a well-formed YAML document");
  }
  if (!root.IsMap()) {
    ThrowInputError(file, 0, "", root.IsNull() ? "an empty document" : TypeName(root),
                    "a YAML mapping at the top level");
  }
  return YamlMap(root, file, "");
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      read_(std::make_shared<std::set<std::string>>()) {}

int YamlMap::line() const { return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }

int YamlMap::LineOf(const std::string& key) const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.Scalar() == key) {
      int l = it->first.Mark().line;
      return l >= 0 ? l + 1 : line();
    }
  }
  return line();
}

std::string YamlMap::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlMap::Has(const std::string& key) const {
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.Scalar() == key) return true;
  return false;
}

YAML::Node YamlMap::Lookup(const std::string& key) {
  read_->insert(key);
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

void YamlMap::Fail(const std::string& key, const std::string& got,
                   const std::string& expected) const {
  ThrowInputError(file_, LineOf(key), KeyPath(key), got, expected);
}

void YamlMap::FailHere(const std::string& got, const std::string& expected) const {
  ThrowInputError(file_, line(), path_, got, expected);
}

double YamlMap::GetDouble(const std::string& key, std::optional<double> fallback) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "nothing (the key is missing)", "a number");
  }
  if (!n.IsScalar()) Fail(key, TypeName(n), "a number");
  const std::string& s = n.Scalar();
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    Fail(key, DescribeNode(n), "a finite number");
  return v;
}

int YamlMap::GetInt(const std::string& key, std::optional<int> fallback) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "nothing (the key is missing)", "an integer");
  }
  if (!n.IsScalar()) Fail(key, TypeName(n), "an integer");
  const std::string& s = n.Scalar();
  char* end = nullptr;
  long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || v < -2147483647L || v > 2147483647L)
    Fail(key, DescribeNode(n), "an integer");
  return static_cast<int>(v);
}

bool YamlMap::GetBool(const std::string& key, std::optional<bool> fallback) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "nothing (the key is missing)", "true or false");
  }
  if (!n.IsScalar()) Fail(key, TypeName(n), "true or false");
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "yes") return true;
  if (s == "false" || s == "False" || s == "no") return false;
  Fail(key, DescribeNode(n), "true or false");
}

std::string YamlMap::GetString(const std::string& key, std::optional<std::string> fallback) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "nothing (the key is missing)", "a string");
  }
  if (!n.IsScalar()) Fail(key, TypeName(n), "a string");
  return n.Scalar();
}

std::vector<double> YamlMap::GetNumberList(const std::string& key, size_t expected_size,
                                           std::optional<std::vector<double>> fallback) {
  YAML::Node n = Lookup(key);
  std::string want = expected_size ? fmt::format("a list of {} numbers", expected_size)
                                   : std::string("a list of numbers");
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "nothing (the key is missing)", want);
  }
  if (!n.IsSequence()) Fail(key, DescribeNode(n), want);
  if (expected_size && n.size() != expected_size)
    Fail(key, fmt::format("a list of {} items", n.size()), want);
  std::vector<double> out;
  for (const auto& e : n) {
    if (!e.IsScalar()) Fail(key, fmt::format("an item that is {}", TypeName(e)), want);
    const std::string& s = e.Scalar();
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      Fail(key, fmt::format("item '{}'", s), want);
    out.push_back(v);
  }
  return out;
}

YamlMap YamlMap::GetMap(const std::string& key) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined() || n.IsNull())
    return YamlMap(YAML::Node(YAML::NodeType::Map), file_, KeyPath(key));
  if (!n.IsMap()) Fail(key, TypeName(n), "a mapping");
  return YamlMap(n, file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::GetMapList(const std::string& key) {
  YAML::Node n = Lookup(key);
  std::vector<YamlMap> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) Fail(key, TypeName(n), "a list of mappings");
  for (size_t i = 0; i < n.size(); ++i) {
    std::string p = fmt::format("{}[{}]", KeyPath(key), i);
    if (!n[i].IsMap()) {
      int l = n[i].Mark().line >= 0 ? n[i].Mark().line + 1 : LineOf(key);
      ThrowInputError(file_, l, p, DescribeNode(n[i]), "a mapping");
    }
    out.emplace_back(n[i], file_, p);
  }
  return out;
}

std::vector<std::pair<std::string, YAML::Node>> YamlMap::GetNamedEntries(const std::string& key) {
  YAML::Node n = Lookup(key);
  std::vector<std::pair<std::string, YAML::Node>> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsMap()) Fail(key, TypeName(n), "a mapping of names");
  for (auto it = n.begin(); it != n.end(); ++it) out.emplace_back(it->first.Scalar(), it->second);
  return out;
}

void YamlMap::Finish() const {
  std::set<std::string> known = *read_;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!known.count(k)) {
      std::string list;
      for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
      int l = it->first.Mark().line >= 0 ? it->first.Mark().line + 1 : line();
      ThrowInputError(
          file_, l, KeyPath(k), "an unknown key",
          known.empty() ? std::string("no keys here") : fmt::format("one of: {}", list));
    }
  }
}

}  // namespace drnsim
