// Helpers for the rostest gtests: rebuild the node's model from the parameter server, wait for messages, call
// services with a clear failure.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/Transform.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_msgs/TFMessage.h>

#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"

namespace lagrangian_sim
{
namespace rostesting
{
/// The model the node under test runs, from the same parameters (its private namespace) and the same tables.
inline std::shared_ptr<const Model> modelOfNode(const std::string& system, const std::string& node_name)
{
  ParameterReader params{ros::NodeHandle(node_name)};
  return makeModel(system, params);
}

/// The offline symbolic derivation (what the equations tool prints) for the node's system and formulation.
inline SymbolicDerivation derivationOfNode(const std::string& system, const Model& model)
{
  SymbolicOptions options;
  for (const OptionDescription& o : model.description().options)
    options.options[o.name] = o.value;
  return withSystem(system, [&](auto tag) { return deriveSymbolic<decltype(tag)::template Type>(options); });
}

inline NodeSettings settingsOfNode(const Model& model, const std::string& node_name)
{
  ParameterReader params{ros::NodeHandle(node_name)};
  return readNodeSettings(params, model);
}

template <class M>
boost::shared_ptr<const M> waitFor(const std::string& topic, double timeout = 10.0)
{
  const auto msg = ros::topic::waitForMessage<M>(topic, ros::Duration(timeout));
  if (!msg)
    ADD_FAILURE() << "no message on " << topic << " within " << timeout << " s";
  return msg;
}

template <class S>
S call(const std::string& name, S srv = S())
{
  EXPECT_TRUE(ros::service::waitForService(name, ros::Duration(10.0))) << name;
  EXPECT_TRUE(ros::service::call(name, srv)) << "call to " << name << " failed";
  return srv;
}

inline void setPaused(const std::string& ns, bool paused)
{
  std_srvs::SetBool srv;
  srv.request.data = paused;
  srv = call(ns + "/pause", srv);
  EXPECT_TRUE(srv.response.success) << srv.response.message;
}

/// A joint state published after this call (skips anything already in flight).
inline sensor_msgs::JointStateConstPtr freshJointState(const std::string& ns)
{
  waitFor<sensor_msgs::JointState>(ns + "/joint_states");
  return waitFor<sensor_msgs::JointState>(ns + "/joint_states");
}

/// The tf frames and the joint states of one node by stamp, from construction on: to compare its frames with the
/// model at the very q of each sample.
class StampedFrames
{
public:
  struct Sample
  {
    Eigen::VectorXd q;
    std::map<std::string, geometry_msgs::TransformStamped> frames;  ///< by child frame
  };

  explicit StampedFrames(const std::string& ns)
  {
    tf_sub_ = nh_.subscribe<tf2_msgs::TFMessage>("/tf", 1000,
                                                 [this](const tf2_msgs::TFMessageConstPtr& m)
                                                 {
                                                   std::lock_guard<std::mutex> lock(mutex_);
                                                   for (const auto& t : m->transforms)
                                                     frames_[t.header.stamp][t.child_frame_id] = t;
                                                 });
    js_sub_ = nh_.subscribe<sensor_msgs::JointState>(ns + "/joint_states", 1000,
                                                     [this](const sensor_msgs::JointStateConstPtr& m)
                                                     {
                                                       std::lock_guard<std::mutex> lock(mutex_);
                                                       positions_[m->header.stamp] = m->position;
                                                     });
  }
  // The subscriptions end before the maps and the mutex their callbacks use are destroyed (members are destroyed in
  // reverse order, the subscribers last): shutdown() waits for a callback in flight in a spinner thread.
  ~StampedFrames()
  {
    tf_sub_.shutdown();
    js_sub_.shutdown();
  }
  StampedFrames(const StampedFrames&) = delete;
  StampedFrames& operator=(const StampedFrames&) = delete;

  /// The samples with a joint state and every frame in `names` at the same stamp, once `count` have arrived (or
  /// whatever there is after `timeout` wall seconds).
  std::map<ros::Time, Sample> complete(const std::vector<std::string>& names, int count, double timeout = 20.0)
  {
    std::map<ros::Time, Sample> out;
    for (const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
         static_cast<int>(out.size()) < count && ros::WallTime::now() < deadline;)
    {
      ros::WallDuration(0.05).sleep();
      std::lock_guard<std::mutex> lock(mutex_);
      out.clear();
      for (const auto& [stamp, q] : positions_)
      {
        const auto at = frames_.find(stamp);
        bool all = at != frames_.end();
        for (size_t i = 0; all && i < names.size(); ++i)
          all = at->second.count(names[i]) > 0;
        if (all)
          out[stamp] =
              Sample{Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())), at->second};
      }
    }
    return out;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber tf_sub_, js_sub_;
  std::mutex mutex_;
  std::map<ros::Time, std::map<std::string, geometry_msgs::TransformStamped>> frames_;
  std::map<ros::Time, std::vector<double>> positions_;
};

/// Records every joint state of one node from construction on, so that tests see each sample exactly once and in
/// order (waitForMessage subscribes anew on each call and misses samples).
class JointStateRecorder
{
public:
  explicit JointStateRecorder(const std::string& ns)
  {
    sub_ = nh_.subscribe<sensor_msgs::JointState>(
        ns + "/joint_states", 100000,
        [this](const sensor_msgs::JointStateConstPtr& m)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          samples_.push_back(m);
          cv_.notify_all();
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  // As StampedFrames: no callback may run on the destroyed samples and mutex.
  ~JointStateRecorder() { sub_.shutdown(); }
  JointStateRecorder(const JointStateRecorder&) = delete;
  JointStateRecorder& operator=(const JointStateRecorder&) = delete;

  /// The first sample that arrives after this call and satisfies pred, or null after `timeout` wall seconds.
  template <class P>
  sensor_msgs::JointStateConstPtr next(P pred, double timeout = 10.0)
  {
    return nextSince(size(), pred, timeout);
  }
  /// The first sample from index `since` on (see size()) that satisfies pred: for a sample that a service call
  /// causes, mark size() before the call, since the sample may arrive before the call returns.
  template <class P>
  sensor_msgs::JointStateConstPtr nextSince(size_t since, P pred, double timeout = 10.0)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    size_t seen = since;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    for (;;)
    {
      for (; seen < samples_.size(); ++seen)
        if (pred(*samples_[seen]))
          return samples_[seen];
      if (cv_.wait_until(lock, end) == std::cv_status::timeout)
      {
        ADD_FAILURE() << "no matching joint state within " << timeout << " s";
        return nullptr;
      }
    }
  }
  sensor_msgs::JointStateConstPtr next(double timeout = 10.0)
  {
    return next([](const sensor_msgs::JointState&) { return true; }, timeout);
  }
  bool connected() const { return sub_.getNumPublishers() > 0; }
  /// Samples received so far.
  size_t size()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  sensor_msgs::JointStateConstPtr last()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.empty() ? nullptr : samples_.back();
  }
  /// The stamps of the samples from index `since` on.
  std::vector<ros::Time> stampsSince(size_t since)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ros::Time> out;
    for (size_t i = since; i < samples_.size(); ++i)
      out.push_back(samples_[i]->header.stamp);
    return out;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<sensor_msgs::JointStateConstPtr> samples_;
};

/// The main() of a rostest gtest: gtest and ROS initialised, callbacks served by `threads` spinner threads while the
/// tests run (the tests wait on topics and services from the main thread).
inline int runRosTests(int argc, char** argv, const char* node_name, int threads)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::AsyncSpinner spinner(threads);
  spinner.start();
  return RUN_ALL_TESTS();
}

inline Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t)
{
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  out.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).toRotationMatrix();
  return out;
}

inline Eigen::VectorXd vec(const std::vector<double>& v)
{
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i)
    out[static_cast<Eigen::Index>(i)] = v[i];
  return out;
}

/// A node's state at one output step.
struct StepSample
{
  Eigen::VectorXd q, qd;
};

/// A node's joint states by output step (stamp / dt: the node publishes /clock) from start() on, each once.
class StepRecorder
{
public:
  StepRecorder(const std::string& ns, double dt) : dt_(dt)
  {
    sub_ = nh_.subscribe<sensor_msgs::JointState>(
        ns + "/joint_states", 100000,
        [this](const sensor_msgs::JointStateConstPtr& m)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (recording_)
            samples_[std::lround(m->header.stamp.toSec() / dt_)] = StepSample{vec(m->position), vec(m->velocity)};
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  bool connected() const { return sub_.getNumPublishers() > 0; }
  void start()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    recording_ = true;
  }
  /// The last step recorded, -1 before the first.
  long latest() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.empty() ? -1L : samples_.rbegin()->first;
  }
  /// The last sample recorded (empty vectors before the first).
  StepSample last() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.empty() ? StepSample{} : samples_.rbegin()->second;
  }
  /// Whether a sample at simulated time t or later arrives before the wall-clock deadline.
  bool waitUntil(double t, ros::WallTime deadline) const
  {
    while (latest() * dt_ < t && ros::WallTime::now() < deadline)
      ros::WallDuration(0.001).sleep();
    return latest() * dt_ >= t;
  }
  std::map<long, StepSample> samples() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  double dt_;
  mutable std::mutex mutex_;
  bool recording_ = false;
  std::map<long, StepSample> samples_;
};

/// Whether get_equations' generalised force (the node's Q at its state and held input) satisfies `holds` before the
/// wall-clock deadline: an input a node has taken in is seen there.
inline bool untilGeneralizedForce(const std::string& ns, ros::WallTime deadline,
                                  const std::function<bool(const std::vector<double>&)>& holds)
{
  while (ros::WallTime::now() < deadline)
  {
    if (holds(call<GetEquations>(ns + "/get_equations").response.generalized_force))
      return true;
    ros::WallDuration(0.002).sleep();
  }
  return false;
}

/// The node paused at its reset state, and `recorder` recording from there.
inline void recordFromReset(const std::string& ns, StepRecorder& recorder)
{
  setPaused(ns, true);
  call<std_srvs::Empty>(ns + "/reset");
  ros::WallDuration(0.3).sleep();
  recorder.start();
}

/// How a node's samples differ from the offline engine's integration of the same model.
struct OfflineComparison
{
  double worst = 0.0;         ///< the largest difference, over q and q' (inf-norm)
  long compared = 0;          ///< samples compared
  long first_deviation = -1;  ///< the first step that differs, -1 for none
};

/// The node's samples against a Simulation of `model` from settings.initial with settings.integrator, holding
/// input(k) over step k, to the last sample's step: the node and the offline run take the same steps on the same
/// equations, so a deterministic node differs by nothing.
inline OfflineComparison compareWithOffline(const std::map<long, StepSample>& samples,
                                            const std::shared_ptr<const Model>& model, const NodeSettings& settings,
                                            const std::function<Input(long)>& input)
{
  OfflineComparison out;
  if (samples.empty())
    return out;
  const double dt = 1.0 / settings.publish_rate;
  Simulation offline(model, settings.integrator, settings.initial);
  for (long k = 0; k <= samples.rbegin()->first; ++k)
  {
    offline.setInput(input(k));
    const auto it = samples.find(k);
    if (it != samples.end())
    {
      const double d = std::max((it->second.q - offline.state().position).lpNorm<Eigen::Infinity>(),
                                (it->second.qd - offline.state().velocity).lpNorm<Eigen::Infinity>());
      if (d > 0 && out.first_deviation < 0)
        out.first_deviation = k;
      out.worst = std::max(out.worst, d);
      ++out.compared;
    }
    offline.advanceTo(static_cast<double>(k + 1) * dt);
  }
  return out;
}

}  // namespace rostesting
}  // namespace lagrangian_sim
