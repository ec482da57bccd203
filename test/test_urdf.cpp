// The URDF front end (urdf_robot.h) against ROS's own reading of a URDF into KDL (kdl_parser) and KDL's dynamics: a
// 7-joint arm written here for it (joint origins turned by rpy, axes off the frames' axes, a prismatic joint, inertial
// frames turned by rpy with off-diagonal inertias, a massive link fixed mid-chain and a tool fixed at the end), whose
// M, C q' + G and link frames equal KDL's at random states; and bad URDFs refused with the element named.
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/tree_programs.h"
#include "lagrangian_sim/urdf/urdf_robot.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::uniform;

namespace
{
std::string link(const std::string& name, double mass, const std::string& origin, const std::string& inertia)
{
  return "<link name=\"" + name + "\"><inertial><origin " + origin + "/><mass value=\"" + std::to_string(mass) +
         "\"/><inertia " + inertia + "/></inertial></link>\n";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& origin, const std::string& axis)
{
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin " + origin + "/>" + (axis.empty() ? "" : "<axis xyz=\"" + axis + "\"/>") +
         (type == "revolute" || type == "prismatic" ? "<limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"3\"/>"
                                                    : "") +
         "<dynamics damping=\"0.1\" friction=\"0.2\"/></joint>\n";
}

// The arm: base (fixed to the world, its inertia ignored) and seven moving links; link_4 carries a fixed camera with
// mass, link_7 a fixed tool.
std::string armUrdf()
{
  const std::string tensor = "ixx=\"0.021\" iyy=\"0.025\" izz=\"0.017\" ixy=\"0.001\" ixz=\"-0.002\" iyz=\"0.0015\"";
  std::string u = "<robot name=\"test_arm\">\n" + link("base", 5.0, "xyz=\"0 0 0.05\"", tensor);
  const char* axes[7] = {"0 0 1", "0 1 0", "0.6 0 0.8", "0 1 0", "0 0 1", "0 0.28 0.96", "1 0 0"};
  std::string parent = "base";
  for (int k = 1; k <= 7; ++k)
  {
    const std::string name = "link_" + std::to_string(k);
    const std::string rpy = std::to_string(0.3 * k) + " " + std::to_string(-0.2 * k) + " " + std::to_string(0.1 * k);
    u += link(name, 1.0 + 0.25 * k,
              "xyz=\"" + std::to_string(0.01 * k) + " 0.02 " + std::to_string(0.12 - 0.01 * k) + "\" rpy=\"0.2 " +
                  std::to_string(0.1 * k) + " -0.3\"",
              tensor);
    u += joint("joint_" + std::to_string(k),
               k == 5   ? "prismatic"
               : k == 3 ? "continuous"
                        : "revolute",
               parent, name,
               "xyz=\"" + std::to_string(0.02 * k) + " " + std::to_string(-0.01 * k) + " 0.3\" rpy=\"" + rpy + "\"",
               axes[k - 1]);
    parent = name;
  }
  u += link("camera", 0.4, "xyz=\"0.01 0 0.02\" rpy=\"0 0.5 0\"", tensor);
  u += joint("camera_mount", "fixed", "link_4", "camera", "xyz=\"0.05 0.02 0.1\" rpy=\"0.4 0 0.7\"", "");
  u += link("tool", 0.3, "xyz=\"0 0 0.04\"", tensor);
  u += joint("tool_mount", "fixed", "link_7", "tool", "xyz=\"0 0 0.08\" rpy=\"0 0 1.2\"", "");
  return u + "</robot>\n";
}

std::string refusal(const std::string& xml)
{
  try
  {
    readUrdf(xml, "bad.urdf");
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "(accepted)";
}

// M and h = C q' + G against KDL's tree solver of Newton-Euler on kdl_parser's tree from the same text (fixed links
// off the chain to `tip` included), h as the torques at q'' = 0 and M's column j as those at q'' = e_j less G; and
// `tip`'s frame (a link fixed to the last) against KDL's forward kinematics, at 200 random states: 1e-12 relative.
void expectSameAsKdl(const std::string& xml, const UrdfRobot& robot, const std::string& tip)
{
  KDL::Tree kdl_tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml, kdl_tree));
  ASSERT_EQ(kdl_tree.getNrOfJoints(), 7u);
  // KDL's joint numbers by joint name, to the tree's order.
  std::vector<int> kdl_index(7, -1);
  for (const auto& [name, element] : kdl_tree.getSegments())
  {
    const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
    for (int k = 0; k < 7; ++k)
      if (j.getType() != KDL::Joint::None && j.getName() == robot.tree.links[k].joint)
        kdl_index[k] = static_cast<int>(GetTreeElementQNr(element));
  }
  for (int k = 0; k < 7; ++k)
    ASSERT_GE(kdl_index[k], 0) << robot.tree.links[k].joint;
  KDL::TreeIdSolver_RNE newton_euler(kdl_tree, KDL::Vector(0, 0, -9.81));
  KDL::Chain chain;
  ASSERT_TRUE(kdl_tree.getChain(robot.root, tip, chain));
  KDL::ChainFkSolverPos_recursive kinematics(chain);
  const auto model = treeModel(robot.tree);
  const int n = 7;
  std::mt19937_64 rng(7);
  double worst = 0.0, frames = 0.0;
  const auto torques = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd)
  {
    KDL::JntArray a(n), b(n), c(n), out(n);
    for (int k = 0; k < n; ++k)
    {
      a(kdl_index[k]) = q[k];
      b(kdl_index[k]) = qd[k];
      c(kdl_index[k]) = qdd[k];
    }
    EXPECT_GE(newton_euler.CartToJnt(a, b, c, KDL::WrenchMap(), out), 0);
    Eigen::VectorXd tau(n);
    for (int k = 0; k < n; ++k)
      tau[k] = out(kdl_index[k]);
    return tau;
  };
  for (int trial = 0; trial < 200; ++trial)
  {
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int j = 0; j < n; ++j)
    {
      s.position[j] = uniform(rng, -2.0, 2.0);
      s.velocity[j] = uniform(rng, -2.0, 2.0);
    }
    const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n), gravity = torques(s.position, zero, zero);
    Eigen::MatrixXd m(n, n);
    for (int j = 0; j < n; ++j)
      m.col(j) = torques(s.position, zero, Eigen::VectorXd::Unit(n, j)) - gravity;
    worst = std::max(worst, (d.mass_matrix - m).lpNorm<Eigen::Infinity>() / m.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, relativeError(d.bias, torques(s.position, s.velocity, zero)));  // h: no damping in it
    Eigen::VectorXd damping(n);
    for (int j = 0; j < n; ++j)
      damping[j] = -robot.tree.links[j].damping * s.velocity[j];
    EXPECT_EQ(d.generalized_force, damping);  // Q = -b q', exactly
    // The tool's frame: its body's pose by the tree, then its fixed offset, against KDL's end of the chain.
    KDL::JntArray q(n);
    for (int k = 0; k < n; ++k)
      q(k) = s.position[k];  // the chain's joints are the arm's, in order
    const std::vector<LinkPose<double>> poses = linkPoses(robot.tree, s.position.data());
    const UrdfLinkFrame& tool = robot.frames.back();
    ASSERT_EQ(tool.name, tip);
    const LinkPose<double>& body = poses[tool.body];
    KDL::Frame end;
    ASSERT_GE(kinematics.JntToCart(q, end), 0);
    for (int a = 0; a < 3; ++a)
    {
      double p = body.origin[a];
      for (int b = 0; b < 3; ++b)
      {
        p += body.rotation[3 * a + b] * tool.translation[b];
        double r = 0.0;
        for (int c = 0; c < 3; ++c)
          r += body.rotation[3 * a + c] * tool.rotation[3 * c + b];
        frames = std::max(frames, std::abs(r - end.M(a, b)));
      }
      frames = std::max(frames, std::abs(p - end.p(a)));
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(frames, 1e-12);
  std::printf("M, C q' + G against KDL: %.1e relative; the tool's frame: %.1e\n", worst, frames);
}
}  // namespace

TEST(Urdf, ArmEqualsKdlParsersReading)
{
  const std::string xml = armUrdf();
  const UrdfRobot robot = readUrdf(xml, "test_arm.urdf");
  ASSERT_EQ(robot.tree.links.size(), 7u);
  EXPECT_EQ(robot.root, "base");
  EXPECT_EQ(robot.frames.size(), 10u);
  EXPECT_EQ(robot.joints[2].type, "continuous");
  EXPECT_FALSE(robot.joints[2].limited);
  EXPECT_TRUE(robot.joints[4].limited);
  EXPECT_EQ(robot.joints[4].upper, 2.0);
  EXPECT_EQ(robot.joints[0].damping, 0.1);
  expectSameAsKdl(xml, robot, "tool");
}

// The joints' damping takes energy out exactly as the ledger says: the shipped arm released from rest at q = 0.5 rad
// in every joint, E(t) - E(0) equal to the work of the damping forces (Simulation::inputWork, the integral of Q . q')
// to 1e-8 J over 3 s (E0 some 20 J), and that work negative; without damping E stays where it was (1e-8 J).
TEST(Urdf, DampingTakesTheEnergyTheLedgerSays)
{
  UrdfRobot robot = readUrdfFile(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/seven_joint_arm.urdf");
  ASSERT_GT(robot.tree.links[0].damping, 0.0);
  for (bool damped : {true, false})
  {
    KinematicTree tree = robot.tree;
    if (!damped)
      for (TreeLink& l : tree.links)
        l.damping = 0.0;
    const auto model = treeModel(tree);
    const int n = model->coordinateCount();
    Simulation simulation(model, IntegratorOptions{}, {Eigen::VectorXd::Constant(n, 0.5), Eigen::VectorXd::Zero(n)});
    const auto energy = [&] {
      return model->kineticEnergy(simulation.state(), 0.0) + model->potentialEnergy(simulation.state().position, 0.0);
    };
    const double e0 = energy();
    simulation.advanceTo(3.0);
    EXPECT_NEAR(energy() - e0, simulation.inputWork(), 1e-8) << (damped ? "damped" : "undamped");
    if (damped)
      EXPECT_LT(simulation.inputWork(), -0.1);
    else
      EXPECT_EQ(simulation.inputWork(), 0.0);
  }
}

// The arm the package ships (urdf/seven_joint_arm.urdf), read from its file.
TEST(Urdf, ShippedArmEqualsKdlParsersReading)
{
  const std::string path = std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/seven_joint_arm.urdf";
  const UrdfRobot robot = readUrdfFile(path);
  ASSERT_EQ(robot.tree.links.size(), 7u);
  EXPECT_EQ(robot.tree.name, "seven_joint_arm");
  std::ifstream in(path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expectSameAsKdl(xml, robot, "gripper");
}

TEST(Urdf, BadUrdfsAreRefusedByName)
{
  const std::string head = "<robot name=\"bad\">" + link("base", 1, "xyz=\"0 0 0\"",
                                                         "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"");
  const std::string arm =
      link("arm", 1, "xyz=\"0 0 0.1\"", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"");
  const auto expect = [](const std::string& xml, const std::string& says)
  {
    const std::string message = refusal(xml);
    EXPECT_NE(message.find(says), std::string::npos) << message << "\n  expected: " << says;
  };
  expect("<robot name=\"garbage\"><link", "bad.urdf: not a URDF");
  expect(head + arm + joint("free", "floating", "base", "arm", "xyz=\"0 0 0\"", "") + "</robot>",
         "joint 'free' (floating): only revolute, continuous, prismatic and fixed joints");
  expect(head + arm + joint("slide", "planar", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
         "joint 'slide' (planar)");
  expect(head + "<link name=\"arm\"/>" + joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
             "</robot>",
         "link 'arm' moves (joint 'shoulder') but has no <inertial>");
  expect(head + link("arm", 1, "xyz=\"0 0 0\"", "ixx=\"1\" iyy=\"1\" izz=\"3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
             joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
         "link 'arm' (0): the inertia tensor has principal moments");
  expect(head + "</robot>", "robot 'bad' has no movable joint");
  const std::string two =
      head + arm + link("hand", 1, "xyz=\"0 0 0\"", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
      joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
      "<joint name=\"wrist\" type=\"revolute\"><parent link=\"arm\"/><child link=\"hand\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "<mimic joint=\"shoulder\" multiplier=\"2\"/></joint></robot>";
  expect(two, "joint 'wrist' (revolute): mimics joint 'shoulder', and mimic joints are not supported yet");
  EXPECT_NE(refusal(head + arm + arm + "</robot>"), "(accepted)");  // a link twice: urdfdom's own message
}
