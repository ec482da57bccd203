// lagrangian_sim/Simulator: the simulator node as a nodelet, with the same parameters, topics and services. The
// system is ~system (a built-in system's name) or, without it, the file in ~system_file. The loop runs on a thread of
// its own; subscriptions and services are served by the manager's threads, one callback at a time, as by the node's
// own spinner.
#include <memory>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "lagrangian_sim/ros/node_main.h"

namespace lagrangian_sim
{
class SimulatorNodelet : public nodelet::Nodelet
{
public:
  ~SimulatorNodelet() override
  {
    if (node_)
      node_->stop();
    if (loop_.joinable())
      loop_.join();
  }

private:
  void onInit() override
  {
    ros::NodeHandle& private_nh = getPrivateNodeHandle();
    try
    {
      ParameterReader params(private_nh);
      const std::string system = params.text("system", "");
      SimulatorSetup setup = readSimulatorSetup(params, system);
      warnUnread(params, setup.system);
      node_ =
          std::make_unique<SimulatorNode>(getNodeHandle(), private_nh, setup.models, setup.settings, setup.make_models);
    }
    catch (const std::exception& e)
    {
      // A nodelet cannot end its manager: it says why and does nothing (the node exits with status 1 instead).
      NODELET_FATAL("%s", e.what());
      return;
    }
    loop_ = std::thread([this] { node_->run(false); });
  }

  std::unique_ptr<SimulatorNode> node_;
  std::thread loop_;
};

}  // namespace lagrangian_sim

PLUGINLIB_EXPORT_CLASS(lagrangian_sim::SimulatorNodelet, nodelet::Nodelet)
