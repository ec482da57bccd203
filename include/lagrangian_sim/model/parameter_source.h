// The seam between a system's parameter tables and wherever their values are read from.
#pragma once

#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lagrangian_sim
{
/// Where a system's parameter and option values come from: the node's private ROS parameters, a yaml file, the
/// command line.
class ParameterSource
{
public:
  virtual ~ParameterSource() = default;
  /// The value of the physical parameter `name` (in `unit`), or `default_value` when the source has none. Throws
  /// std::invalid_argument naming it when the source holds something that is not a number.
  virtual double number(const std::string& name, double default_value, const std::string& unit) = 0;
  /// The text of the option `name`, or `default_value` when the source has none.
  virtual std::string text(const std::string& name, const std::string& default_value) = 0;
};

/// Every parameter and option at its table's default.
class DefaultParameters final : public ParameterSource
{
public:
  double number(const std::string& /*name*/, double default_value, const std::string& /*unit*/) override
  {
    return default_value;
  }
  std::string text(const std::string& /*name*/, const std::string& default_value) override { return default_value; }
};

/// `text` as a number, all of it; throws std::invalid_argument "<what> is '<text>', expected a number" otherwise.
inline double parseNumber(const std::string& what, const std::string& text)
{
  try
  {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size())
      return v;
  }
  catch (const std::exception&)
  {
  }
  throw std::invalid_argument(what + " is '" + text + "', expected a number");
}

/// "a,b,c" as numbers (a command-line list such as --from 0,3.14); throws std::invalid_argument naming `what` on an
/// empty list or an entry that is not a number.
inline std::vector<double> parseNumberList(const std::string& what, const std::string& text)
{
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    out.push_back(parseNumber(what, item));
  if (out.empty())
    throw std::invalid_argument(what + " is empty");
  return out;
}

/// Adds "NAME=VALUE" (a --param argument) to `values`; throws std::invalid_argument naming it otherwise.
inline void addAssignment(const std::string& flag, const std::string& text, std::map<std::string, std::string>& values)
{
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(flag + " '" + text + "': expected NAME=VALUE");
  values[text.substr(0, eq)] = text.substr(eq + 1);
}

/// Values given as text, by parameter or option name (the command-line tools' --param and --config): each is taken
/// as it is read, so that what is left() after a model is built names no parameter or option of the system.
class TextParameters final : public ParameterSource
{
public:
  explicit TextParameters(std::map<std::string, std::string> values) : left_(std::move(values)) {}
  double number(const std::string& name, double default_value, const std::string& unit) override
  {
    const auto it = left_.find(name);
    if (it == left_.end())
      return default_value;
    const double v = parseNumber("parameter '" + name + "' (" + unit + ")", it->second);
    left_.erase(it);
    return v;
  }
  std::string text(const std::string& name, const std::string& default_value) override
  {
    const auto it = left_.find(name);
    if (it == left_.end())
      return default_value;
    const std::string v = it->second;
    left_.erase(it);
    return v;
  }
  const std::map<std::string, std::string>& left() const { return left_; }

private:
  std::map<std::string, std::string> left_;
};

}  // namespace lagrangian_sim
