// The seam between a system's parameter tables and wherever their values are read from.
#pragma once

#include <string>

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

}  // namespace lagrangian_sim
