// One simulator node's interface, for any system (rostest; ~system, ~ns and ~node name the node under test):
// joint names and sizes, every tf frame against the state, the energy topic against get_energy and the engine,
// get_equations against the engine. The node is paused for the comparisons, so that they see one state.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/GetEquations.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
std::string g_system, g_ns, g_node;

class NodeInterface : public ::testing::Test
{
protected:
  void SetUp() override
  {
    model_ = modelOfNode(g_system, g_node);
    settings_ = settingsOfNode(*model_, g_node);
  }
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
};

TEST_F(NodeInterface, JointStatesNameTheCoordinates)
{
  const auto js = waitFor<sensor_msgs::JointState>(g_ns + "/joint_states");
  ASSERT_TRUE(js);
  const auto& coords = model_->description().coordinates;
  ASSERT_EQ(js->name.size(), coords.size());
  for (size_t j = 0; j < coords.size(); ++j)
    EXPECT_EQ(js->name[j], coords[j].name);
  EXPECT_EQ(js->position.size(), coords.size());
  EXPECT_EQ(js->velocity.size(), coords.size());
  EXPECT_EQ(js->effort.size(), coords.size());
}

// Every frame in the root frame equals the model's forward kinematics at the published state (origin and
// orientation, 1e-9), and a frame at a particle sits at r_i(q) (the notes' (x, y) mapped to world (x, z)), 1e-9 m.
TEST_F(NodeInterface, TfFramesAreAtTheParticlePositions)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  setPaused(g_ns, true);
  const auto js = freshJointState(g_ns);
  ASSERT_TRUE(js);
  const Eigen::VectorXd q = vec(js->position);
  const auto r = model_->particlePositions(q);
  const SystemDescription& d = model_->description();
  const auto expected = rootTransforms(
      d.frames, frameParents(d.name, d.frames, model_->coordinateCount(), static_cast<int>(r.size())), q);
  for (size_t i = 0; i < d.frames.size(); ++i)
  {
    const FrameInfo& f = d.frames[i];
    const std::string name = settings_.tf_prefix.empty() ? f.name : settings_.tf_prefix + "/" + f.name;
    ASSERT_TRUE(buffer.canTransform(settings_.frame_id, name, ros::Time(0), ros::Duration(5.0))) << name;
    const Eigen::Isometry3d t = toEigen(buffer.lookupTransform(settings_.frame_id, name, ros::Time(0)).transform);
    EXPECT_LE((t.translation() - expected[i].translation()).norm(), 1e-9) << name;
    EXPECT_LE((t.linear() - expected[i].linear()).norm(), 1e-9) << name;
    EXPECT_NEAR(t.translation().y(), 0.0, 1e-12) << name << " leaves the x-z plane";
    if (f.particle < 0)
      continue;
    EXPECT_NEAR(t.translation().x(), r[static_cast<size_t>(f.particle)].x, 1e-9) << name;
    EXPECT_NEAR(t.translation().z(), r[static_cast<size_t>(f.particle)].y, 1e-9) << name;
  }
  setPaused(g_ns, false);
}

// The energy topic and get_energy report the same state; T, U and L equal the engine's at the published q, q'.
TEST_F(NodeInterface, EnergyTopicMatchesGetEnergyAndTheEngine)
{
  setPaused(g_ns, true);
  const auto js = freshJointState(g_ns);
  const auto topic = waitFor<Energy>(g_ns + "/energy");
  ASSERT_TRUE(js && topic);
  const GetEnergy srv = call<GetEnergy>(g_ns + "/get_energy");
  const Energy& e = srv.response.energy;
  EXPECT_NEAR(topic->kinetic, e.kinetic, 1e-12);
  EXPECT_NEAR(topic->potential, e.potential, 1e-12);
  EXPECT_NEAR(topic->input_work, e.input_work, 1e-12);
  EXPECT_NEAR(topic->action, e.action, 1e-12);
  EXPECT_NEAR(e.total, e.kinetic + e.potential, 1e-12);
  const State s{vec(js->position), vec(js->velocity)};
  EXPECT_NEAR(e.kinetic, model_->kineticEnergy(s, 0.0), 1e-12);
  EXPECT_NEAR(e.potential, model_->potentialEnergy(s.position, 0.0), 1e-12);
  EXPECT_NEAR(e.lagrangian, e.kinetic - e.potential, 1e-12);
  setPaused(g_ns, false);
}

// The notes' counts (N, K_H, M = 2N - K_H - K_S) and the numbers of M q'' + h = Q at the current state.
TEST_F(NodeInterface, GetEquationsDescribesTheCurrentState)
{
  setPaused(g_ns, true);
  const auto js = freshJointState(g_ns);
  ASSERT_TRUE(js);
  const GetEquations srv = call<GetEquations>(g_ns + "/get_equations");
  const auto& r = srv.response;
  const SystemDescription& d = model_->description();
  EXPECT_EQ(r.system, g_system);
  EXPECT_EQ(r.degrees_of_freedom, 2 * r.particles - r.holonomic_constraints - r.nonholonomic_constraints);
  EXPECT_EQ(r.degrees_of_freedom, d.coordinateCount());
  // docs/errata.md, "Degrees of freedom".
  const std::map<std::string, std::array<int, 3>> counts{
      {"cart_pendulum", {2, 2, 2}}, {"spring_pendulum", {1, 0, 2}}, {"atwood_machine", {2, 3, 1}}};
  ASSERT_TRUE(counts.count(g_system));
  EXPECT_EQ(r.particles, counts.at(g_system)[0]);
  EXPECT_EQ(r.holonomic_constraints, counts.at(g_system)[1]);
  EXPECT_EQ(r.degrees_of_freedom, counts.at(g_system)[2]);
  const Dynamics dyn = model_->dynamics(State{vec(js->position), vec(js->velocity)}, 0.0, model_->zeroInput());
  const int n = d.coordinateCount();
  ASSERT_EQ(r.mass_matrix.size(), static_cast<size_t>(n * n));
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
      EXPECT_NEAR(r.mass_matrix[static_cast<size_t>(i * n + j)], dyn.mass_matrix(i, j), 1e-12);
    EXPECT_NEAR(r.bias[static_cast<size_t>(i)], dyn.bias[i], 1e-12);
    EXPECT_NEAR(r.acceleration[static_cast<size_t>(i)], dyn.acceleration[i], 1e-12);
  }
  setPaused(g_ns, false);
}

// The symbolic fields are the offline derivation's (the equations tool's) for the node's formulation. Compared as
// expressions: the printed term order follows GiNaC's hashes, which differ between processes.
TEST_F(NodeInterface, GetEquationsCarriesTheSymbolicDerivation)
{
  const GetEquations srv = call<GetEquations>(g_ns + "/get_equations");
  const auto& r = srv.response;
  const SymbolicDerivation d = derivationOfNode(g_system, *model_);
  GiNaC::parser reader(d.symbols(), true);
  const auto same = [&](const std::string& text, const GiNaC::ex& e)
  { return simplifyTrig(reader(text) - e).is_zero(); };
  EXPECT_TRUE(same(r.lagrangian, d.lagrangian)) << r.lagrangian;
  EXPECT_TRUE(same(r.kinetic_energy, d.kinetic)) << r.kinetic_energy;
  EXPECT_TRUE(same(r.potential_energy, d.potential)) << r.potential_energy;
  ASSERT_EQ(r.equations.size(), d.lhs.size());
  ASSERT_EQ(r.equations_latex.size(), d.lhs.size());
  ASSERT_EQ(r.generalized_forces.size(), d.lhs.size());
  for (size_t j = 0; j < d.lhs.size(); ++j)
  {
    const auto split = r.equations[j].find(" = ");
    ASSERT_NE(split, std::string::npos) << r.equations[j];
    EXPECT_TRUE(same(r.equations[j].substr(0, split), d.lhs[j])) << r.equations[j];
    EXPECT_TRUE(same(r.equations[j].substr(split + 3), d.rhs[j])) << r.equations[j];
    EXPECT_TRUE(same(r.generalized_forces[j], d.generalized_forces[j])) << r.generalized_forces[j];
    EXPECT_NE(r.equations_latex[j].find("\\ddot{"), std::string::npos) << r.equations_latex[j];
  }
  EXPECT_FALSE(r.lagrangian_latex.empty());
}

// Every marker's frame exists in tf, and each body (a sphere or box at a particle's frame) sits, in the root frame,
// at that particle's r_i(q) of the published state, to 1e-9 m.
TEST_F(NodeInterface, MarkersAreInTfFramesAndBodiesFollowTheState)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  setPaused(g_ns, true);
  const auto js = freshJointState(g_ns);
  waitFor<visualization_msgs::MarkerArray>(g_ns + "/markers");
  const auto markers = waitFor<visualization_msgs::MarkerArray>(g_ns + "/markers");
  ASSERT_TRUE(js && markers);
  const auto r = model_->particlePositions(vec(js->position));
  int bodies = 0;
  bool trail = false;
  for (const auto& m : markers->markers)
  {
    ASSERT_TRUE(buffer.canTransform(settings_.frame_id, m.header.frame_id, ros::Time(0), ros::Duration(5.0)))
        << m.ns << " in " << m.header.frame_id;
    trail = trail || m.ns.find("_trail") != std::string::npos;
    if (m.type != visualization_msgs::Marker::SPHERE && m.type != visualization_msgs::Marker::CUBE)
      continue;
    for (const FrameInfo& f : model_->description().frames)
    {
      const std::string name = settings_.tf_prefix.empty() ? f.name : settings_.tf_prefix + "/" + f.name;
      if (f.particle < 0 || name != m.header.frame_id)
        continue;
      const Eigen::Isometry3d t = toEigen(buffer.lookupTransform(settings_.frame_id, name, ros::Time(0)).transform);
      const Eigen::Vector3d p = t * Eigen::Vector3d(m.pose.position.x, m.pose.position.y, m.pose.position.z);
      EXPECT_NEAR(p.x(), r[static_cast<size_t>(f.particle)].x, 1e-9) << m.ns;
      EXPECT_NEAR(p.y(), 0.0, 1e-12) << m.ns;
      EXPECT_NEAR(p.z(), r[static_cast<size_t>(f.particle)].y, 1e-9) << m.ns;
      EXPECT_GT(m.scale.x, 0.0) << m.ns;
      ++bodies;
    }
  }
  EXPECT_EQ(bodies, static_cast<int>(model_->description().particles.size())) << "one body marker per particle";
  EXPECT_TRUE(trail) << "trail_length is 2 s in the launch file";
  setPaused(g_ns, false);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_interface_test");
  ros::NodeHandle pnh("~");
  pnh.getParam("system", g_system);
  pnh.getParam("ns", g_ns);
  pnh.getParam("node", g_node);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
