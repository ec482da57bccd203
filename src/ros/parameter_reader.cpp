#include "lagrangian_sim/ros/parameter_reader.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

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
