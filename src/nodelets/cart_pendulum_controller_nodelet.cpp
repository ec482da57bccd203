// lagrangian_sim/CartPendulumController: the cart pendulum's controller as a nodelet, with the node's parameters and
// topics. It starts on a thread of its own: with ~reset_on_start it waits for the simulator and calls its reset, which
// in one manager the manager's threads serve, and onInit must not hold them.
#include <memory>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "lagrangian_sim/ros/cart_pendulum_controller_node.h"

namespace lagrangian_sim
{
class CartPendulumControllerNodelet : public nodelet::Nodelet
{
public:
  ~CartPendulumControllerNodelet() override
  {
    if (start_.joinable())
      start_.join();
  }

private:
  void onInit() override
  {
    start_ = std::thread(
        [this]
        {
          try
          {
            controller_ = std::make_unique<CartPendulumControllerNode>(getNodeHandle(), getPrivateNodeHandle());
          }
          catch (const std::exception& e)
          {
            NODELET_FATAL("cart_pendulum_controller: %s", e.what());
          }
        });
  }

  std::unique_ptr<CartPendulumControllerNode> controller_;
  std::thread start_;
};

}  // namespace lagrangian_sim

PLUGINLIB_EXPORT_CLASS(lagrangian_sim::CartPendulumControllerNodelet, nodelet::Nodelet)
