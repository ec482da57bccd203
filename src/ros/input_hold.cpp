#include "lagrangian_sim/ros/input_hold.h"

#include <algorithm>
#include <cmath>

#include <boost/make_shared.hpp>
#include <geometry_msgs/Vector3.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>

namespace lagrangian_sim
{
namespace
{
bool allFinite(const std::vector<double>& v)
{
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
}  // namespace

InputHold::InputHold(ros::NodeHandle& nh, Simulation& sim, double input_timeout, bool inputs_are_planar_force)
    : sim_(sim), system_(sim.model().description().name), timeout_(input_timeout)
{
  // The generalised forces act on the integrated formulation's coordinates (the particles' Cartesian ones when
  // constrained: forces on the particles, world components).
  const Model& model = sim.integratedModel();
  const int inputs = model.inputCount(), dof = model.coordinateCount();
  applied_.what = "force";
  applied_.value = Eigen::VectorXd::Zero(inputs);
  generalized_.what = "generalised force";
  generalized_.value = Eigen::VectorXd::Zero(dof);
  accepted_ = Input{applied_.value, generalized_.value};

  ros::NodeHandle on_queue(nh);
  on_queue.setCallbackQueue(&queue_);
  // Queue size 1: under the zero-order hold only the latest input before a boundary matters, and a flood of
  // messages cannot grow memory. No Nagle delay on inputs.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (inputs == 1)
    applied_.subscriber = on_queue.subscribe<std_msgs::Float64>(
        "force", 1,
        [this](const std_msgs::Float64ConstPtr& m)
        { hold(applied_, Eigen::VectorXd::Constant(1, m->data), "a non-finite force"); },
        ros::VoidConstPtr(), hints);
  else if (inputs == 2 && inputs_are_planar_force)
    // World x and z are the notes' e_x and e_y; y is out of the plane and has no effect, but a non-finite one is a
    // bad message like any other.
    applied_.subscriber = on_queue.subscribe<geometry_msgs::Vector3>(
        "force", 1,
        [this](const geometry_msgs::Vector3ConstPtr& m)
        {
          hold(applied_, std::isfinite(m->y) ? Eigen::Vector2d(m->x, m->z) : Eigen::Vector2d::Constant(NAN),
               "a non-finite force");
        },
        ros::VoidConstPtr(), hints);
  else if (inputs >= 2)
    applied_.subscriber = on_queue.subscribe<std_msgs::Float64MultiArray>(
        "force", 1, [this](const std_msgs::Float64MultiArrayConstPtr& m) { holdArray(applied_, m->data, "input"); },
        ros::VoidConstPtr(), hints);
  generalized_.subscriber = on_queue.subscribe<std_msgs::Float64MultiArray>(
      "generalized_force", 1,
      [this](const std_msgs::Float64MultiArrayConstPtr& m) { holdArray(generalized_, m->data, "coordinate"); },
      ros::VoidConstPtr(), hints);
  for (const CoordinateInfo& c : model.description().coordinates)
    coordinates_.push_back(c.name);
  for (const SystemDescription::FollowingJoint& f : model.description().following_joints)
    mimics_.push_back(f.name);
  effort_ = on_queue.subscribe<sensor_msgs::JointState>(
      "effort", 1, [this](const sensor_msgs::JointStateConstPtr& m) { holdEfforts(*m); }, ros::VoidConstPtr(), hints);
}

InputHold::~InputHold()
{
  // Before queue_ goes (it is declared after them).
  applied_.subscriber.shutdown();
  generalized_.subscriber.shutdown();
  effort_.shutdown();
}

namespace
{
/// Wakes a loop waiting on the input queue (a reset, a stop), and does nothing else.
class Wake final : public ros::CallbackInterface
{
public:
  CallResult call() override { return Success; }
};
}  // namespace

void InputHold::wake()
{
  queue_.addCallback(boost::make_shared<Wake>());
}

void InputHold::holdEfforts(const sensor_msgs::JointState& m)
{
  // Checked whole before anything is held: a message with one bad entry changes nothing.
  const auto refuse = [&](const std::string& why)
  {
    ROS_WARN_THROTTLE(1.0, "%s: rejected a message on '%s': %s; the previous generalised force stays in effect",
                      system_.c_str(), effort_.getTopic().c_str(), why.c_str());
  };
  if (m.effort.size() != m.name.size())
    return refuse(std::to_string(m.name.size()) + " names and " + std::to_string(m.effort.size()) +
                  " efforts (one effort per name)");
  std::vector<std::size_t> index;
  for (std::size_t k = 0; k < m.name.size(); ++k)
  {
    const auto at = std::find(coordinates_.begin(), coordinates_.end(), m.name[k]);
    if (at == coordinates_.end())
    {
      const bool mimic = std::find(mimics_.begin(), mimics_.end(), m.name[k]) != mimics_.end();
      return refuse("'" + m.name[k] + "' is " +
                    (mimic ? "a mimic joint, moved by its leader's coordinate: give the leader's effort"
                           : "not a joint of " + system_));
    }
    if (!std::isfinite(m.effort[k]))
      return refuse("the effort of joint '" + m.name[k] + "' is not finite");
    index.push_back(static_cast<std::size_t>(at - coordinates_.begin()));
  }
  std::lock_guard<std::mutex> lock(mailbox_);
  // A joint not named keeps its effort: the last one received, or the one held.
  Eigen::VectorXd v = generalized_.arrived ? generalized_.latest : generalized_.value;
  for (std::size_t k = 0; k < index.size(); ++k)
    v[static_cast<Eigen::Index>(index[k])] = m.effort[k];
  post(generalized_, v);
}

void InputHold::holdArray(Channel& c, const std::vector<double>& data, const char* per)
{
  // The size is checked before anything is copied.
  const size_t n = static_cast<size_t>(c.value.size());
  if (data.size() != n || !allFinite(data))
  {
    ROS_WARN_THROTTLE(1.0,
                      "%s: rejected a message on '%s': expected %zu finite values (one per %s), got %zu%s; the "
                      "previous %s stays in effect",
                      system_.c_str(), c.subscriber.getTopic().c_str(), n, per, data.size(),
                      allFinite(data) ? "" : " with a non-finite one", c.what);
    return;
  }
  hold(c, Eigen::Map<const Eigen::VectorXd>(data.data(), static_cast<Eigen::Index>(n)), "");
}

void InputHold::hold(Channel& c, const Eigen::VectorXd& v, const char* why_not)
{
  if (!v.allFinite())
  {
    ROS_WARN_THROTTLE(1.0, "%s: rejected %s on '%s'; the previous %s stays in effect", system_.c_str(), why_not,
                      c.subscriber.getTopic().c_str(), c.what);
    return;
  }
  std::lock_guard<std::mutex> lock(mailbox_);
  post(c, v);
}

void InputHold::post(Channel& c, const Eigen::VectorXd& v)
{
  c.latest = v;
  c.arrived = true;
  ++received_;
  last_input_ = std::chrono::steady_clock::now();
}

void InputHold::interrupt()
{
  {
    std::lock_guard<std::mutex> lock(mailbox_);
    interrupted_ = true;
  }
  wake();
}

long InputHold::received() const
{
  std::lock_guard<std::mutex> lock(mailbox_);
  return received_;
}

std::optional<std::chrono::steady_clock::time_point> InputHold::lastInput() const
{
  std::lock_guard<std::mutex> lock(mailbox_);
  return last_input_;
}

bool InputHold::hasPublishers() const
{
  return applied_.subscriber.getNumPublishers() + generalized_.subscriber.getNumPublishers() +
             effort_.getNumPublishers() >
         0;
}

bool InputHold::waitForInput(std::unique_lock<std::mutex>& lock, long received,
                             std::chrono::steady_clock::duration timeout)
{
  // The guard is released while waiting, so that a service (a reset) can run meanwhile; the wait is in slices, so
  // that shutdown is noticed (nothing wakes the queue then).
  lock.unlock();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto waiting = [&]
  {
    std::lock_guard<std::mutex> mailbox(mailbox_);
    return received_ == received && !interrupted_;
  };
  for (auto now = std::chrono::steady_clock::now(); waiting() && ros::ok() && now < deadline;
       now = std::chrono::steady_clock::now())
    queue_.callAvailable(ros::WallDuration(std::min(0.1, std::chrono::duration<double>(deadline - now).count())));
  lock.lock();
  std::lock_guard<std::mutex> mailbox(mailbox_);
  return received_ != received;
}

void InputHold::expire(Channel& c, double now)
{
  if (timeout_ <= 0.0 || c.timed_out || !c.value.any() || now - c.since <= timeout_)
    return;
  ROS_WARN("%s: no message on '%s' for %.3f s (input_timeout): the %s falls back to zero", system_.c_str(),
           c.subscriber.getTopic().c_str(), now - c.since, c.what);
  c.value.setZero();
  c.timed_out = true;
}

void InputHold::apply()
{
  queue_.callAvailable();  // the messages since the last boundary, into the mailbox
  {
    std::lock_guard<std::mutex> lock(mailbox_);
    for (Channel* c : {&applied_, &generalized_})
      if (c->arrived)
      {
        c->value = c->latest;
        c->since = sim_.time();
        c->timed_out = false;
        c->arrived = false;
      }
  }
  expire(applied_, sim_.time());
  expire(generalized_, sim_.time());
  const bool pulling = pull_.size() > 0;
  try
  {
    // Free when unchanged.
    sim_.setInput(Input{applied_.value, pulling ? Eigen::VectorXd(generalized_.value + pull_) : generalized_.value});
    accepted_ = Input{applied_.value, generalized_.value};
  }
  catch (const std::invalid_argument& e)
  {
    ROS_WARN_THROTTLE(1.0, "%s: rejected the inputs received on '%s' / '%s'%s: %s; the previous ones stay in effect",
                      system_.c_str(), applied_.subscriber.getTopic().c_str(),
                      generalized_.subscriber.getTopic().c_str(), pulling ? " with the marker's pull" : "", e.what());
    applied_.value = accepted_.applied;
    generalized_.value = accepted_.generalized;
  }
}

void InputHold::clear()
{
  std::lock_guard<std::mutex> lock(mailbox_);
  for (Channel* c : {&applied_, &generalized_})
  {
    c->value.setZero();
    c->since = 0.0;
    c->timed_out = false;
    c->arrived = false;
  }
  accepted_ = Input{applied_.value, generalized_.value};
  pull_.resize(0);
  // A reset ends a lockstep wait: the answer to a sample from before it is not awaited.
  ++received_;
  wake();
}

}  // namespace lagrangian_sim
