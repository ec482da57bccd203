// The cart pendulum's tf frames and rviz shapes, sized from its parameters (its physics is in cart_pendulum.h).
#pragma once

#include <vector>

#include "lagrangian_sim/built_in_systems/cart_pendulum.h"

namespace lagrangian_sim
{
template <>
struct SystemGeometry<CartPendulum<double>>
{
  /// The drawn rail, m: the motion is not limited to it (x is free), but the URDF gives x its ends as limits.
  static constexpr double kRailLength = 40.0;

  /// cart slides along world x; pole turns about world +y by theta at the cart (theta from the upward vertical toward
  /// +x is right-handed about +y: it carries e_z to sin(theta) e_x + cos(theta) e_z); bob sits l up the pole.
  static std::vector<FrameInfo> frames(const CartPendulum<double>& s)
  {
    const double h = kRailLength / 2;
    return {{"cart", "", 0, FrameInfo::kPrismatic, 0, {{0, 0, 0}}, {{1, 0, 0}}, {{-h, h}}},
            {"pole", "cart", -1, FrameInfo::kRevolute, 1, {{0, 0, 0}}, {{0, 1, 0}}},
            {"bob", "pole", 1, FrameInfo::kFixed, -1, {{0, 0, s.length}}, {{0, 0, 0}}}};
  }

  /// Rail, cart (proportional to l), rod, bob (a sphere of the bob's mass at `density`, kg/m^3).
  static std::vector<VisualInfo> visuals(const CartPendulum<double>& s, double density)
  {
    const double l = s.length;
    return {
        {"rail", VisualInfo::kBox, "", "", {kRailLength, 0.02 * l, 0.02 * l}, {0.5f, 0.5f, 0.5f, 1.0f}, false},
        {"cart", VisualInfo::kBox, "cart", "", {0.6 * l, 0.3 * l, 0.25 * l}, {0.2f, 0.4f, 0.9f, 1.0f}, false},
        {"rod", VisualInfo::kLink, "pole", "bob", {0.02 * l, 0.0, 0.0}, {0.8f, 0.8f, 0.8f, 1.0f}, false},
        {"bob",
         VisualInfo::kSphere,
         "bob",
         "",
         {sphereDiameter(s.bob_mass, density), 0.0, 0.0},
         {0.9f, 0.2f, 0.2f, 1.0f},
         true},
    };
  }
};

}  // namespace lagrangian_sim
