// The dynamic_reconfigure protocol (~parameter_descriptions, ~parameter_updates, ~set_parameters) over a table of
// parameters known only at run time: a system's physical parameters come from its definition or its file, so
// dynamic_reconfigure's own Server, generated from a .cfg at build time, cannot serve them. Any client of the
// protocol works: `rosrun dynamic_reconfigure dynparam set`, rqt_reconfigure, dynamic_reconfigure::Client.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

namespace lagrangian_sim
{
/// One parameter as a dynamic_reconfigure client sees it.
struct ReconfigurableParameter
{
  enum class Type
  {
    kDouble,
    kInt,
    kBool,
    kString
  };
  std::string name;
  Type type = Type::kDouble;
  std::string description;           ///< what it is, its unit and what is allowed
  double min = 0.0, max = 0.0;       ///< a number's bounds as clients show them (the apply callback judges)
  std::vector<std::string> choices;  ///< a string's allowed values (an enum in rqt_reconfigure)
  // The current value (as the type says) and the default.
  double number = 0.0, default_number = 0.0;
  bool flag = false, default_flag = false;
  std::string text, default_text;
};

class ReconfigureServer
{
public:
  /// The changed parameters (with their new values) of a request; apply judges them all together and either takes
  /// them or throws std::invalid_argument with the reason, changing nothing: the service call then fails with that
  /// message and the published configuration stays as it was.
  using Apply = std::function<void(const std::vector<ReconfigurableParameter>& changed)>;

  /// Advertises in private_nh's namespace, as dynamic_reconfigure's Server does.
  ReconfigureServer(ros::NodeHandle private_nh, std::vector<ReconfigurableParameter> table, Apply apply);

  /// The current values.
  const std::vector<ReconfigurableParameter>& parameters() const { return table_; }
  /// Requests served, and those refused.
  long accepted() const { return accepted_; }
  long refused() const { return refused_; }

private:
  bool onSet(dynamic_reconfigure::Reconfigure::Request& req, dynamic_reconfigure::Reconfigure::Response& res);
  dynamic_reconfigure::Config config(bool defaults) const;

  ros::NodeHandle nh_;
  std::vector<ReconfigurableParameter> table_;
  Apply apply_;
  std::mutex mutex_;  // one request at a time
  std::atomic<long> accepted_{0}, refused_{0};
  ros::Publisher descriptions_pub_, updates_pub_;
  ros::ServiceServer set_server_;
};

}  // namespace lagrangian_sim
