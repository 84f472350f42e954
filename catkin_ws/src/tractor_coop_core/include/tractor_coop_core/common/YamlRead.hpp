#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

namespace tractor_coop {

/// Reads config values from YAML with errors that name the full parameter path
/// ("tractors.rt1.footprint.l_width") and the offending value. The one way config is read in
/// the core; nodes use the same names for their ROS parameters.
class YamlReader {
 public:
  /// `path` is the dotted name of `node` itself ("" for the document root).
  YamlReader(YAML::Node node, std::string path);

  /// Loads a file; a missing, unparsable or empty file, a root that is not a map, a key given
  /// twice in one map or a key that is a list or map is an InvalidInput naming the file.
  static YamlReader fromFile(const std::string& file);
  /// The same checks on YAML text; `what` names it in messages.
  static YamlReader fromText(const std::string& text, const std::string& what);

  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  bool has(const std::string& key) const;
  /// Dotted name of a child key.
  std::string name(const std::string& key) const;

  YamlReader child(const std::string& key) const;  ///< required map child
  double getDouble(const std::string& key) const;  ///< required, finite
  double getDouble(const std::string& key, double fallback) const;
  int getInt(const std::string& key) const;
  int getInt(const std::string& key, int fallback) const;
  /// Range-checked reads (requireInRange / requireIntInRange on the dotted name); a fallback is
  /// checked as well, so a print of the checked ranges lists keys left at their default too.
  double getDoubleIn(const std::string& key, double lo, double hi) const;
  double getDoubleIn(const std::string& key, double lo, double hi, double fallback) const;
  int getIntIn(const std::string& key, int lo, int hi) const;
  int getIntIn(const std::string& key, int lo, int hi, int fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  std::vector<double> getDoubles(const std::string& key) const;

  /// One of the named values: `names` maps each allowed name to its value; any other text is an
  /// InvalidInput listing the allowed names ("must be adjacent or skip"). Required.
  template <class E>
  E getEnum(const std::string& key, const std::vector<std::pair<std::string, E>>& names) const {
    const std::string text = getString(key);
    for (const auto& n : names) {
      if (n.first == text) return n.second;
    }
    std::vector<std::string> allowed;
    for (const auto& n : names) allowed.push_back(n.first);
    failEnum(key, text, allowed);
  }
  /// The same, `fallback` when the key is absent.
  template <class E>
  E getEnum(const std::string& key, const std::vector<std::pair<std::string, E>>& names, E fallback) const {
    return has(key) ? getEnum(key, names) : fallback;
  }

  /// Throws InvalidInput if the map holds a key not in `known` (catches typos in configs).
  void rejectUnknownKeys(const std::vector<std::string>& known) const;

 private:
  YAML::Node required(const std::string& key) const;
  [[noreturn]] void failEnum(const std::string& key, const std::string& text, const std::vector<std::string>& allowed) const;
  YAML::Node node_;
  std::string path_;
};

}  // namespace tractor_coop
