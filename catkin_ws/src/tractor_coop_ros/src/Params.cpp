#include "tractor_coop_ros/Params.hpp"

#include <cmath>

namespace tractor_coop_ros {
namespace {

template <typename T>
const char* typeName();
template <>
const char* typeName<double>() { return "a number"; }
template <>
const char* typeName<int>() { return "an integer"; }
template <>
const char* typeName<bool>() { return "true or false"; }
template <>
const char* typeName<std::string>() { return "a string"; }

std::string describe(const ros::NodeHandle& nh, const std::string& name) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v)) return "<missing>";
  return v.toXml().size() < 80 ? v.toXml() : "<value>";
}

template <typename T>
bool readTyped(const ros::NodeHandle& nh, const std::string& name, T& out) {
  return nh.getParam(name, out);
}

// roscpp reads an integer parameter into a double only if written as 1.0: accept both.
template <>
bool readTyped<double>(const ros::NodeHandle& nh, const std::string& name, double& out) {
  if (nh.getParam(name, out)) return true;
  int i = 0;
  if (nh.getParam(name, i)) {
    out = i;
    return true;
  }
  return false;
}

}  // namespace

template <typename T>
T requireParam(const ros::NodeHandle& nh, const std::string& name) {
  const std::string full = nh.resolveName(name);
  if (!nh.hasParam(name)) tractor_coop::failInput(full, "<missing>", "is required");
  T value{};
  if (!readTyped(nh, name, value)) tractor_coop::failInput(full, describe(nh, name), std::string("must be ") + typeName<T>());
  if constexpr (std::is_same_v<T, double>) tractor_coop::requireFinite(full, value);
  return value;
}

template <typename T>
T optionalParam(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  if (!nh.hasParam(name)) return fallback;
  return requireParam<T>(nh, name);
}

template double requireParam<double>(const ros::NodeHandle&, const std::string&);
template int requireParam<int>(const ros::NodeHandle&, const std::string&);
template bool requireParam<bool>(const ros::NodeHandle&, const std::string&);
template std::string requireParam<std::string>(const ros::NodeHandle&, const std::string&);
template double optionalParam<double>(const ros::NodeHandle&, const std::string&, const double&);
template int optionalParam<int>(const ros::NodeHandle&, const std::string&, const int&);
template bool optionalParam<bool>(const ros::NodeHandle&, const std::string&, const bool&);
template std::string optionalParam<std::string>(const ros::NodeHandle&, const std::string&, const std::string&);

int runNode(int argc, char** argv, const std::string& node_name,
            const std::function<void(ros::NodeHandle& nh, ros::NodeHandle& pnh)>& body) {
  ros::init(argc, argv, node_name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    body(nh, pnh);
  } catch (const tractor_coop::InvalidInput& e) {
    ROS_FATAL("%s: invalid configuration: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace tractor_coop_ros
