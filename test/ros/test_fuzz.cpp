// A hostile client, seeded and bounded: on every node, 2,000 random inputs across the force and generalized_force
// topics and the seven services, with random sizes (up to 10^5 entries) and NaN, inf, huge and subnormal values,
// then 600 inputs that must all be refused, sent to the paused node. Each node must stay up (every service call is
// answered), keep its publish rate, publish only finite states and energies, answer find_equilibrium and linearize
// with a success whose numbers are all finite or with a message, and every refused input must leave the state and
// the held input untouched (energies from get_energy bit for bit, and the joint state with its effort).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <vector>

#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/FindEquilibrium.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/SetState.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
constexpr unsigned kSeed = 20261215;
constexpr int kMixedInputs = 2000;
constexpr int kRefusedInputs = 600;

// Values a hostile client sends: ordinary ones at several scales, and every kind of extreme.
class Hostile
{
public:
  explicit Hostile(unsigned seed) : rng_(seed) {}

  double value()
  {
    constexpr double kMax = std::numeric_limits<double>::max();
    switch (pick(12))
    {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return (pick(2) ? 1 : -1) * std::numeric_limits<double>::infinity();
      case 2:
        return (pick(2) ? 1 : -1) * kMax;
      case 3:
        return (pick(2) ? 1 : -1) * std::numeric_limits<double>::denorm_min();
      case 4:
        return (pick(2) ? 1 : -1) * std::pow(10.0, uniform(-320.0, -150.0));  // tiny, down into subnormals
      case 5:
        return (pick(2) ? 1 : -1) * std::pow(10.0, uniform(20.0, 300.0));  // huge
      case 6:
        return pick(2) ? 0.0 : -0.0;
      default:
        return std::normal_distribution<double>(0.0, pick(2) ? 1.0 : 100.0)(rng_);
    }
  }
  bool finite(double v) const { return std::isfinite(v); }
  /// A size near n, or far from it.
  size_t size(size_t n)
  {
    switch (pick(10))
    {
      case 0:
        return 0;
      case 1:
        return n + 1 + static_cast<size_t>(pick(3));
      case 2:
        return n > 0 ? n - 1 : 1;
      case 3:
        return 1000 + static_cast<size_t>(pick(100000));
      default:
        return n;
    }
  }
  std::vector<double> vector(size_t n)
  {
    std::vector<double> v(size(n));
    for (double& x : v)
      x = value();
    return v;
  }
  /// A plausible vector: the reference plus modest noise, with one extreme entry now and then.
  std::vector<double> near(const std::vector<double>& reference)
  {
    std::vector<double> v = reference;
    for (double& x : v)
      x += std::normal_distribution<double>(0.0, 0.3)(rng_);
    if (pick(4) == 0)
      v[static_cast<size_t>(pick(static_cast<int>(v.size())))] = value();
    return v;
  }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

private:
  std::mt19937_64 rng_;
};

bool allFinite(const std::vector<double>& v)
{
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

struct Arrivals
{
  std::mutex mutex;
  std::vector<ros::WallTime> wall;
  std::vector<sensor_msgs::JointStateConstPtr> samples;
  int non_finite = 0, non_finite_energy = 0;
};

class Fuzz : public ::testing::TestWithParam<const char*>
{
protected:
  void SetUp() override
  {
    ns_ = std::string("/") + GetParam();
    model_ = modelOfNode(GetParam(), ns_ + "/simulator");
    settings_ = settingsOfNode(*model_, ns_ + "/simulator");
    n_ = static_cast<size_t>(model_->coordinateCount());
    joint_states_ = nh_.subscribe<sensor_msgs::JointState>(
        ns_ + "/joint_states", 100000,
        [this](const sensor_msgs::JointStateConstPtr& m)
        {
          std::lock_guard<std::mutex> lock(arrivals_.mutex);
          arrivals_.wall.push_back(ros::WallTime::now());
          arrivals_.samples.push_back(m);
          if (!allFinite(m->position) || !allFinite(m->velocity) || !allFinite(m->effort))
            ++arrivals_.non_finite;
        });
    energy_ = nh_.subscribe<Energy>(ns_ + "/energy", 100000,
                                    [this](const EnergyConstPtr& e)
                                    {
                                      std::lock_guard<std::mutex> lock(arrivals_.mutex);
                                      if (!std::isfinite(e->total) || !std::isfinite(e->lagrangian))
                                        ++arrivals_.non_finite_energy;
                                    });
    if (model_->inputCount() == 1)
      force_ = nh_.advertise<std_msgs::Float64>(ns_ + "/force", 100);
    else
      force_ = nh_.advertise<geometry_msgs::Vector3>(ns_ + "/force", 100);
    generalized_ = nh_.advertise<std_msgs::Float64MultiArray>(ns_ + "/generalized_force", 100);
    for (const char* name :
         {"get_energy", "get_equations", "reset", "set_state", "pause", "find_equilibrium", "linearize"})
      ASSERT_TRUE(ros::service::waitForService(ns_ + "/" + name, ros::Duration(10.0))) << name;
    get_energy_ = nh_.serviceClient<GetEnergy>(ns_ + "/get_energy", true);
    get_equations_ = nh_.serviceClient<GetEquations>(ns_ + "/get_equations", true);
    reset_ = nh_.serviceClient<std_srvs::Empty>(ns_ + "/reset", true);
    set_state_ = nh_.serviceClient<SetState>(ns_ + "/set_state", true);
    pause_ = nh_.serviceClient<std_srvs::SetBool>(ns_ + "/pause", true);
    find_equilibrium_ = nh_.serviceClient<FindEquilibrium>(ns_ + "/find_equilibrium", true);
    linearize_ = nh_.serviceClient<Linearize>(ns_ + "/linearize", true);
    while (force_.getNumSubscribers() == 0 || generalized_.getNumSubscribers() == 0 ||
           joint_states_.getNumPublishers() == 0)
      ros::Duration(0.05).sleep();
  }

  void publishForce(Hostile& h)
  {
    if (model_->inputCount() == 1)
    {
      std_msgs::Float64 f;
      f.data = h.value();
      force_.publish(f);
    }
    else
    {
      geometry_msgs::Vector3 v;
      v.x = h.value();
      v.y = h.pick(8) == 0 ? h.value() : 0.0;  // out of the plane: must be finite too
      v.z = h.value();
      force_.publish(v);
    }
  }

  // find_equilibrium with a random guess and input (a wrong size when it must be refused): answered, and either a
  // success with every number finite or a refusal with a message. False if the call went unanswered.
  bool findEquilibrium(Hostile& h, bool refused_only)
  {
    FindEquilibrium srv;
    const size_t m = static_cast<size_t>(model_->inputCount());
    srv.request.position = h.pick(2) ? h.near(model_->description().default_position) : h.vector(n_);
    srv.request.input = h.pick(2) ? std::vector<double>(m, 0.0) : h.vector(m);
    if (refused_only)  // one of the two of a size no system has
      (h.pick(2) ? srv.request.position : srv.request.input).resize(n_ + m + 1 + static_cast<size_t>(h.pick(100000)));
    if (!find_equilibrium_.call(srv))
      return false;
    const auto& r = srv.response;
    if (r.message.empty())
      ADD_FAILURE() << "find_equilibrium answered without a message";
    if (refused_only && r.success)
      ADD_FAILURE() << "find_equilibrium answered a request of the wrong size: " << r.message;
    if (r.success)
    {
      ++equilibria_;
      if (r.position.size() != n_ || !allFinite(r.position) || !std::isfinite(r.potential) ||
          !allFinite(r.hessian_eigenvalues) || !allFinite(r.multipliers) || !allFinite(r.forces))
        ADD_FAILURE() << "find_equilibrium succeeded with a number that is not finite: " << r.message;
    }
    return true;
  }

  // linearize at a random state and input, the same way.
  bool linearize(Hostile& h, bool refused_only)
  {
    Linearize srv;
    const size_t m = static_cast<size_t>(model_->inputCount());
    const auto& d = model_->description();
    srv.request.position = h.pick(3) ? h.near(d.default_position) : h.vector(n_);
    srv.request.velocity = h.pick(3) ? h.near(d.default_velocity) : h.vector(n_);
    srv.request.input = h.pick(3) ? std::vector<double>(m + n_, 0.0) : h.vector(m + n_);
    if (refused_only)
    {
      auto& wrong = h.pick(3) == 0 ? srv.request.position : h.pick(2) ? srv.request.velocity : srv.request.input;
      wrong.resize(n_ + m + 1 + static_cast<size_t>(h.pick(100000)));
    }
    if (!linearize_.call(srv))
      return false;
    const auto& r = srv.response;
    if (r.message.empty())
      ADD_FAILURE() << "linearize answered without a message";
    if (refused_only && r.success)
      ADD_FAILURE() << "linearize answered a request of the wrong size: " << r.message;
    if (r.success)
    {
      ++linearizations_;
      if (r.a.size() != 4 * n_ * n_ || r.b.size() != 2 * n_ * (m + n_) || !allFinite(r.a) || !allFinite(r.b) ||
          !allFinite(r.eigenvalues_real) || !allFinite(r.eigenvalues_imag))
        ADD_FAILURE() << "linearize succeeded with a number that is not finite or a wrong size: " << r.message;
    }
    return true;
  }

  // Sends one random input; returns false if a service call went unanswered (the node is gone).
  bool sendOne(Hostile& h, bool refused_only)
  {
    int kind = h.pick(refused_only ? 5 : 9);
    if (refused_only && kind >= 3)  // the kinds that can be made to be refused: 0 to 2, find_equilibrium, linearize
      kind += 4;
    switch (kind)
    {
      case 0:
      {
        // Refused: non-finite, or of the wrong size.
        if (refused_only)
        {
          std_msgs::Float64MultiArray m;
          m.data = h.vector(n_);
          if (m.data.size() == n_)
            m.data[static_cast<size_t>(h.pick(static_cast<int>(n_)))] = std::nan("");
          generalized_.publish(m);
          if (model_->inputCount() == 1)
          {
            std_msgs::Float64 f;
            f.data = h.pick(2) ? std::nan("") : -std::numeric_limits<double>::infinity();
            force_.publish(f);
          }
          else
          {
            geometry_msgs::Vector3 v;
            v.x = h.value();
            v.y = h.value();
            v.z = h.value();
            (h.pick(3) == 0 ? v.x : h.pick(2) ? v.y : v.z) = std::nan("");
            force_.publish(v);
          }
          return true;
        }
        publishForce(h);
        return true;
      }
      case 1:
      {
        SetState srv;
        if (refused_only)
        {
          // Wrong sizes or a non-finite entry: refused whatever the values.
          srv.request.position = h.vector(n_);
          srv.request.velocity = h.vector(n_);
          if (srv.request.position.size() == n_ && srv.request.velocity.size() == n_)
            (h.pick(2) ? srv.request.position
                       : srv.request.velocity)[static_cast<size_t>(h.pick(static_cast<int>(n_)))] =
                h.pick(2) ? std::nan("") : std::numeric_limits<double>::infinity();
        }
        else
        {
          const auto& d = model_->description();
          srv.request.position = h.pick(3) ? h.near(d.default_position) : h.vector(n_);
          srv.request.velocity = h.pick(3) ? h.near(d.default_velocity) : h.vector(n_);
        }
        if (!set_state_.call(srv))
          return false;
        if (srv.response.message.empty())
          ADD_FAILURE() << "set_state answered without a message";
        if (refused_only && srv.response.success)
          ADD_FAILURE() << "set_state accepted a bad state: " << srv.response.message;
        if (srv.response.success)
          ++accepted_states_;
        return true;
      }
      case 2:
      {
        GetEnergy e;
        if (!get_energy_.call(e))
          return false;
        if (!std::isfinite(e.response.energy.total))
          ADD_FAILURE() << "get_energy: E = " << e.response.energy.total;
        return true;
      }
      case 3:
      {
        std_msgs::Float64MultiArray m;
        m.data = h.vector(n_);
        generalized_.publish(m);
        return true;
      }
      case 4:
      {
        GetEquations e;
        return get_equations_.call(e);
      }
      case 5:
      {
        std_srvs::SetBool p;
        p.request.data = h.pick(2) == 0;
        return pause_.call(p);
      }
      case 7:
        return findEquilibrium(h, refused_only);
      case 8:
        return linearize(h, refused_only);
      default:
      {
        std_srvs::Empty r;
        return h.pick(4) == 0 ? reset_.call(r) : true;
      }
    }
  }

  /// The average rate and the longest gap between joint states received after `from`.
  std::pair<double, double> rateSince(size_t from)
  {
    std::lock_guard<std::mutex> lock(arrivals_.mutex);
    const auto& w = arrivals_.wall;
    if (w.size() < from + 2)
      return {0.0, INFINITY};
    double gap = 0.0;
    for (size_t i = from + 1; i < w.size(); ++i)
      gap = std::max(gap, (w[i] - w[i - 1]).toSec());
    return {static_cast<double>(w.size() - from - 1) / (w.back() - w[from]).toSec(), gap};
  }
  size_t received()
  {
    std::lock_guard<std::mutex> lock(arrivals_.mutex);
    return arrivals_.wall.size();
  }
  sensor_msgs::JointStateConstPtr latest()
  {
    std::lock_guard<std::mutex> lock(arrivals_.mutex);
    return arrivals_.samples.empty() ? nullptr : arrivals_.samples.back();
  }

  ros::NodeHandle nh_;
  std::string ns_;
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
  size_t n_ = 0;
  Arrivals arrivals_;
  ros::Subscriber joint_states_, energy_;
  ros::Publisher force_, generalized_;
  ros::ServiceClient get_energy_, get_equations_, reset_, set_state_, pause_, find_equilibrium_, linearize_;
  int accepted_states_ = 0, equilibria_ = 0, linearizations_ = 0;
};

TEST_P(Fuzz, NodeSurvivesKeepsItsRateAndRefusedInputsChangeNothing)
{
  Hostile h(kSeed + static_cast<unsigned>(std::hash<std::string>()(GetParam()) % 1000));
  RecordProperty("seed", std::to_string(kSeed));

  // 1. Mixed inputs, paced over about 4 s of wall time so that the rate means something.
  const size_t from = received();
  const ros::WallTime start = ros::WallTime::now();
  for (int i = 0; i < kMixedInputs; ++i)
  {
    ASSERT_TRUE(sendOne(h, false)) << "input " << i << ": a service call went unanswered: the node is gone";
    if (i % 10 == 9)
      ros::WallDuration(0.02).sleep();
  }
  const double fuzz_wall = (ros::WallTime::now() - start).toSec();
  ros::WallDuration(0.3).sleep();
  const auto [rate, gap] = rateSince(from);
  EXPECT_GE(rate, 0.9 * settings_.publish_rate) << "over " << fuzz_wall << " s of fuzzing";
  EXPECT_LE(gap, 0.25) << "s: the longest pause in joint_states";
  RecordProperty("longest_gap_ms", std::to_string(1e3 * gap));
  RecordProperty("rate_hz", std::to_string(rate));
  // About 100 of the ~290 set_state calls are plausible enough to be accepted (fewer while a huge force is held).
  EXPECT_GT(accepted_states_, 30) << "too few plausible states were accepted for the run to mean much";
  EXPECT_GT(linearizations_, 20) << "too few linearisations succeeded for the run to mean much";
  RecordProperty("equilibria_found", equilibria_);
  RecordProperty("linearizations", linearizations_);
  {
    std::lock_guard<std::mutex> lock(arrivals_.mutex);
    EXPECT_EQ(arrivals_.non_finite, 0) << "joint states with a non-finite entry";
    EXPECT_EQ(arrivals_.non_finite_energy, 0) << "energy samples with a non-finite entry";
  }

  // 2. A known state, paused; then inputs that must all be refused. Nothing may change: not the state, not the
  // energies and work, not the held input (the effort).
  std_srvs::Empty reset;
  ASSERT_TRUE(reset_.call(reset));
  SetState good;
  good.request.position = model_->description().default_position;
  good.request.velocity = model_->description().default_velocity;
  ASSERT_TRUE(set_state_.call(good));
  ASSERT_TRUE(good.response.success) << good.response.message;
  std_srvs::SetBool pause;
  pause.request.data = true;
  ASSERT_TRUE(pause_.call(pause));
  ros::WallDuration(0.1).sleep();
  GetEnergy before;
  ASSERT_TRUE(get_energy_.call(before));
  const auto sample_before = latest();
  ASSERT_TRUE(sample_before);
  for (int i = 0; i < kRefusedInputs; ++i)
  {
    ASSERT_TRUE(sendOne(h, true)) << "refused input " << i << ": a service call went unanswered";
    if (i % 50 == 49)
    {
      GetEnergy now;
      ASSERT_TRUE(get_energy_.call(now));
      EXPECT_EQ(now.response.energy.kinetic, before.response.energy.kinetic) << "after refused input " << i;
      EXPECT_EQ(now.response.energy.potential, before.response.energy.potential) << "after refused input " << i;
      EXPECT_EQ(now.response.energy.input_work, before.response.energy.input_work) << "after refused input " << i;
    }
  }
  ros::WallDuration(0.2).sleep();  // the last topic messages reach a boundary
  const auto sample_after = latest();
  ASSERT_TRUE(sample_after);
  EXPECT_GT(sample_after->header.stamp, sample_before->header.stamp) << "a paused node goes on publishing";
  EXPECT_EQ(sample_after->position, sample_before->position);
  EXPECT_EQ(sample_after->velocity, sample_before->velocity);
  EXPECT_EQ(sample_after->effort, sample_before->effort) << "a refused input replaced the held one";

  pause.request.data = false;
  ASSERT_TRUE(pause_.call(pause));
  EXPECT_TRUE(pause.response.success) << pause.response.message;
}

INSTANTIATE_TEST_SUITE_P(EveryNode, Fuzz, ::testing::Values("cart_pendulum", "spring_pendulum", "atwood_machine"));

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "fuzz_test", 2);
}
