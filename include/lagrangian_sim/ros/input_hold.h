// The node's inputs: the `force` topic, whose message type follows the system's inputs (std_msgs/Float64 for one,
// geometry_msgs/Vector3 in the world x-z plane for a planar force, std_msgs/Float64MultiArray otherwise), and
// `generalized_force` (one value per coordinate), or `effort` (sensor_msgs/JointState: efforts by joint name). Each
// message is validated as it arrives and held (zero-order hold) until the next output boundary hands it to the
// simulation; after input_timeout simulated seconds without a message an input falls back to zero. In lockstep the loop
// waits, after each sample, for the input that answers it.
//
// The input topics have a callback queue of their own, which the loop drains at each boundary (and waits on, in
// lockstep): a message wakes no thread (in a nodelet manager, neither the manager's dispatcher nor a worker), and with
// a queue of one per topic only the latest message of each is deserialised and checked, after the step it arrived
// in. A checked message is left in a mailbox (a mutex held only to copy a vector in or out).
#pragma once

#include <chrono>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
class InputHold
{
public:
  /// Subscribes in nh's namespace; two inputs as one geometry_msgs/Vector3 when `inputs_are_planar_force`
  /// (Presentation). `sim` must outlive it.
  InputHold(ros::NodeHandle& nh, Simulation& sim, double input_timeout, bool inputs_are_planar_force);
  ~InputHold();
  InputHold(const InputHold&) = delete;
  InputHold& operator=(const InputHold&) = delete;

  /// At a boundary, with the guard held: takes the messages received since the last one, applies input_timeout and
  /// hands the held inputs to the simulation, with the pull (setPull) added to the generalised force. Inputs the
  /// simulation refuses (a Q that overflows at this state) are dropped for the ones it had, with a warning.
  void apply();
  /// With the guard held: the interactive markers' generalised force, added from the next apply() on (empty: none).
  void setPull(Eigen::VectorXd pull) { pull_ = std::move(pull); }
  /// Back to zero inputs (reset), with the guard held; ends a wait for input.
  void clear();
  /// Input messages accepted (and resets) so far.
  long received() const;
  /// With the guard held: a new input_timeout (a reconfiguration), from the next boundary on.
  void setTimeout(double input_timeout) { timeout_ = input_timeout; }
  /// When the last input message was accepted (steady clock), or nullopt before the first.
  std::optional<std::chrono::steady_clock::time_point> lastInput() const;
  /// Ends any wait for input now and refuses to wait again (from any thread): the node is stopping (a nodelet
  /// unloaded).
  void interrupt();
  /// Whether any node publishes to the input topics.
  bool hasPublishers() const;
  /// With the guard held by `lock`: releases it until a message after the first `received` ones is accepted, or
  /// until `timeout` (wall) has passed, or ROS shuts down; true if one was. The guard is held again on return.
  bool waitForInput(std::unique_lock<std::mutex>& lock, long received, std::chrono::steady_clock::duration timeout);

private:
  struct Channel
  {
    ros::Subscriber subscriber;
    const char* what;       // for messages: "force", "generalised force"
    Eigen::VectorXd value;  // held since `since` (simulated s): the loop's
    double since = 0.0;
    bool timed_out = false;
    Eigen::VectorXd latest;  // the mailbox's (under its mutex): the last message, for the next boundary
    bool arrived = false;    // latest is new since the last boundary
  };
  /// Holds v on c if every entry is finite, else warns and keeps what c held.
  void hold(Channel& c, const Eigen::VectorXd& v, const char* why_not);
  /// Holds a Float64MultiArray's data on c if it has one finite value per entry of c ("per" names them).
  void holdArray(Channel& c, const std::vector<double>& data, const char* per);
  /// Holds an `effort` message's efforts, by joint name, on the generalised force (the joints it does not name keep
  /// theirs) if every name is a coordinate's and every effort finite.
  void holdEfforts(const sensor_msgs::JointState& m);
  /// v into c's mailbox, with the mailbox's mutex held.
  void post(Channel& c, const Eigen::VectorXd& v);
  void expire(Channel& c, double now);
  /// Ends a wait on queue_ (from any thread).
  void wake();

  Simulation& sim_;
  const std::string system_;
  double timeout_;
  Channel applied_, generalized_;
  Input accepted_;                        ///< the topics' part of the input the simulation last took (no pull)
  Eigen::VectorXd pull_;                  ///< setPull's
  ros::Subscriber effort_;                ///< efforts by name, into generalized_
  std::vector<std::string> coordinates_;  ///< the integrated model's coordinates, as `effort` names them
  std::vector<std::string> mimics_;       ///< its mimic joints, which `effort` may not name

  ros::CallbackQueue queue_;  ///< the subscriptions', drained by the loop (apply, waitForInput)

  // The mailbox: what the callbacks leave for the loop.
  mutable std::mutex mailbox_;
  long received_ = 0;
  bool interrupted_ = false;
  std::optional<std::chrono::steady_clock::time_point> last_input_;
};

}  // namespace lagrangian_sim
