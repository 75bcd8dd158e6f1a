// Strict YAML reading: every key a reader does not consume is an error ("unknown key"), every
// type mismatch names the file, the line and the key's dotted path. Modelled on Drake's
// YAML visitor that rejects unknown keys.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace drnsim {

/// A YAML mapping being read by a parser. Call Finish() once every known key was read: any
/// key left unread is reported as unknown, with the keys that were expected.
class YamlMap {
 public:
  /// Parses `path`; throws InputError if it cannot be read or is not a mapping.
  static YamlMap LoadFile(const std::string& path);
  /// Parses a YAML document held in memory (`file` only names it in messages).
  static YamlMap LoadString(const std::string& text, const std::string& file);

  YamlMap(YAML::Node node, std::string file, std::string path);

  bool Has(const std::string& key) const;
  double GetDouble(const std::string& key, std::optional<double> fallback = std::nullopt);
  int GetInt(const std::string& key, std::optional<int> fallback = std::nullopt);
  bool GetBool(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string GetString(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  /// A fixed-length list of numbers, e.g. a 3-vector.
  template <size_t N>
  std::array<double, N> GetVector(const std::string& key,
                                  std::optional<std::array<double, N>> fallback = std::nullopt) {
    std::vector<double> v =
        GetNumberList(key, N,
                      fallback ? std::optional<std::vector<double>>(
                                     std::vector<double>(fallback->begin(), fallback->end()))
                               : std::nullopt);
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  std::vector<double> GetNumberList(const std::string& key, size_t expected_size,
                                    std::optional<std::vector<double>> fallback);

  YamlMap GetMap(const std::string& key);
  /// A list of mappings (empty if the key is absent).
  std::vector<YamlMap> GetMapList(const std::string& key);
  /// A mapping whose keys are free names (e.g. materials): returns (name, child node).
  std::vector<std::pair<std::string, YAML::Node>> GetNamedEntries(const std::string& key);

  /// Reports unknown keys. Throws InputError naming the first one and the expected keys.
  void Finish() const;

  /// Throws InputError for `key` (value `got`, `expected`) at the key's line.
  [[noreturn]] void Fail(const std::string& key, const std::string& got,
                         const std::string& expected) const;
  /// Throws InputError at the mapping itself (no single key at fault).
  [[noreturn]] void FailHere(const std::string& got, const std::string& expected) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const;
  int LineOf(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Lookup(const std::string& key);
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> read_;
};

/// A short printable rendering of a scalar or node for error messages.
std::string DescribeNode(const YAML::Node& node);

}  // namespace drnsim
