#include "tractor_coop_core/common/YamlRead.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

YamlReader::YamlReader(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

YamlReader YamlReader::fromFile(const std::string& file) {
  try {
    return YamlReader(YAML::LoadFile(file), "");
  } catch (const YAML::BadFile&) {
    failInput("config file", file, "cannot be opened");
  } catch (const YAML::Exception& e) {
    failInput("config file", file, std::string("is not valid YAML: ") + e.what());
  }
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
