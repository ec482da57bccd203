// The frames' joints (FrameInfo) against the definitions' positions r_i(q): every frame at a particle must sit at
// that particle, for random parameters and states, to 1e-12 relative. Also: frames stay in the plane, bad frame
// tables are refused by name, and the URDF names its joints as the coordinates.
#include <gtest/gtest.h>

#include <random>
#include <regex>
#include <string>
#include <vector>

#include "lagrangian_sim/kinematics.h"
#include "lagrangian_sim/urdf_writer.h"
#include "lagrangian_sim/lagrangian_engine.h"
#include "lagrangian_sim/systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::uniform;

namespace
{
constexpr int kSamples = 1000;
constexpr double kRelTol = 1e-12;
const char* const kSystems[] = {"cart_pendulum", "spring_pendulum", "atwood_machine"};

// A model of `name` with every physical parameter drawn from [0.1, 5] in its SI unit.
std::unique_ptr<Model> randomModel(const std::string& name, std::mt19937_64& rng)
{
  return withSystem(name,
                    [&](auto tag) -> std::unique_ptr<Model>
                    {
                      using System = typename decltype(tag)::template Type<double>;
                      System system;
                      for (const auto& spec : System::parameters())
                        system.*(spec.member) = uniform(rng, 0.1, 5.0);
                      return std::make_unique<LagrangianEngine<System>>(system);
                    });
}

std::unique_ptr<Model> defaultModel(const std::string& name)
{
  return withSystem(name,
                    [&](auto tag) -> std::unique_ptr<Model>
                    {
                      using System = typename decltype(tag)::template Type<double>;
                      return std::make_unique<LagrangianEngine<System>>(System{});
                    });
}

TEST(Frames, FrameOriginsAreTheParticlePositions)
{
  std::mt19937_64 rng(5);
  for (const char* name : kSystems)
  {
    double worst = 0.0;
    int checked = 0;
    for (int i = 0; i < kSamples; ++i)
    {
      const auto model = randomModel(name, rng);
      const SystemDescription& d = model->description();
      Eigen::VectorXd q(model->dof());
      for (int j = 0; j < q.size(); ++j)
        q[j] = uniform(rng, -4.0, 4.0);
      const std::vector<int> parents =
          frameParents(d.name, d.frames, model->dof(), static_cast<int>(d.particles.size()));
      const auto frames = rootTransforms(d.frames, parents, q);
      const auto r = model->particlePositions(q);
      for (size_t f = 0; f < d.frames.size(); ++f)
      {
        if (d.frames[f].particle < 0)
          continue;
        const Vec2<double>& ri = r[static_cast<size_t>(d.frames[f].particle)];
        const Eigen::Vector3d expected(ri.x, 0.0, ri.y);  // the notes' e_y is world z
        const double err = (frames[f].translation() - expected).norm() / std::max(1.0, expected.norm());
        worst = std::max(worst, err);
        ++checked;
        ASSERT_LE(err, kRelTol) << name << ": frame " << d.frames[f].name << " at q = " << q.transpose();
      }
    }
    EXPECT_GE(checked, kSamples) << name << ": no frame at a particle";
    RecordProperty(std::string(name) + "_worst", std::to_string(worst));
  }
}

TEST(Frames, EveryFrameKeepsItsYAxisAlongWorldY)
{
  // The markers and the URDF's visuals lie in each frame's x-z plane; that is the system's plane only if no frame
  // tilts out of it.
  std::mt19937_64 rng(6);
  for (const char* name : kSystems)
  {
    const auto model = defaultModel(name);
    const SystemDescription& d = model->description();
    const auto parents = frameParents(d.name, d.frames, model->dof(), static_cast<int>(d.particles.size()));
    for (int i = 0; i < 100; ++i)
    {
      Eigen::VectorXd q(model->dof());
      for (int j = 0; j < q.size(); ++j)
        q[j] = uniform(rng, -4.0, 4.0);
      for (const auto& t : rootTransforms(d.frames, parents, q))
      {
        EXPECT_NEAR(std::abs((t.linear() * Eigen::Vector3d::UnitY()).y()), 1.0, 1e-15) << name;
        EXPECT_EQ(t.translation().y(), 0.0) << name;
      }
    }
  }
}

TEST(Frames, BadFrameTablesAreRefusedByName)
{
  const auto expectRefused = [](const std::vector<FrameInfo>& frames, const std::string& needle)
  {
    try
    {
      frameParents("test_system", frames, 1, 1);
      ADD_FAILURE() << "accepted; expected a message with '" << needle << "'";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const FrameInfo good{"a", "", 0, FrameInfo::kPrismatic, 0, {{0, 0, 0}}, {{1, 0, 0}}};
  EXPECT_NO_THROW(frameParents("test_system", {good}, 1, 1));
  FrameInfo child{"b", "a", -1, FrameInfo::kFixed, -1, {{0, 0, 1}}, {{0, 0, 0}}};
  EXPECT_EQ(frameParents("test_system", {good, child}, 1, 1), (std::vector<int>{-1, 0}));
  expectRefused({child, good}, "frame 'b' has parent 'a'");  // parent listed after the child
  expectRefused({good, good}, "frame 'a' is defined twice");
  FrameInfo tilted = good;
  tilted.axis = {{0, 1, 0}};  // a slide out of the plane
  expectRefused({tilted}, "frame 'a' has a joint axis that leaves the x-z plane");
  FrameInfo turned = good;
  turned.joint = FrameInfo::kRevolute;  // a turn about x
  expectRefused({turned}, "leaves the x-z plane");
  FrameInfo long_axis = good;
  long_axis.axis = {{2, 0, 0}};
  expectRefused({long_axis}, "not a unit vector");
  FrameInfo no_coordinate = good;
  no_coordinate.coordinate = 1;
  expectRefused({no_coordinate}, "driven by coordinate 1 of 1");
  FrameInfo off_plane = child;
  off_plane.origin = {{0, 0.5, 0}};
  expectRefused({good, off_plane}, "frame 'b' has its origin off the plane");
}

std::vector<std::string> jointNames(const std::string& urdf)
{
  std::vector<std::string> out;
  const std::regex joint("<joint name=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

TEST(Urdf, JointsAreNamedAsTheCoordinatesAndLinksCarryThePrefix)
{
  for (const char* name : kSystems)
  {
    const auto model = defaultModel(name);
    const std::string urdf = robotDescription(*model, UrdfOptions{"map", "first", 1000.0});
    const auto joints = jointNames(urdf);
    for (const CoordinateInfo& c : model->description().coordinates)
      EXPECT_EQ(std::count(joints.begin(), joints.end(), c.name), 1) << name << ": joint " << c.name << "\n" << urdf;
    for (const FrameInfo& f : model->description().frames)
      EXPECT_NE(urdf.find(std::string("<link name=\"first/") + f.name + "\""), std::string::npos) << name;
    EXPECT_NE(urdf.find("<link name=\"map\">"), std::string::npos) << name;
    EXPECT_EQ(urdf.find("first/" + joints.front()), std::string::npos) << name << ": joint names are not prefixed";
  }
  // Atwood: mass 2 follows z through a mimic joint.
  const std::string atwood = robotDescription(*defaultModel("atwood_machine"), UrdfOptions{});
  EXPECT_NE(atwood.find("<mimic joint=\"z\" multiplier=\"1\" offset=\"0\"/>"), std::string::npos) << atwood;
  // Parameters set the geometry: the bob sits l up the pole.
  CartPendulum<> long_pole;
  long_pole.length = 1.25;
  const std::string cart = robotDescription(LagrangianEngine<CartPendulum<>>(long_pole), UrdfOptions{});
  EXPECT_NE(cart.find("<origin xyz=\"0 0 1.25\" rpy=\"0 0 0\"/>"), std::string::npos) << cart;
}

}  // namespace
