// A node in the constrained formulation (~formulation: constrained, integrated by IDA) beside the minimal
// formulation of the same system, run offline here from the node's own parameters and initial state: joint_states
// (minimal coordinates) and constraint_forces agree sample by sample to 1e-8, through a push on the force topic
// that the offline run applies at the output step where the node's joint_states show it; find_equilibrium answers the
// textbook equilibria; get_equations reports the Cartesian coordinates, the constraints and the unchanged counts;
// linearize answers in minimal coordinates.
#include <cmath>
#include <map>
#include <mutex>

#include <geometry_msgs/Vector3.h>
#include <gtest/gtest.h>
#include <std_msgs/Float64.h>

#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/FindEquilibrium.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/ros/sample_messages.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
std::string param(const std::string& name)
{
  std::string value;
  ros::NodeHandle("~").getParam(name, value);
  return value;
}

double parameterValue(const Model& model, const std::string& name)
{
  for (const ParameterDescription& p : model.description().parameters)
    if (p.name == name)
      return p.value;
  ADD_FAILURE() << "no parameter " << name;
  return NAN;
}

FindEquilibrium::Response findEquilibrium(const std::string& ns, std::vector<double> position,
                                          std::vector<double> input)
{
  FindEquilibrium srv;
  srv.request.position = std::move(position);
  srv.request.input = std::move(input);
  EXPECT_TRUE(ros::service::call(ns + "/find_equilibrium", srv));
  return srv.response;
}

TEST(ConstrainedNode, JointStatesAndConstraintForcesFollowTheMinimalFormulation)
{
  const std::string system = param("system"), ns = param("ns"), node = param("node");
  ParameterReader params{ros::NodeHandle(node)};
  const Formulations models = makeFormulations(system, params);
  const NodeSettings settings = readNodeSettings(params, *models.minimal);
  ASSERT_EQ(settings.formulation, Formulation::kConstrained);
  ASSERT_TRUE(settings.publish_clock) << "the test matches samples by their simulated stamps";

  std::mutex mutex;
  std::map<long, sensor_msgs::JointStateConstPtr> states;
  std::map<long, ConstraintForcesConstPtr> forces;
  const double dt = 1.0 / settings.publish_rate;
  const auto step = [&](const ros::Time& t) { return std::lround(t.toSec() / dt); };
  ros::NodeHandle nh;
  ros::Subscriber a = nh.subscribe<sensor_msgs::JointState>(ns + "/joint_states", 10000,
                                                            [&](const sensor_msgs::JointStateConstPtr& m)
                                                            {
                                                              std::lock_guard<std::mutex> lock(mutex);
                                                              states[step(m->header.stamp)] = m;
                                                            });
  ros::Subscriber b = nh.subscribe<ConstraintForces>(ns + "/constraint_forces", 10000,
                                                     [&](const ConstraintForcesConstPtr& m)
                                                     {
                                                       std::lock_guard<std::mutex> lock(mutex);
                                                       forces[step(m->header.stamp)] = m;
                                                     });
  // A push from about 1.5 s to 3 s (wall): a small force for each system's force topic.
  const double push = system == "atwood_machine" ? -0.05 : 0.5;
  ros::Publisher force = models.minimal->inputCount() == 1 ? nh.advertise<std_msgs::Float64>(ns + "/force", 1)
                                                           : nh.advertise<geometry_msgs::Vector3>(ns + "/force", 1);
  const auto send = [&](double value)
  {
    if (models.minimal->inputCount() == 1)
    {
      std_msgs::Float64 m;
      m.data = value;
      force.publish(m);
    }
    else
    {
      geometry_msgs::Vector3 m;
      m.x = value;
      force.publish(m);
    }
  };
  ros::WallDuration(1.5).sleep();
  send(push);
  ros::WallDuration(1.5).sleep();
  send(0.0);
  ros::WallDuration(1.5).sleep();
  a.shutdown();
  b.shutdown();
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(states.size(), 100u);
  ASSERT_GE(forces.size(), 100u);

  Simulation minimal(models, Formulation::kMinimal, IntegratorOptions{}, settings.initial);
  Eigen::VectorXd pushed = Eigen::VectorXd::Zero(models.minimal->inputCount());
  pushed[0] = push;
  double worst_q = 0.0, worst_f = 0.0;
  int compared = 0, pushed_steps = 0;
  for (long k = 0; k <= states.rbegin()->first; ++k)
  {
    minimal.advanceTo(k * dt);
    const auto s = states.find(k);
    const auto f = forces.find(k);
    if (s == states.end())
    {
      ASSERT_LT(k, states.begin()->first) << "a gap in joint_states at step " << k;  // before the recording: fine
      continue;
    }
    // The node applies an input at an output boundary and publishes that sample with its Q as effort: from this
    // step on, the same input here.
    const bool on = vec(s->second->effort).lpNorm<Eigen::Infinity>() > 0.0;
    minimal.setInput(Input{on ? pushed : Eigen::VectorXd::Zero(pushed.size()), Eigen::VectorXd()});
    pushed_steps += on ? 1 : 0;
    if (f == forces.end())
      continue;
    ++compared;
    worst_q = std::max(worst_q, (vec(s->second->position) - minimal.state().position).lpNorm<Eigen::Infinity>());
    const ConstrainedAcceleration c = minimal.constraintForces();
    ASSERT_EQ(f->second->names.size(), minimal.constraints().size());
    ASSERT_EQ(f->second->forces.size(), static_cast<size_t>(c.forces.size()));
    if (c.forces.size() > 0)
    {
      const double scale = std::max(1.0, c.forces.lpNorm<Eigen::Infinity>());
      worst_f = std::max(worst_f, (vec(f->second->forces) - c.forces).lpNorm<Eigen::Infinity>() / scale);
      EXPECT_LE(vec(f->second->residuals).lpNorm<Eigen::Infinity>(), 1e-10);
      EXPECT_LE(vec(f->second->velocity_residuals).lpNorm<Eigen::Infinity>(), 1e-9);
    }
  }
  EXPECT_GE(compared, 100);
  EXPECT_GE(pushed_steps, 50) << "the push was not seen in joint_states";
  EXPECT_LE(worst_q, 1e-8) << system;
  EXPECT_LE(worst_f, 1e-8) << system;
  RecordProperty("samples_compared", compared);
  RecordProperty("worst_position_error", std::to_string(worst_q));
}

TEST(ConstrainedNode, GetEquationsReportsTheConstrainedFormulation)
{
  const std::string system = param("system"), ns = param("ns");
  DefaultParameters defaults;
  const Formulations models = makeFormulations(system, defaults);
  GetEquations srv;
  ASSERT_TRUE(ros::service::call(ns + "/get_equations", srv));
  EXPECT_EQ(srv.response.formulation, "constrained");
  EXPECT_EQ(srv.response.coordinates.size(), static_cast<size_t>(models.constrained->coordinateCount()));
  EXPECT_EQ(srv.response.constraint_names.size(), static_cast<size_t>(models.constrained->constraintCount()));
  EXPECT_EQ(srv.response.constraints.size(), srv.response.constraint_names.size());
  EXPECT_EQ(srv.response.multipliers.size(), srv.response.constraint_names.size());
  // The notes' count does not depend on the formulation.
  EXPECT_EQ(srv.response.degrees_of_freedom, models.minimal->coordinateCount());
  EXPECT_EQ(srv.response.holonomic_constraints, models.minimal->description().eliminated_constraints);
  EXPECT_EQ(srv.response.equations.size(), srv.response.coordinates.size());
}

// linearize answers in the minimal coordinates of joint_states in the constrained formulation too: the same A and B
// as the offline linearisation of the minimal formulation at a state and input given, an empty request linearises
// at the current state, and a request of the wrong size is refused by name.
TEST(ConstrainedNode, LinearizeAnswersInMinimalCoordinates)
{
  const std::string system = param("system"), ns = param("ns"), node = param("node");
  ParameterReader params{ros::NodeHandle(node)};
  const Formulations models = makeFormulations(system, params);
  const Model& m = *models.minimal;
  const int n = m.coordinateCount(), k = m.inputCount();
  State s{Eigen::Map<const Eigen::VectorXd>(m.description().default_position.data(), n), Eigen::VectorXd(n)};
  for (int j = 0; j < n; ++j)
  {
    s.position[j] += 0.05 * (j + 1);
    s.velocity[j] = 0.3 - 0.2 * j;
  }
  Input u = m.zeroInput();
  u.applied.setConstant(0.7);
  u.generalized.setConstant(-0.2);
  Linearize srv;
  srv.request.position = toStd(s.position);
  srv.request.velocity = toStd(s.velocity);
  Eigen::VectorXd all(k + n);
  all << u.applied, u.generalized;
  srv.request.input = toStd(all);
  ASSERT_TRUE(ros::service::call(ns + "/linearize", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const Linearization offline = linearize(m, 0.0, s, u);
  ASSERT_EQ(srv.response.a.size(), static_cast<size_t>(4 * n * n));
  ASSERT_EQ(srv.response.b.size(), static_cast<size_t>(2 * n * (k + n)));
  for (int i = 0; i < 2 * n; ++i)
  {
    for (int j = 0; j < 2 * n; ++j)
      EXPECT_NEAR(srv.response.a[i * 2 * n + j], offline.a(i, j), 1e-12 * (1.0 + std::abs(offline.a(i, j))));
    for (int j = 0; j < k + n; ++j)
      EXPECT_NEAR(srv.response.b[i * (k + n) + j], offline.b(i, j), 1e-12 * (1.0 + std::abs(offline.b(i, j))));
  }
  EXPECT_EQ(srv.response.state_names, offline.state_names);
  EXPECT_EQ(srv.response.input_names, offline.input_names);
  EXPECT_EQ(srv.response.eigenvalues_real.size(), static_cast<size_t>(2 * n));

  Linearize now;
  ASSERT_TRUE(ros::service::call(ns + "/linearize", now));
  EXPECT_TRUE(now.response.success) << now.response.message;
  Linearize bad;
  bad.request.input = {1.0};
  ASSERT_TRUE(ros::service::call(ns + "/linearize", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("input has 1 entries, expected " + std::to_string(k + n)), std::string::npos)
      << bad.response.message;
}

TEST(ConstrainedNode, FindEquilibriumAnswersTheTextbookEquilibria)
{
  const std::string system = param("system"), ns = param("ns"), node = param("node");
  ParameterReader params{ros::NodeHandle(node)};
  const Formulations models = makeFormulations(system, params);
  const Model& m = *models.minimal;
  const double g = parameterValue(m, "gravity");
  if (system == "cart_pendulum")
  {
    const double m_q = parameterValue(m, "cart_mass"), m_p = parameterValue(m, "bob_mass");
    const auto hanging = findEquilibrium(ns, {0.3, 2.8}, {});
    ASSERT_TRUE(hanging.success) << hanging.message;
    EXPECT_NEAR(hanging.position[1], M_PI, 1e-10);
    EXPECT_EQ(hanging.classification, "minimum");
    EXPECT_EQ(hanging.neutral_directions, 1);
    EXPECT_TRUE(hanging.stable);
    ASSERT_EQ(hanging.forces.size(), 2u);
    EXPECT_NEAR(hanging.forces[0], (m_q + m_p) * g, 1e-9);  // rail
    EXPECT_NEAR(hanging.forces[1], m_p * g, 1e-9);          // rod
    const auto upright = findEquilibrium(ns, {0.0, 0.2}, {});
    ASSERT_TRUE(upright.success) << upright.message;
    EXPECT_NEAR(upright.position[1], 0.0, 1e-10);
    EXPECT_EQ(upright.classification, "maximum");
    EXPECT_EQ(upright.neutral_directions, 1);
    EXPECT_FALSE(upright.stable);
    EXPECT_NEAR(upright.forces[1], -m_p * g, 1e-9);  // the rod in compression
  }
  else if (system == "spring_pendulum")
  {
    const double mass = parameterValue(m, "mass"), k = parameterValue(m, "stiffness"),
                 r0 = parameterValue(m, "rest_length");
    const auto rest = findEquilibrium(ns, {1.0, 0.3}, {});
    ASSERT_TRUE(rest.success) << rest.message;
    EXPECT_NEAR(rest.position[0], r0 + mass * g / k, 1e-10);
    EXPECT_NEAR(rest.position[1], 0.0, 1e-10);
    EXPECT_EQ(rest.classification, "minimum");
    EXPECT_TRUE(rest.forces.empty());
    const double push = 2.0;
    const auto tilted = findEquilibrium(ns, {1.0, 0.3}, {push, 0.0});
    ASSERT_TRUE(tilted.success) << tilted.message;
    EXPECT_NEAR(std::tan(tilted.position[1]), push / (mass * g), 1e-10);
  }
  else
  {
    const double m1 = parameterValue(m, "mass1"), m2 = parameterValue(m, "mass2");
    const auto none = findEquilibrium(ns, {1.5}, {});
    EXPECT_FALSE(none.success);
    EXPECT_FALSE(none.message.empty());
    const auto balanced = findEquilibrium(ns, {1.5}, {(m2 - m1) * g});
    ASSERT_TRUE(balanced.success) << balanced.message;
    EXPECT_EQ(balanced.classification, "degenerate");
    ASSERT_EQ(balanced.forces.size(), 3u);
    EXPECT_NEAR(balanced.forces[2], m2 * g, 1e-9);  // the rope holds mass 2 at rest
  }
  // A guess of the wrong size is refused with a message, not a crash.
  const auto wrong = findEquilibrium(ns, {1.0, 2.0, 3.0}, {});
  EXPECT_FALSE(wrong.success);
  EXPECT_NE(wrong.message.find("entries"), std::string::npos) << wrong.message;
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "constrained_node_test", 2);
}
