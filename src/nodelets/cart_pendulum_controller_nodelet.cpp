// lagrangian_sim/CartPendulumController: the cart pendulum's controller as a nodelet, with the node's parameters and
// topics. It starts on a thread of its own: with ~reset_on_start it waits for the simulator and calls its reset, which
// in one manager the manager's threads serve, and onInit must not hold them. Its callbacks have a queue and a thread
// of their own, as in its own process: a sample wakes that one thread, not the manager's dispatcher and then a
// worker, and they run one at a time, as the node's do.
#include <memory>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>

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
    if (spinner_)
      spinner_->stop();
  }

private:
  void onInit() override
  {
    nh_ = getNodeHandle();
    private_nh_ = getPrivateNodeHandle();
    nh_.setCallbackQueue(&queue_);
    private_nh_.setCallbackQueue(&queue_);
    start_ = std::thread(
        [this]
        {
          try
          {
            controller_ = std::make_unique<CartPendulumControllerNode>(nh_, private_nh_);
            spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
            spinner_->start();
          }
          catch (const std::exception& e)
          {
            NODELET_FATAL("cart_pendulum_controller: %s", e.what());
          }
        });
  }

  ros::NodeHandle nh_, private_nh_;
  ros::CallbackQueue queue_;
  std::unique_ptr<CartPendulumControllerNode> controller_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;  // serves queue_ once the controller is made
  std::thread start_;
};

}  // namespace lagrangian_sim

PLUGINLIB_EXPORT_CLASS(lagrangian_sim::CartPendulumControllerNodelet, nodelet::Nodelet)
