// The generic node on a system file with rigid bodies (the .test names its namespace in ~ns): get_equations counts
// the particles and bodies, every body's tf frame is its centre of mass turned by its angle (the offline model's
// frames at the sample's q, to 1e-12), each body is drawn as its shape in its own frame, and under /clock the samples
// under a constant input equal the offline engine's integration of the same compiled model, bit for bit; linearize
// answers as the offline linearisation, and find_equilibrium with an equilibrium of the model. A file with velocity
// constraints has them on constraint_forces, held to 1e-10, with the offline KKT solve's forces at every sample, and
// the knife edge and the rolling disk follow their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <visualization_msgs/MarkerArray.h>

#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/FindEquilibrium.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/ros/node_main.h"
#include "lagrangian_sim/ros/sample_messages.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "ros_test_support.h"
#include "../velocity_constraint_references.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
std::string ns()
{
  return "/" + ros::NodeHandle("~").param<std::string>("ns", "");
}

std::string nodeName()
{
  return ns() + "/simulator";
}

std::shared_ptr<const CompiledModel> modelOfFileNode()
{
  ParameterReader params{ros::NodeHandle(nodeName())};
  SystemFile file = readSystemFile(resolvePackageUrl(params.text("system_file", "")));
  readParameterValues(file, params);
  return compileSystemModel(file);
}

// A file that keeps constraints (of either kind) has no minimal coordinates for linearize and find_equilibrium:
// whether it is one, and then that the service refused it with the reason.
template <class Response>
bool refusedForKeptConstraints(const Model& model, const Response& response)
{
  if (!model.keepsConstraints())
    return false;
  EXPECT_FALSE(response.success);
  EXPECT_NE(response.message.find("constraint"), std::string::npos) << response.message;
  return true;
}

TEST(RigidBodyNode, CountsFramesAndShapesComeFromTheBodies)
{
  const auto model = modelOfFileNode();
  const SystemDescription& d = model->description();
  ASSERT_FALSE(d.bodies.empty());
  const auto eq = call<GetEquations>(ns() + "/get_equations");
  EXPECT_EQ(eq.response.particles, static_cast<int>(d.particles.size()));
  EXPECT_EQ(eq.response.bodies, static_cast<int>(d.bodies.size()));
  EXPECT_EQ(eq.response.coordinates.size(), static_cast<std::size_t>(model->coordinateCount()));
  // The notes' M = 2N + 3B (+ E) - K_H - K_S (3N + 6B in space): the velocities' freedom, E the coordinates of a
  // `lagrangian` term beyond the points' (the rolling disk's spin; a file with them eliminates none).
  EXPECT_EQ(eq.response.degrees_of_freedom,
            model->coordinateCount() - model->constraintCount() - model->velocityConstraintCount());
  EXPECT_EQ(eq.response.nonholonomic_constraints, model->velocityConstraintCount());
  // A point carries 2 coordinates in the plane and 3 in space, a body 3 in the plane and 6 in space.
  const bool space = d.bodies.front().spatial;
  const int points =
      (space ? 3 : 2) * static_cast<int>(d.particles.size()) + (space ? 6 : 3) * static_cast<int>(d.bodies.size());
  EXPECT_EQ(eq.response.holonomic_constraints, points + std::max(0, model->coordinateCount() - points) -
                                                   eq.response.degrees_of_freedom -
                                                   eq.response.nonholonomic_constraints);
  ASSERT_EQ(eq.response.velocity_constraint_names.size(), d.velocity_constraints.size());
  for (std::size_t k = 0; k < d.velocity_constraints.size(); ++k)
    EXPECT_EQ(eq.response.velocity_constraint_names[k], d.velocity_constraints[k].name);

  // Every shape's marker in its body's frame: a rod a box of its length along the frame's z (the body's y).
  const auto markers = waitFor<visualization_msgs::MarkerArray>(ns() + "/markers");
  ASSERT_TRUE(markers);
  for (const BodyInfo& body : d.bodies)
  {
    bool found = false;
    for (const auto& m : markers->markers)
      if (m.ns == body.name)
      {
        found = true;
        EXPECT_EQ(m.header.frame_id, body.name);
        if (body.shape == BodyInfo::kRod)
        {
          EXPECT_EQ(m.type, visualization_msgs::Marker::CUBE);
          EXPECT_NEAR(m.scale.z, body.size[0], 1e-12);
        }
      }
    EXPECT_TRUE(found) << "no marker for body " << body.name;
  }

  // tf: each body's frame at the sample's q (the same stamp), as the model's frames put it.
  const std::vector<int> parents = frameParents(d.name, d.frames, model->coordinateCount(), d.points());
  std::vector<std::string> names;
  for (const BodyInfo& body : d.bodies)
    names.push_back(body.name);
  StampedFrames recorder(ns());
  const auto samples = recorder.complete(names, 20);
  ASSERT_GE(samples.size(), 20u) << "joint states and body frames with the same stamps";
  double worst = 0.0, off_rotation = 0.0;
  for (const auto& [stamp, sample] : samples)
  {
    const double t = stamp.toSec();  // simulated time, under /clock
    const auto r = model->pointsInWorld(sample.q, t);
    const auto rotations = model->bodyRotationsInWorld(sample.q, t);
    const std::vector<Eigen::Isometry3d> expected = rootTransforms(d.frames, parents, sample.q, &r, &rotations);
    for (std::size_t f = 0; f < d.frames.size(); ++f)
    {
      if (d.frames[f].body < 0)
        continue;
      const auto& msg = sample.frames.at(d.frames[f].name);
      EXPECT_EQ(msg.header.frame_id, "world");
      const Eigen::Isometry3d got = toEigen(msg.transform);
      // tf carries R(q) as a unit quaternion: where R is a rotation only to the integrator's accuracy (a quaternion's
      // coordinates, whose norm a kept constraint holds), the rotation tf can carry is R's quaternion, normalised.
      const Eigen::Matrix3d rotation = Eigen::Quaterniond(expected[f].linear()).normalized().toRotationMatrix();
      worst =
          std::max({worst, (got.translation() - expected[f].translation()).norm(), (got.linear() - rotation).norm()});
      off_rotation = std::max(off_rotation, (expected[f].linear() - rotation).norm());
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(off_rotation, 1e-9);  // R(q) itself a rotation to 1e-9
}

// The closed forms of test_spatial_bodies against the node itself: on 50 of its own samples (the file's initial state,
// no input yet), written out from the Euler angles, the heavy top's E, p_psi and p_phi, and the tossed book's energy
// of rotation and angular momentum in space, stay constant to 1e-9 relative (measured 2.8e-12 and 2.2e-11 at the
// default tolerances).
TEST(RigidBodyNode, SpatialIntegralsHoldOnTheNode)
{
  ParameterReader params{ros::NodeHandle(nodeName())};
  SystemFile file = readSystemFile(resolvePackageUrl(params.text("system_file", "")));
  readParameterValues(file, params);
  const std::string& name = file.derivation.system;
  if (name != "heavy_top" && name != "tumbling_book")
    GTEST_SKIP() << name << " has no spatial reference here";
  const auto value = [&](const std::string& parameter)
  {
    for (std::size_t i = 0; i < file.parameters.size(); ++i)
      if (file.parameters[i].name == parameter)
        return file.parameter_values[i];
    ADD_FAILURE() << "no parameter " << parameter;
    return 0.0;
  };
  // Z-X-Z Euler angles (psi, theta, phi): R = Rz(psi) Rx(theta) Rz(phi) and the angular velocity in body axes.
  const auto rotation = [](double psi, double theta, double phi)
  {
    return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()))
        .toRotationMatrix();
  };
  const auto rate = [](double theta, double phi, double psi_dot, double theta_dot, double phi_dot)
  {
    return Eigen::Vector3d(psi_dot * std::sin(theta) * std::sin(phi) + theta_dot * std::cos(phi),
                           psi_dot * std::sin(theta) * std::cos(phi) - theta_dot * std::sin(phi),
                           psi_dot * std::cos(theta) + phi_dot);
  };
  const auto integrals = [&](const sensor_msgs::JointState& m)
  {
    const std::vector<double>& q = m.position;
    const std::vector<double>& v = m.velocity;
    if (name == "heavy_top")
    {
      const double A = value("I_1") + value("m") * value("l") * value("l"), C = value("I_3");
      const double s = std::sin(q[1]), c = std::cos(q[1]), w3 = v[2] + v[0] * c;
      return Eigen::Vector4d(
          0.5 * A * (v[1] * v[1] + v[0] * v[0] * s * s) + 0.5 * C * w3 * w3 + value("m") * value("g") * value("l") * c,
          A * v[0] * s * s + C * w3 * c, C * w3, 0.0);
    }
    const double m_ = value("m"), a = value("a"), b = value("b"), c = value("c");
    const Eigen::Vector3d inertia(m_ * (b * b + c * c) / 12, m_ * (a * a + c * c) / 12, m_ * (a * a + b * b) / 12);
    const Eigen::Vector3d omega = rate(q[4], q[5], v[3], v[4], v[5]);
    const Eigen::Vector3d L = rotation(q[3], q[4], q[5]) * inertia.cwiseProduct(omega);
    return Eigen::Vector4d(0.5 * inertia.dot(omega.cwiseProduct(omega)), L.x(), L.y(), L.z());
  };
  JointStateRecorder recorder(ns());
  std::vector<Eigen::Vector4d> values;
  for (int i = 0; i < 50; ++i)
  {
    const auto sample = recorder.next([](const sensor_msgs::JointState&) { return true; });
    ASSERT_TRUE(sample) << "no joint state";
    values.push_back(integrals(*sample));
  }
  // Each integral relative to its own size; the book's momentum's components relative to |L|.
  const Eigen::Vector4d& first = values.front();
  const double momentum = first.tail<3>().norm();
  const Eigen::Vector4d scale = name == "heavy_top"
                                    ? Eigen::Vector4d(std::abs(first[0]), std::abs(first[1]), std::abs(first[2]), 1.0)
                                    : Eigen::Vector4d(std::abs(first[0]), momentum, momentum, momentum);
  double drift = 0.0;
  for (const Eigen::Vector4d& x : values)
    drift = std::max(drift, ((x - first).array().abs() / scale.array()).maxCoeff());
  EXPECT_LE(drift, 1e-9);
}

// Without inputs (before any test pushes), every constraint_forces sample of a file with velocity constraints names
// them after the holonomic ones, holds them (|A q' + a0| <= 1e-10) and reports the forces the offline KKT solve gives
// at the joint state of the same stamp (1e-9 N).
TEST(RigidBodyNode, VelocityConstraintsAreHeldAndTheirForcesReported)
{
  const auto model = modelOfFileNode();
  const SystemDescription& d = model->description();
  const int m = model->constraintCount(), s = model->velocityConstraintCount();
  if (s == 0)
    GTEST_SKIP() << d.name << " has no velocity constraints";
  ros::NodeHandle nh;
  std::mutex mutex;
  std::map<double, State> states;
  std::map<double, ConstraintForces> forces;
  const auto joints = nh.subscribe<sensor_msgs::JointState>(
      ns() + "/joint_states", 1000,
      [&](const sensor_msgs::JointStateConstPtr& msg)
      {
        std::lock_guard<std::mutex> lock(mutex);
        states[msg->header.stamp.toSec()] = State{vec(msg->position), vec(msg->velocity)};
      });
  const auto constraint = nh.subscribe<ConstraintForces>(ns() + "/constraint_forces", 1000,
                                                         [&](const ConstraintForces::ConstPtr& msg)
                                                         {
                                                           std::lock_guard<std::mutex> lock(mutex);
                                                           forces[msg->header.stamp.toSec()] = *msg;
                                                         });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  const auto matched = [&]
  {
    std::lock_guard<std::mutex> lock(mutex);
    int both = 0;
    for (const auto& [stamp, msg] : forces)
      both += states.count(stamp) > 0;
    return both;
  };
  while (matched() < 20 && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
  std::lock_guard<std::mutex> lock(mutex);
  double residual = 0.0, difference = 0.0;
  int compared = 0;
  for (const auto& [stamp, msg] : forces)
  {
    ASSERT_EQ(msg.names.size(), static_cast<std::size_t>(m + s));
    for (int k = 0; k < s; ++k)
      EXPECT_EQ(msg.names[m + k], d.velocity_constraints[k].name);
    ASSERT_EQ(msg.velocity_residuals.size(), static_cast<std::size_t>(m + s));
    for (int k = 0; k < s; ++k)
      residual = std::max(residual, std::abs(msg.velocity_residuals[m + k]));
    const auto state = states.find(stamp);
    if (state == states.end())
      continue;
    const ConstrainedAcceleration offline = constrainedDynamics(*model, stamp, state->second, model->zeroInput());
    ASSERT_EQ(msg.forces.size(), static_cast<std::size_t>(offline.forces.size()));
    for (int k = 0; k < m + s; ++k)
      difference = std::max(difference, std::abs(msg.forces[k] - offline.forces[k]));
    ++compared;
  }
  EXPECT_GE(compared, 20) << "constraint forces and joint states with the same stamps";
  EXPECT_LE(residual, 1e-10);
  EXPECT_LE(difference, 1e-9);

  // The independent references against the node itself: every sample so far (from the file's initial state at t = 0,
  // no input yet) on its closed form (velocity_constraint_references.h), as the offline engine is.
  double off = 0.0;
  for (const auto& [t, state] : states)
  {
    if (d.name == "knife_edge")
      off = std::max(
          off, (state.position - lagrangian_sim::testing::KnifeEdgeReference().position(t)).lpNorm<Eigen::Infinity>());
    if (d.name == "rolling_disk")
      off = std::max(
          off,
          (state.position - lagrangian_sim::testing::RollingDiskReference().position(t)).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(off, 1e-9);

  // A state whose velocity breaks a velocity constraint is refused, naming it.
  ASSERT_FALSE(states.empty());
  SetState set;
  set.request.position = toStd(states.rbegin()->second.position);
  set.request.velocity = toStd(states.rbegin()->second.velocity);
  Eigen::MatrixXd a(s, model->coordinateCount());
  model->velocityConstraints(states.rbegin()->second.position.data(), nullptr, 0.0, nullptr, a.data(), nullptr,
                             nullptr);
  for (int j = 0; j < model->coordinateCount(); ++j)
    set.request.velocity[j] += 0.5 * a(0, j);  // along the first constraint's normal: A q' changes by 0.5 |a|^2
  set = call(ns() + "/set_state", set);
  EXPECT_FALSE(set.response.success);
  EXPECT_NE(set.response.message.find("velocity constraint '" + d.velocity_constraints[0].name + "'"),
            std::string::npos)
      << set.response.message;
}

TEST(RigidBodyNode, TrajectoryMatchesOfflineIntegrationBitForBit)
{
  const auto model = modelOfFileNode();
  const NodeSettings settings = settingsOfNode(*model, nodeName());
  ASSERT_TRUE(settings.publish_clock);
  const double dt = 1.0 / settings.publish_rate;
  Eigen::VectorXd u = Eigen::VectorXd::Constant(model->inputCount(), 0.25);

  ros::NodeHandle nh;
  std::mutex mutex;
  std::map<long, std::pair<Eigen::VectorXd, Eigen::VectorXd>> samples;
  bool recording = false;
  const auto sub = nh.subscribe<sensor_msgs::JointState>(
      ns() + "/joint_states", 100000,
      [&](const sensor_msgs::JointStateConstPtr& m)
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (recording)
          samples[std::lround(m->header.stamp.toSec() / dt)] = {vec(m->position), vec(m->velocity)};
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  // The node's force topic: a Float64 for one input, a Float64MultiArray in the file's input order for several.
  const auto pub = u.size() == 1 ? nh.advertise<std_msgs::Float64>(ns() + "/force", 10)
                                 : nh.advertise<std_msgs::Float64MultiArray>(ns() + "/force", 10);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (((u.size() > 0 && pub.getNumSubscribers() == 0) || sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(sub.getNumPublishers() > 0 && (u.size() == 0 || pub.getNumSubscribers() > 0)) << "no connection";

  setPaused(ns(), true);
  call<std_srvs::Empty>(ns() + "/reset");
  ros::WallDuration(0.3).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = true;
  }
  if (u.size() > 0)
  {
    if (u.size() == 1)
    {
      std_msgs::Float64 m;
      m.data = u[0];
      pub.publish(m);
    }
    else
    {
      std_msgs::Float64MultiArray m;
      m.data.assign(u.data(), u.data() + u.size());
      pub.publish(m);
    }
    // Held once get_equations evaluates Q at the initial state under it.
    const Eigen::VectorXd q_expected =
        model->dynamics(settings.initial, 0.0, Input{u, Eigen::VectorXd()}).generalized_force;
    bool held = false;
    while (!held && ros::WallTime::now() < deadline)
    {
      const auto eq = call<GetEquations>(ns() + "/get_equations");
      held = (vec(eq.response.generalized_force) - q_expected).lpNorm<Eigen::Infinity>() < 1e-12;
      ros::WallDuration(0.002).sleep();
    }
    ASSERT_TRUE(held) << "the input was not taken";
  }
  setPaused(ns(), false);
  const auto latest = [&]
  {
    std::lock_guard<std::mutex> lock(mutex);
    return samples.empty() ? -1L : samples.rbegin()->first;
  };
  while (latest() * dt < 1.5 && ros::WallTime::now() < deadline)
    ros::WallDuration(0.001).sleep();
  setPaused(ns(), true);
  ros::WallDuration(0.2).sleep();

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(samples.empty());
  Simulation offline(model, settings.integrator, settings.initial);
  offline.setInput(Input{u, Eigen::VectorXd()});
  const long n = samples.rbegin()->first;
  ASSERT_GE(n * dt, 1.5) << "the node did not reach t = 1.5 s";
  double worst = 0.0;
  long compared = 0;
  for (long k = 0; k <= n; ++k)
  {
    const auto it = samples.find(k);
    if (it != samples.end())
    {
      worst = std::max({worst, (it->second.first - offline.state().position).lpNorm<Eigen::Infinity>(),
                        (it->second.second - offline.state().velocity).lpNorm<Eigen::Infinity>()});
      ++compared;
    }
    offline.advanceTo(static_cast<double>(k + 1) * dt);
  }
  EXPECT_GE(compared, 30) << "too few samples received to compare";
  EXPECT_EQ(worst, 0.0) << compared << " of " << n + 1 << " samples";
  EXPECT_GT((samples.rbegin()->second.first - settings.initial.position).norm(), 1e-3);  // it moved
}

// linearize at the file's initial state answers with the offline linearisation of the same model (A and B to
// 1e-12); a file that keeps constraints has no minimal coordinates to linearise in, and is refused with the reason.
TEST(RigidBodyNode, LinearizeAnswersAsTheOfflineModel)
{
  const auto model = modelOfFileNode();
  const NodeSettings settings = settingsOfNode(*model, nodeName());
  Linearize srv;
  srv.request.position = toStd(settings.initial.position);
  srv.request.velocity.assign(static_cast<std::size_t>(model->coordinateCount()), 0.0);
  srv.request.input.assign(static_cast<std::size_t>(model->inputCount() + model->coordinateCount()), 0.0);
  srv = call(ns() + "/linearize", srv);
  if (refusedForKeptConstraints(*model, srv.response))
    return;
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const Linearization offline =
      linearize(*model, 0.0, State{settings.initial.position, Eigen::VectorXd::Zero(model->coordinateCount())},
                model->zeroInput());
  ASSERT_EQ(srv.response.a.size(), static_cast<std::size_t>(offline.a.size()));
  ASSERT_EQ(srv.response.b.size(), static_cast<std::size_t>(offline.b.size()));
  double worst = 0.0;
  for (Eigen::Index i = 0; i < offline.a.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < offline.a.cols(); ++j)
      worst = std::max(worst, std::abs(srv.response.a[i * offline.a.cols() + j] - offline.a(i, j)));
    for (Eigen::Index j = 0; j < offline.b.cols(); ++j)
      worst = std::max(worst, std::abs(srv.response.b[i * offline.b.cols() + j] - offline.b(i, j)));
  }
  EXPECT_LE(worst, 1e-12);
}

// find_equilibrium from the file's initial position, without inputs: an equilibrium of the offline model (q'' = 0 at
// rest to 1e-9, U there to 1e-12); a file that keeps constraints, or has no equilibrium to find from there, is refused
// with the reason.
TEST(RigidBodyNode, FindEquilibriumFindsOneOfTheModel)
{
  const auto model = modelOfFileNode();
  const NodeSettings settings = settingsOfNode(*model, nodeName());
  FindEquilibrium srv;
  srv.request.position = toStd(settings.initial.position);
  srv.request.input.assign(static_cast<std::size_t>(model->inputCount()), 0.0);
  srv = call(ns() + "/find_equilibrium", srv);
  if (refusedForKeptConstraints(*model, srv.response))
    return;
  // A system with none to find (the .test's ~equilibrium false: the tossed book falls; the top's equilibria, upright
  // and hanging, are where its Euler angles are singular) is answered with the reason.
  if (!ros::NodeHandle("~").param("equilibrium", true))
  {
    EXPECT_FALSE(srv.response.success);
    EXPECT_NE(srv.response.message.find("no equilibrium found"), std::string::npos) << srv.response.message;
    return;
  }
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  ASSERT_EQ(srv.response.position.size(), static_cast<std::size_t>(model->coordinateCount()));
  const State rest{vec(srv.response.position), Eigen::VectorXd::Zero(model->coordinateCount())};
  const Dynamics d = model->dynamics(rest, 0.0, model->zeroInput());
  EXPECT_LE(d.acceleration.lpNorm<Eigen::Infinity>(), 1e-9) << srv.response.message;
  EXPECT_NEAR(srv.response.potential, d.potential_energy, 1e-12);
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "rigid_body_node_test", 2);
}
