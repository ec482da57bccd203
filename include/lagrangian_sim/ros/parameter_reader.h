// Reads a node's private parameters with types, defaults and clear errors (REP-135: private, validated at start).
#pragma once

#include <set>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "lagrangian_sim/model/parameter_source.h"

namespace lagrangian_sim
{
/// Every read records the name, so that parameters nobody reads (typos) can be reported. Errors throw
/// std::invalid_argument with the parameter's full name, its value and what is allowed. As a ParameterSource it
/// gives a system its physical parameters and options.
class ParameterReader final : public ParameterSource
{
public:
  explicit ParameterReader(const ros::NodeHandle& private_nh);

  /// A number (an integer is accepted as a number). unit is for messages.
  double number(const std::string& name, double default_value, const std::string& unit) override;
  bool boolean(const std::string& name, bool default_value);
  std::string text(const std::string& name, const std::string& default_value) override;
  /// A list of numbers; `size` entries are required when the parameter is set.
  std::vector<double> numbers(const std::string& name, const std::vector<double>& default_value, size_t size,
                              const std::string& unit);

  /// The same, also given as a dictionary by `names` (a coordinate's value by its name, the others keeping their
  /// defaults); an unknown name is refused, naming it and the known ones.
  std::vector<double> numbers(const std::string& name, const std::vector<double>& default_value,
                              const std::vector<std::string>& names, const std::string& unit);
  /// The text of the parameter `name` outside the private namespace, searched for upwards from the node's namespace
  /// as robot_state_publisher finds robot_description; throws std::invalid_argument naming it when none is found or
  /// it is not a string.
  std::string textOutside(const std::string& name) const;

  /// The full name of a private parameter, for messages.
  std::string fullName(const std::string& name) const;
  /// Private parameters that were set but never read: likely typos.
  std::vector<std::string> unread() const;

private:
  ros::NodeHandle nh_;
  std::set<std::string> read_;
};

}  // namespace lagrangian_sim
