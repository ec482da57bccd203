// Bad frame tables are refused by name, and the URDF's system-specific parts (a mimic joint, geometry sized by a
// parameter). What every system's frames and URDF must satisfy (frame origins at r_i(q), frames in the plane, joints
// named as the coordinates) is in test_conformance.cpp.
#include <gtest/gtest.h>

#include <random>
#include <regex>
#include <string>
#include <vector>

#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/presentation/urdf_writer.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::uniform;

namespace
{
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

// The URDF's system-specific parts (every system's joints and links: test_conformance.cpp).
TEST(Urdf, MimicJointsAndParameterSizedGeometry)
{
  // Atwood: mass 2 follows z through a mimic joint.
  const std::string atwood =
      robotDescription(*compileBuiltIn(AtwoodMachine<>()), builtInPresentation(AtwoodMachine<>()), UrdfOptions{});
  EXPECT_NE(atwood.find("<mimic joint=\"z\" multiplier=\"1\" offset=\"0\"/>"), std::string::npos) << atwood;
  // Parameters set the geometry: the bob sits l up the pole.
  CartPendulum<> long_pole;
  long_pole.length = 1.25;
  const std::string cart = robotDescription(*compileBuiltIn(long_pole), builtInPresentation(long_pole), UrdfOptions{});
  EXPECT_NE(cart.find("<origin xyz=\"0 0 1.25\" rpy=\"0 0 0\"/>"), std::string::npos) << cart;
}

}  // namespace
