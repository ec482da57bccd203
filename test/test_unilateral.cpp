// One-sided constraints f(q) >= 0 in system files (issue 37), the model's side: `unilateral_constraints:` read and
// compiled (f, G = df/dq, (d2f/dq2)[q', q'] and the restitution against their closed forms for a particle on a
// hemisphere, to the bit or 1e-15), described by name, a state below f = 0 refused naming the constraint, and bad
// entries refused with their place.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"

using namespace lagrangian_sim;

namespace
{
std::string hemisphere(const std::string& restitution = "e")
{
  return R"(
name: hemisphere
parameters:
  m: {value: 1.0, unit: kg, min: 0}
  g: {value: 9.81, unit: m/s^2}
  R: {value: 2.0, unit: m, min: 0}
  e: {value: 0.5, min: 0}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
particles:
  - {name: bead, mass: m, position: [x, y]}
potential: m*g*y
unilateral_constraints:
  - {name: surface, f: (x^2 + y^2 - R^2)/(2*R), restitution: )" +
         restitution + R"(, description: the smooth hemisphere of radius R}
initial_position: [0.0, 2.0]
initial_velocity: [0.5, 0.0]
)";
}
}  // namespace

TEST(Unilateral, CompiledAgainstTheClosedForms)
{
  const auto model = compileSystemModel(parseSystemFile(hemisphere(), "hemisphere.yaml"));
  ASSERT_EQ(model->unilateralConstraintCount(), 1);
  EXPECT_EQ(model->constraintCount(), 0);  // not a kept (two-sided) constraint
  const ConstraintInfo& info = model->description().unilateral_constraints[0];
  EXPECT_EQ(info.name, "surface");
  EXPECT_EQ(info.description, "the smooth hemisphere of radius R");
  const auto workspace = model->makeWorkspace();
  const double q[2] = {0.6, 1.9}, qd[2] = {-0.3, 0.8}, r = 2.0;
  double f = 0.0, jacobian[2] = {0.0, 0.0}, product = 0.0, restitution = 0.0;
  model->unilateralConstraints(*workspace, q, qd, &f, jacobian, &product, &restitution);
  EXPECT_NEAR(f, (q[0] * q[0] + q[1] * q[1] - r * r) / (2 * r), 1e-15);
  EXPECT_NEAR(jacobian[0], q[0] / r, 1e-15);
  EXPECT_NEAR(jacobian[1], q[1] / r, 1e-15);
  EXPECT_NEAR(product, (qd[0] * qd[0] + qd[1] * qd[1]) / r, 1e-15);
  EXPECT_EQ(restitution, 0.5);
  // Without velocities the product is 0; null pointers are skipped.
  model->unilateralConstraints(*workspace, q, nullptr, nullptr, nullptr, &product, nullptr);
  EXPECT_EQ(product, 0.0);
}

TEST(Unilateral, AStateBelowTheSurfaceIsRefusedByName)
{
  const auto model = compileSystemModel(parseSystemFile(hemisphere(), "hemisphere.yaml"));
  const double on[2] = {0.0, 2.0}, outside[2] = {1.5, 1.5}, inside[2] = {0.5, 1.0}, rest[2] = {0.0, 0.0};
  EXPECT_EQ(model->stateViolation(on, rest, 0.0), "");
  EXPECT_EQ(model->stateViolation(outside, rest, 0.0), "");
  const std::string why = model->stateViolation(inside, rest, 0.0);
  EXPECT_NE(why.find("the position breaks the one-sided constraint 'surface': f = -0.6875 < 0"), std::string::npos)
      << why;
}

TEST(Unilateral, BadEntriesAreRefusedWithTheirPlace)
{
  const auto refusal = [](const std::string& text) -> std::string
  {
    try
    {
      compileSystemModel(parseSystemFile(text, "bad.yaml"));
    }
    catch (const std::invalid_argument& e)
    {
      return e.what();
    }
    return "(accepted)";
  };
  const auto expect = [&](const std::string& text, const std::string& says)
  {
    const std::string why = refusal(text);
    EXPECT_NE(why.find(says), std::string::npos) << why << "\n  expected: " << says;
  };
  expect(hemisphere("1.5"), "one-sided constraint 'surface': the restitution 1.5 is not a number from 0 to 1");
  expect(hemisphere("2*e + 0.5"), "the restitution 1/2+2*e is 1.5 at the parameters' values, not a number from 0 to 1");
  expect(hemisphere("x"), "unilateral constraint 'surface': restitution");
  std::string unknown = hemisphere();
  unknown.replace(unknown.find("description: the smooth"), 11, "direction: ");
  expect(unknown, "unilateral constraint 1");
  std::string nameless = hemisphere();
  nameless.replace(nameless.find("name: surface, "), 15, "");
  expect(nameless, "unilateral constraint 1 has no name");
}
