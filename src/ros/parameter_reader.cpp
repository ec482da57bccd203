#include "lagrangian_sim/ros/parameter_reader.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <ros/names.h>
#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace lagrangian_sim
{
namespace
{
std::string describe(XmlRpc::XmlRpcValue& v)
{
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeString:
      return "the string '" + static_cast<std::string>(v) + "'";
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return std::string("the boolean ") + (static_cast<bool>(v) ? "true" : "false");
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list of " + std::to_string(v.size()) + " entries";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return v.toXml();
  }
}

bool toNumber(XmlRpc::XmlRpcValue& v, double& out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    out = static_cast<double>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    out = static_cast<int>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
  {
    // YAML 1.1 (PyYAML, rosparam, roslaunch) reads 1e-12 as a string: it wants 1.0e-12. Accept a string that is
    // entirely one number, since its meaning is not in doubt.
    const std::string text = static_cast<std::string>(v);
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size();
  }
  else
    return false;
  return true;
}
}  // namespace

ParameterReader::ParameterReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

std::string ParameterReader::fullName(const std::string& name) const
{
  return nh_.resolveName(name);
}

double ParameterReader::number(const std::string& name, double default_value, const std::string& unit)
{
  read_.insert(fullName(name));
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return default_value;
  double out = 0.0;
  if (!toNumber(v, out))
    throw std::invalid_argument("parameter '" + fullName(name) + "' must be a number (" + unit + "), got " +
                                describe(v));
  return out;
}

bool ParameterReader::boolean(const std::string& name, bool default_value)
{
  read_.insert(fullName(name));
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
    throw std::invalid_argument("parameter '" + fullName(name) + "' must be true or false, got " + describe(v));
  return static_cast<bool>(v);
}

std::string ParameterReader::text(const std::string& name, const std::string& default_value)
{
  read_.insert(fullName(name));
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
    throw std::invalid_argument("parameter '" + fullName(name) + "' must be a string, got " + describe(v));
  return static_cast<std::string>(v);
}

std::vector<double> ParameterReader::numbers(const std::string& name, const std::vector<double>& default_value,
                                             size_t size, const std::string& unit)
{
  read_.insert(fullName(name));
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return default_value;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || static_cast<size_t>(v.size()) != size)
    throw std::invalid_argument("parameter '" + fullName(name) + "' must be a list of " + std::to_string(size) +
                                " numbers (" + unit + "), got " + describe(v));
  std::vector<double> out(size);
  for (int i = 0; i < v.size(); ++i)
    if (!toNumber(v[i], out[i]))
      throw std::invalid_argument("parameter '" + fullName(name) + "' entry " + std::to_string(i) +
                                  " must be a number (" + unit + "), got " + describe(v[i]));
  return out;
}

std::vector<double> ParameterReader::numbers(const std::string& name, const std::vector<double>& default_value,
                                             const std::vector<std::string>& names, const std::string& unit)
{
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v) || v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    return numbers(name, default_value, names.size(), unit);
  read_.insert(fullName(name));
  std::vector<double> out = default_value;
  for (auto& [key, value] : v)
  {
    const auto at = std::find(names.begin(), names.end(), key);
    if (at == names.end())
    {
      std::string known;
      for (const std::string& n : names)
        known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("parameter '" + fullName(name) + "' names '" + key + "', which is none of " + known);
    }
    if (!toNumber(value, out[static_cast<std::size_t>(at - names.begin())]))
      throw std::invalid_argument("parameter '" + fullName(name) + "' entry '" + key + "' must be a number (" + unit +
                                  "), got " + describe(value));
  }
  return out;
}

std::string ParameterReader::textOutside(const std::string& name) const
{
  // From the node's namespace (the private one's parent, "/" at the top), upwards: the private parameter of the same
  // name is not found first.
  const std::string ns = ros::names::parentNamespace(nh_.getNamespace());
  std::string found;
  XmlRpc::XmlRpcValue v;
  if (!ros::param::search(ns, name, found) || !ros::param::get(found, v))
    throw std::invalid_argument("parameter '" + ros::names::resolve(ns, name) +
                                "' is not set (nor in any namespace above)");
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
    throw std::invalid_argument("parameter '" + found + "' must be a string, got " + describe(v));
  return static_cast<std::string>(v);
}

std::vector<std::string> ParameterReader::unread() const
{
  std::vector<std::string> names, out;
  nh_.getParamNames(names);
  const std::string prefix = nh_.getNamespace() == "/" ? "/" : nh_.getNamespace() + "/";
  for (const auto& n : names)
  {
    if (n.compare(0, prefix.size(), prefix) != 0 || read_.count(n))
      continue;
    // Only direct children: sub-namespaces may belong to plugins or other tools.
    if (n.find('/', prefix.size()) == std::string::npos)
      out.push_back(n);
  }
  return out;
}

}  // namespace lagrangian_sim
