#include "lagrangian_sim/ros/reconfigure_server.h"

#include <limits>
#include <sstream>
#include <stdexcept>

#include <dynamic_reconfigure/ConfigDescription.h>

namespace lagrangian_sim
{
namespace
{
using Type = ReconfigurableParameter::Type;

const char* typeName(Type t)
{
  switch (t)
  {
    case Type::kDouble:
      return "double";
    case Type::kInt:
      return "int";
    case Type::kBool:
      return "bool";
    case Type::kString:
      return "str";
  }
  return "";
}

// A string parameter's choices as the Python dict literal that dynamic_reconfigure's clients eval.
std::string enumEditMethod(const ReconfigurableParameter& p)
{
  if (p.choices.empty())
    return {};
  std::ostringstream out;
  out << "{'enum_description': '" << p.name << "', 'enum': [";
  for (size_t i = 0; i < p.choices.size(); ++i)
    out << (i ? ", " : "") << "{'name': '" << p.choices[i] << "', 'type': 'str', 'value': '" << p.choices[i]
        << "', 'description': '" << p.choices[i]
        << "', 'srcline': 0, 'srcfile': '', 'cconsttype': 'const char * const', 'ctype': 'std::string'}";
  out << "]}";
  return out.str();
}

// A bound as a client shows it: an int's within its range, a double's as it is (infinity included).
int toInt(double v)
{
  if (!(v > std::numeric_limits<int>::min()))
    return std::numeric_limits<int>::min();
  if (!(v < std::numeric_limits<int>::max()))
    return std::numeric_limits<int>::max();
  return static_cast<int>(v);
}

void add(dynamic_reconfigure::Config& c, const ReconfigurableParameter& p, double number, bool flag,
         const std::string& text)
{
  switch (p.type)
  {
    case Type::kDouble:
    {
      dynamic_reconfigure::DoubleParameter v;
      v.name = p.name;
      v.value = number;
      c.doubles.push_back(v);
      break;
    }
    case Type::kInt:
    {
      dynamic_reconfigure::IntParameter v;
      v.name = p.name;
      v.value = toInt(number);
      c.ints.push_back(v);
      break;
    }
    case Type::kBool:
    {
      dynamic_reconfigure::BoolParameter v;
      v.name = p.name;
      v.value = flag;
      c.bools.push_back(v);
      break;
    }
    case Type::kString:
    {
      dynamic_reconfigure::StrParameter v;
      v.name = p.name;
      v.value = text;
      c.strs.push_back(v);
      break;
    }
  }
}

dynamic_reconfigure::GroupState defaultGroupState()
{
  dynamic_reconfigure::GroupState g;
  g.name = "Default";
  g.state = true;
  g.id = 0;
  g.parent = 0;
  return g;
}
}  // namespace

ReconfigureServer::ReconfigureServer(ros::NodeHandle private_nh, std::vector<ReconfigurableParameter> table,
                                     Apply apply)
    : nh_(std::move(private_nh)), table_(std::move(table)), apply_(std::move(apply))
{
  dynamic_reconfigure::ConfigDescription d;
  dynamic_reconfigure::Group group;
  group.name = "Default";
  group.id = 0;
  group.parent = 0;
  for (const ReconfigurableParameter& p : table_)
  {
    dynamic_reconfigure::ParamDescription pd;
    pd.name = p.name;
    pd.type = typeName(p.type);
    pd.level = 0;
    pd.description = p.description;
    pd.edit_method = enumEditMethod(p);
    group.parameters.push_back(pd);
    add(d.min, p, p.min, false, "");
    add(d.max, p, p.max, true, "");
  }
  d.groups.push_back(group);
  d.dflt = config(true);
  d.min.groups.push_back(defaultGroupState());
  d.max.groups.push_back(defaultGroupState());
  descriptions_pub_ = nh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
  descriptions_pub_.publish(d);
  updates_pub_ = nh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
  updates_pub_.publish(config(false));
  set_server_ = nh_.advertiseService("set_parameters", &ReconfigureServer::onSet, this);
}

dynamic_reconfigure::Config ReconfigureServer::config(bool defaults) const
{
  dynamic_reconfigure::Config c;
  for (const ReconfigurableParameter& p : table_)
    add(c, p, defaults ? p.default_number : p.number, defaults ? p.default_flag : p.flag,
        defaults ? p.default_text : p.text);
  c.groups.push_back(defaultGroupState());
  return c;
}

bool ReconfigureServer::onSet(dynamic_reconfigure::Reconfigure::Request& req,
                              dynamic_reconfigure::Reconfigure::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto find = [&](const std::string& name) -> ReconfigurableParameter&
  {
    for (ReconfigurableParameter& p : table_)
      if (p.name == name)
        return p;
    ++refused_;
    throw std::invalid_argument(nh_.resolveName(name) + " is not a reconfigurable parameter of this node");
  };
  const auto wrongType = [&](const ReconfigurableParameter& p, const char* given)
  {
    ++refused_;
    return std::invalid_argument(nh_.resolveName(p.name) + " is a " + typeName(p.type) + ", got a " + given);
  };
  // Each typed list of the request: a value of its parameter's type (an int also sets a double) that differs from
  // the current one (a NaN always does) is a change.
  std::vector<ReconfigurableParameter> changed;
  const auto take = [&](const auto& values, Type type, const char* given, auto field)
  {
    for (const auto& v : values)
    {
      ReconfigurableParameter p = find(v.name);
      if (p.type != type && !(type == Type::kInt && p.type == Type::kDouble))
        throw wrongType(p, given);
      auto& current = p.*field;
      if (v.value != current || v.value != v.value)
      {
        current = v.value;
        changed.push_back(std::move(p));
      }
    }
  };
  take(req.config.doubles, Type::kDouble, "double", &ReconfigurableParameter::number);
  take(req.config.ints, Type::kInt, "int", &ReconfigurableParameter::number);
  take(req.config.bools, Type::kBool, "bool", &ReconfigurableParameter::flag);
  take(req.config.strs, Type::kString, "str", &ReconfigurableParameter::text);
  if (!changed.empty())
  {
    try
    {
      apply_(changed);
    }
    catch (const std::invalid_argument&)
    {
      ++refused_;
      throw;  // roscpp answers the call with the message; nothing changed
    }
    for (const ReconfigurableParameter& c : changed)
      find(c.name) = c;
    updates_pub_.publish(config(false));
  }
  ++accepted_;
  res.config = config(false);
  return true;
}

}  // namespace lagrangian_sim
