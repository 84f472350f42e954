#include "tractor_coop_core/common/YamlRead.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

YamlReader::YamlReader(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

namespace {

std::string kindOf(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "null";
  return "a scalar";
}

std::string flowText(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

// yaml-cpp keeps both entries of a repeated key and lets lookups see only one, and it accepts keys
// that are lists or maps, which no reader can name: both are refused here, at every level.
void checkStructure(const YAML::Node& n, const std::string& path) {
  if (n.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : n) {
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar()) {
        failInput((path.empty() ? "" : path + ".") + flowText(kv.first), "<" + kindOf(kv.first) + " as key>",
                  "a key must be a plain name (line " + std::to_string(line) + ")");
      }
      const std::string key = kv.first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      const auto seen = first_line.emplace(key, line);
      if (!seen.second) {
        failInput(child, "<duplicate key>",
                  "appears twice in one map (lines " + std::to_string(seen.first->second) + " and " +
                      std::to_string(line) + "); give it once");
      }
      checkStructure(kv.second, child);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& item : n) checkStructure(item, path + "[" + std::to_string(i++) + "]");
  }
}

}  // namespace

YamlReader YamlReader::fromFile(const std::string& file) {
  YAML::Node root;
  // Errors about the file as a whole name it as the value ("config file = <file>: ..."); they are
  // marked as naming the file so readConfigFile does not name it twice.
  try {
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
      failInput("config file", file, "cannot be opened");
    } catch (const YAML::Exception& e) {
      failInput("config file", file, std::string("is not valid YAML: ") + e.what());
    }
    if (!root.IsDefined() || root.IsNull()) failInput("config file", file, "is empty (no YAML content)");
    if (!root.IsMap()) failInput("config file", file, "must hold a map of keys, holds " + kindOf(root));
  } catch (const InvalidInput& e) {
    throw InvalidInput(InvalidInput::NamesFile{}, file, e.what());
  }
  readConfigFile(file, [&] { checkStructure(root, ""); });
  return YamlReader(root, "");
}

YamlReader YamlReader::fromText(const std::string& text, const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    failInput(what, "<text>", std::string("is not valid YAML: ") + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) failInput(what, "<text>", "is empty (no YAML content)");
  if (!root.IsMap()) failInput(what, "<text>", "must hold a map of keys, holds " + kindOf(root));
  checkStructure(root, "");
  return YamlReader(root, "");
}

bool YamlReader::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

std::string YamlReader::name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

YAML::Node YamlReader::required(const std::string& key) const {
  if (!node_.IsMap()) failInput(path_.empty() ? "<root>" : path_, "<not a map>", "must be a map");
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) failInput(name(key), "<missing>", "is required");
  return n;
}

YamlReader YamlReader::child(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsMap()) failInput(name(key), "<not a map>", "must be a map");
  return YamlReader(n, name(key));
}

double YamlReader::getDouble(const std::string& key) const {
  YAML::Node n = required(key);
  double v = 0.0;
  if (!n.IsScalar()) failInput(name(key), "<not a scalar>", "must be a number");
  const std::string text = n.Scalar();
  // yaml-cpp accepts ".nan"/".inf"; reject them here with the same message as other non-finite values.
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    failInput(name(key), text, "must be a number");
  }
  return requireFinite(name(key), v);
}

double YamlReader::getDouble(const std::string& key, double fallback) const {
  return has(key) ? getDouble(key) : fallback;
}

int YamlReader::getInt(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsScalar()) failInput(name(key), "<not a scalar>", "must be an integer");
  try {
    return n.as<int>();
  } catch (const YAML::Exception&) {
    failInput(name(key), n.Scalar(), "must be an integer");
  }
}

int YamlReader::getInt(const std::string& key, int fallback) const { return has(key) ? getInt(key) : fallback; }

double YamlReader::getDoubleIn(const std::string& key, double lo, double hi) const {
  return requireInRange(name(key), getDouble(key), lo, hi);
}

double YamlReader::getDoubleIn(const std::string& key, double lo, double hi, double fallback) const {
  return requireInRange(name(key), getDouble(key, fallback), lo, hi);
}

int YamlReader::getIntIn(const std::string& key, int lo, int hi) const {
  return static_cast<int>(requireIntInRange(name(key), getInt(key), lo, hi));
}

int YamlReader::getIntIn(const std::string& key, int lo, int hi, int fallback) const {
  return static_cast<int>(requireIntInRange(name(key), getInt(key, fallback), lo, hi));
}

bool YamlReader::getBool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  YAML::Node n = node_[key];
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    failInput(name(key), n.IsScalar() ? n.Scalar() : "<not a scalar>", "must be true or false");
  }
}

std::string YamlReader::getString(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsScalar()) failInput(name(key), "<not a scalar>", "must be a string");
  return n.Scalar();
}

std::string YamlReader::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? getString(key) : fallback;
}

std::vector<double> YamlReader::getDoubles(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsSequence()) failInput(name(key), "<not a list>", "must be a list of numbers");
  std::vector<double> out;
  out.reserve(n.size());
  // Iterate: yaml-cpp's operator[](index) on a sequence is linear, so indexing is quadratic.
  std::size_t i = 0;
  for (const auto& item_node : n) {
    const std::string item = name(key) + "[" + std::to_string(i) + "]";
    try {
      out.push_back(requireFinite(item, item_node.as<double>()));
    } catch (const YAML::Exception&) {
      failInput(item, item_node.IsScalar() ? item_node.Scalar() : "<not a scalar>", "must be a number");
    }
    ++i;
  }
  return out;
}

void YamlReader::failEnum(const std::string& key, const std::string& text, const std::vector<std::string>& allowed) const {
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0) list += i + 1 == allowed.size() ? " or " : ", ";
    list += allowed[i];
  }
  failInput(name(key), text, "must be " + list);
}

void YamlReader::rejectUnknownKeys(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      failInput(name(key), "<unknown key>", "is not a known parameter (typo?)");
    }
  }
}

}  // namespace tractor_coop
