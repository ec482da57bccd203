// One-sided constraints f(q) >= 0 in system files (issue 37), the model's side: `unilateral_constraints:` read and
// compiled (f, G = df/dq, (d2f/dq2)[q', q'] and the restitution against their closed forms for a particle on a
// hemisphere, to the bit or 1e-15), described by name, a state below f = 0 refused naming the constraint, and bad
// entries refused with their place.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include <gtest/gtest.h>

#include "lagrangian_sim/integrators/simulation.h"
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
  expect(unknown, "unknown key 'direction' in unilateral constraint 'surface'");
  std::string nameless = hemisphere();
  nameless.replace(nameless.find("name: surface, "), 15, "");
  expect(nameless, "unilateral constraint 1 has no name");
}

namespace
{
// A ball of 0.5 kg dropped from rest at h0 = 1 m onto the floor y >= 0 with restitution e.
std::string ball(double e)
{
  return R"(
name: ball
parameters:
  m: {value: 0.5, unit: kg, min: 0}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
particles:
  - {name: ball, mass: m, position: [x, y]}
potential: m*g*y
unilateral_constraints:
  - {name: floor, f: y, restitution: )" +
         std::to_string(e) + R"(}
initial_position: [0.0, 1.0]
initial_velocity: [0.2, 0.0]
)";
}

Simulation simulationOf(const std::string& text, const std::string& source, double tolerance = 1e-12,
                        IntegratorType type = IntegratorType::kCvodeAdams)
{
  IntegratorOptions options;
  options.type = type;
  options.rel_tol = options.abs_tol = tolerance;
  const SystemFile file = parseSystemFile(text, source);
  const Formulations models = compileSystemFormulations(file);
  const int n = models.minimal->coordinateCount();
  return Simulation(models, Formulation::kMinimal, options,
                    State{Eigen::Map<const Eigen::VectorXd>(file.initial_position.data(), n),
                          Eigen::Map<const Eigen::VectorXd>(file.initial_velocity.data(), n)});
}
}  // namespace

namespace
{
std::string shippedFile(const std::string& name)
{
  std::ifstream in(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}
}  // namespace

// The bouncing ball against its closed forms: impacts at t_1 = sqrt(2 h0 / g) and then every 2 e^k v_1 / g (1e-9 s),
// each taking (1 - e^2) of the kinetic energy it meets (the floor's normal part: all of y'; 1e-12 of the first's)
// with the impulse (1 + e) m e^k v_1 (1e-8 N s), bounce heights e^(2k) h0, and the sequence ended in contact at
// t_inf = sqrt(2 h0 / g) (1 + e) / (1 - e) (1e-9 s; Simulation::kRestTime's rule), after which the ball slides on
// the floor at rest in y; E(t) - E(0) = -impactLosses() throughout (1e-9 J). e = 0.8 at tolerances 1e-14: its 37
// bounces' late ones, of microjoules, carry the absolute energy error of the first ones' joules, which at 1e-12 puts
// the rest 1e-8 s off.
TEST(Unilateral, TheBallBouncesToRestAtTheClosedFormTimes)
{
  const double g = 9.81, h0 = 1.0, t1 = std::sqrt(2.0 * h0 / g), v1 = std::sqrt(2.0 * g * h0);
  for (double e : {0.5, 0.8})
  {
    SCOPED_TRACE(e);
    Simulation sim = simulationOf(ball(e), "ball.yaml", e == 0.5 ? 1e-12 : 1e-14);
    const auto energy = [&]
    {
      const Dynamics d = sim.dynamics();
      return d.kinetic_energy + d.potential_energy;
    };
    const double e0 = energy(), t_inf = t1 * (1.0 + e) / (1.0 - e);
    std::vector<ContactEvent> events;
    double worst_ledger = 0.0, worst_height = 0.0;
    int top = 0;
    double previous_y = 1.0, previous_rate = 0.0;
    for (int k = 1; k <= 5000; ++k)
    {
      sim.advanceTo(k * 1e-3);
      for (const ContactEvent& c : sim.takeContactEvents())
        events.push_back(c);
      worst_ledger = std::max(worst_ledger, std::abs(energy() - e0 + sim.impactLosses()));
      // A bounce's top, where y' changes sign from + to -: at most e^(2 top) h0 (the output step samples it).
      const double y = sim.state().position[1], rate = sim.state().velocity[1];
      if (previous_rate > 0.0 && rate <= 0.0)
      {
        ++top;
        const double expected = std::pow(e, 2 * top) * h0;
        worst_height = std::max(worst_height, std::max(y, previous_y) - expected);
      }
      previous_y = y;
      previous_rate = rate;
    }
    ASSERT_GE(events.size(), 10u);
    double expected_time = t1, worst_time = 0.0, worst_loss = 0.0, worst_impulse = 0.0;
    for (std::size_t i = 0; i + 1 < events.size(); ++i)
    {
      EXPECT_EQ(events[i].kind, "impact") << i;
      EXPECT_EQ(events[i].constraint, "floor");
      worst_time = std::max(worst_time, std::abs(events[i].time - expected_time));
      // The normal speed met: e^i v1; the loss (1 - e^2) m (e^i v1)^2 / 2, the impulse (1 + e) m e^i v1.
      const double speed = std::pow(e, static_cast<double>(i)) * v1;
      worst_loss = std::max(worst_loss,
                            std::abs(events[i].energy_lost - (1.0 - e * e) * 0.25 * speed * speed) / (0.25 * v1 * v1));
      worst_impulse = std::max(worst_impulse, std::abs(events[i].impulse - (1.0 + e) * 0.5 * speed));
      expected_time += 2.0 * std::pow(e, static_cast<double>(i + 1)) * v1 / g;
    }
    EXPECT_EQ(events.back().kind, "contact");
    EXPECT_LE(worst_time, 1e-9);
    EXPECT_LE(worst_loss, 1e-12);
    // The impulses (1 + e) m e^i v1, to 1e-8 N s (2.5e-9 of the first): the late bounces' speeds carry the energy's
    // absolute error, some 1e-11 J, against their own energy of microjoules.
    EXPECT_LE(worst_impulse, 1e-8);
    EXPECT_NEAR(events.back().time, t_inf, 1e-9);
    EXPECT_LE(worst_ledger, 1e-9);
    EXPECT_LE(worst_height, 1e-12);
    ASSERT_EQ(sim.contacts(), std::vector<char>{1});
    EXPECT_NEAR(sim.state().position[1], 0.0, 1e-12);
    EXPECT_NEAR(sim.state().velocity[1], 0.0, 1e-12);
    EXPECT_NEAR(sim.state().velocity[0], 0.2, 1e-12);  // frictionless: x' untouched
    std::printf(
        "e = %.1f: %zu impacts, their times within %.1e s of the closed form, the rest at %.9f s (closed "
        "form %.9f s), E - E0 + losses within %.1e J\n",
        e, events.size() - 1, worst_time, events.back().time, t_inf, worst_ledger);
  }
}

// A particle sliding off a smooth hemisphere of radius R from its top with speed v0 leaves it where the surface's
// force reaches zero: cos(theta) = (2 + v0^2 / (g R)) / 3, to 1e-9; then it flies a parabola. Under Adams and under
// BDF, whose Newton matrix then carries the contact's force.
TEST(Unilateral, TheParticleLeavesTheHemisphereWhereTheClosedFormSays)
{
  for (const IntegratorType type : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf})
  {
    SCOPED_TRACE(toString(type));
    const double g = 9.81, r = 2.0, v0 = 0.5;
    Simulation sim = simulationOf(hemisphere(), "hemisphere.yaml", 1e-12, type);
    ASSERT_EQ(sim.contacts(), std::vector<char>{1});  // on the surface at its top, pressed onto it
    std::vector<ContactEvent> events;
    double released_at = 0.0;
    Eigen::Vector2d at, speed;
    for (int k = 1; k <= 2000 && events.empty(); ++k)
    {
      sim.advanceTo(k * 1e-3);
      events = sim.takeContactEvents();
    }
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].kind, "release");
    released_at = events[0].time;
    at = events[0].state.position;
    speed = events[0].state.velocity;
    const double cosine = at[1] / at.norm(), expected = (2.0 + v0 * v0 / (g * r)) / 3.0;
    EXPECT_NEAR(cosine, expected, 1e-9);
    EXPECT_NEAR(at.norm(), r, 1e-9);
    EXPECT_EQ(sim.contacts(), std::vector<char>{0});
    // The flight: a parabola from the release state, 0.3 s on.
    sim.advanceTo(released_at + 0.3);
    EXPECT_TRUE(sim.takeContactEvents().empty());
    EXPECT_NEAR(sim.state().position[0], at[0] + speed[0] * 0.3, 1e-9);
    EXPECT_NEAR(sim.state().position[1], at[1] + speed[1] * 0.3 - 0.5 * g * 0.09, 1e-9);
    std::printf("hemisphere, %s: left at cos(theta) = %.12f (closed form %.12f) at t = %.9f s\n", toString(type),
                cosine, expected, released_at);
  }
}

// The ladder against a frictionless wall and floor, both one-sided (system_files/ladder_leaving_wall.yaml), released
// from rest at theta0 = 20 degrees: both contacts push at first; the wall's force reaches zero when the top has come
// down to 2/3 of its initial height, cos(theta) = 2/3 cos(theta0) (1e-9), and the ladder leaves the wall there, sliding
// on the floor alone, its energy conserved through the release (1e-9 of its 138 J); until then both contacts report
// their normal forces in N along their force_direction, against the closed forms (see test_rigid_bodies, 1e-8 N).
TEST(Unilateral, TheLadderLeavesTheWallAtTwoThirdsOfItsHeight)
{
  const double theta0 = 0.3490658503988659, length = 3.0;
  Simulation sim = simulationOf(shippedFile("ladder_leaving_wall.yaml"), "ladder_leaving_wall.yaml");
  ASSERT_EQ(sim.contacts(), (std::vector<char>{1, 1}));
  const auto energy = [&]
  {
    const Dynamics d = sim.dynamics();
    return d.kinetic_energy + d.potential_energy;
  };
  const double e0 = energy(), m = 10.0, g = 9.81;
  std::vector<ContactEvent> events;
  double worst_energy = 0.0, worst_force = 0.0;
  for (int k = 1; k <= 1500; ++k)
  {
    sim.advanceTo(k * 1e-3);
    for (const ContactEvent& c : sim.takeContactEvents())
      events.push_back(c);
    worst_energy = std::max(worst_energy, std::abs(energy() - e0));
    if (!events.empty())
      continue;
    // Both contacts' forces along their force_direction, in N, against the closed forms on both surfaces.
    const double th = sim.state().position[2], w2 = 3.0 * g / length * (std::cos(theta0) - std::cos(th));
    const double wall = 0.75 * m * g * std::sin(th) * (3.0 * std::cos(th) - 2.0 * std::cos(theta0));
    const double floor = m * g - m * length / 2 * (std::sin(th) * 1.5 * g * std::sin(th) / length + std::cos(th) * w2);
    Eigen::VectorXd values, forces;
    sim.contactForces(values, forces);
    worst_force = std::max({worst_force, std::abs(forces[0] - wall), std::abs(forces[1] - floor)});
  }
  ASSERT_GE(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "release");
  EXPECT_EQ(events[0].constraint, "wall");
  const Eigen::VectorXd& q = events[0].state.position;
  const double top = q[1] + 0.5 * length * std::cos(q[2]);
  EXPECT_NEAR(std::cos(q[2]), 2.0 / 3.0 * std::cos(theta0), 1e-9);
  EXPECT_NEAR(top, 2.0 / 3.0 * length * std::cos(theta0), 1e-9);
  EXPECT_EQ(sim.contacts(), (std::vector<char>{0, 1}));
  EXPECT_LE(worst_energy, 1e-9 * std::abs(e0));
  EXPECT_LE(worst_force, 1e-8);
  std::printf("ladder: the contacts' forces within %.1e N of the closed forms\n", worst_force);
  std::printf(
      "ladder: left the wall at cos(theta) = %.12f (closed form %.12f) at t = %.9f s; %zu events; "
      "|E - E0| within %.1e J\n",
      std::cos(q[2]), 2.0 / 3.0 * std::cos(theta0), events[0].time, events.size(), worst_energy);
}

// Live reconfiguration of a file with one-sided constraints: the ball's restitution changed mid-flight goes on with
// its contacts and ledger (the next impact at the new e), a restitution outside 0 to 1 refused with nothing changed,
// and a new integrator that locates no events refused.
TEST(Unilateral, ReconfiguredMidFlight)
{
  const double g = 9.81, h0 = 1.0, t1 = std::sqrt(2.0 * h0 / g), v1 = std::sqrt(2.0 * g * h0);
  Simulation sim = simulationOf(ball(0.5), "ball.yaml");
  sim.advanceTo(0.5);  // past the first impact (t1 = 0.45 s)
  ASSERT_EQ(sim.takeContactEvents().size(), 1u);
  const double losses = sim.impactLosses();
  sim.reconfigure(compileSystemFormulations(parseSystemFile(ball(0.9), "ball.yaml")), IntegratorOptions{});
  EXPECT_EQ(sim.impactLosses(), losses);
  sim.advanceTo(t1 + 2.0 * 0.5 * v1 / g + 0.01);  // past the second impact, at 0.5 v1
  const std::vector<ContactEvent> events = sim.takeContactEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].time, t1 + 2.0 * 0.5 * v1 / g, 1e-9);
  EXPECT_NEAR(events[0].impulse, (1.0 + 0.9) * 0.5 * 0.5 * v1, 1e-9);  // met at 0.5 v1 with e = 0.9
  const State before = sim.state();
  EXPECT_THROW(sim.reconfigure(compileSystemFormulations(parseSystemFile(ball(0.9), "ball.yaml")),
                               []
                               {
                                 IntegratorOptions o;
                                 o.type = IntegratorType::kRk4;
                                 return o;
                               }()),
               std::invalid_argument);
  EXPECT_EQ(sim.state().position, before.position);
  EXPECT_EQ(sim.state().velocity, before.velocity);
}

// Atwood's machine with a rope that only pulls (system_files/atwood_slack_rope.yaml): mass 1 thrown up at v from rest
// on the taut rope leaves it slack, f = l - z1 - z2 = v t - g t^2, and both masses fall freely until it snaps taut at
// t* = v / g, mass 1 then at rest and mass 2 at v. With e = 0 the snap is plastic: the impulse mu v (mu = m1 m2 /
// (m1 + m2)) leaves z1' = -z2' = -v m2 / (m1 + m2), takes mu v^2 / 2, and the machine runs on as Atwood's, its
// acceleration (m1 - m2) g / (m1 + m2), the rope in contact. With e = 1 the rope throws them apart again at each snap,
// every v / g, taking no energy. Times to 1e-9 s, velocities and positions to 1e-9, energies to 1e-9 J.
TEST(Unilateral, AtwoodsRopeGoesSlackAndSnapsTaut)
{
  const double m1 = 1.05, m2 = 1.0, g = 9.81, v = 2.0, mu = m1 * m2 / (m1 + m2), snap = v / g;
  const std::string text = shippedFile("atwood_slack_rope.yaml");
  ASSERT_NE(text.find("restitution: {value: 0.0,"), std::string::npos);
  {
    SCOPED_TRACE("e = 0");
    Simulation sim = simulationOf(text, "atwood_slack_rope.yaml");
    EXPECT_EQ(sim.contacts(), std::vector<char>{0});  // on f = 0 but moving off it: slack at once
    const Dynamics start = sim.dynamics();
    sim.advanceTo(snap + 0.5);
    const std::vector<ContactEvent> events = sim.takeContactEvents();
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].kind, "contact");
    EXPECT_NEAR(events[0].time, snap, 1e-9);
    EXPECT_NEAR(events[0].impulse, mu * v, 1e-9);
    EXPECT_NEAR(events[0].energy_lost, 0.5 * mu * v * v, 1e-9);
    EXPECT_NEAR(events[0].state.velocity[0], -v * m2 / (m1 + m2), 1e-9);
    EXPECT_NEAR(events[0].state.velocity[1], v * m2 / (m1 + m2), 1e-9);
    EXPECT_EQ(sim.contacts(), std::vector<char>{1});
    const double a = (m1 - m2) * g / (m1 + m2), tau = 0.5 - (events[0].time - snap);
    const double z1 = 1.5 - v * v / (2.0 * g) - v * m2 / (m1 + m2) * tau + 0.5 * a * tau * tau;
    EXPECT_NEAR(sim.state().position[0], z1, 1e-9);
    EXPECT_NEAR(sim.state().position[0] + sim.state().position[1], 3.0, 1e-9);
    const Dynamics end = sim.dynamics();
    EXPECT_NEAR(end.kinetic_energy + end.potential_energy - start.kinetic_energy - start.potential_energy,
                -sim.impactLosses(), 1e-9);
  }
  {
    SCOPED_TRACE("e = 1");
    std::string elastic = text;
    elastic.replace(elastic.find("restitution: {value: 0.0,"), 25, "restitution: {value: 1.0,");
    Simulation sim = simulationOf(elastic, "atwood_slack_rope.yaml");
    const Dynamics start = sim.dynamics();
    sim.advanceTo(3.5 * snap);
    const std::vector<ContactEvent> events = sim.takeContactEvents();
    ASSERT_EQ(events.size(), 3u);
    for (std::size_t k = 0; k < events.size(); ++k)
    {
      EXPECT_EQ(events[k].kind, "impact");
      EXPECT_NEAR(events[k].time, (k + 1) * snap, 1e-9);
      EXPECT_NEAR(events[k].impulse, 2.0 * mu * v, 1e-9);
      EXPECT_NEAR(events[k].energy_lost, 0.0, 1e-9);
    }
    EXPECT_NEAR(events[0].state.velocity[0], -2.0 * v * m2 / (m1 + m2), 1e-9);
    EXPECT_NEAR(events[0].state.velocity[1], v * (m2 - m1) / (m1 + m2), 1e-9);
    const Dynamics end = sim.dynamics();
    EXPECT_NEAR(end.kinetic_energy + end.potential_energy, start.kinetic_energy + start.potential_energy, 1e-9);
  }
}

// A coordinate's domain as stops (`stops: e` on the coordinate): Atwood's machine of system_files/atwood_machine.yaml,
// its z in [0, 3] m, released from rest at z = 1.5 m; the heavier mass 1 runs down at a = (m1 - m2) g / (m1 + m2) and
// reaches the end z = 3 m at t = sqrt(2 * 1.5 / a) (1e-9 s), at v = a t: with e = 0 it stops dead there, the impact
// taking (m1 + m2) v^2 / 2 (1e-9 J), and rests against the stop, which pushes; with e = 0.5 it comes back at v / 2.
// Without stops the same run leaves the domain, an integration error naming it.
TEST(Unilateral, ADomainsEndsAsStops)
{
  const double m1 = 1.05, m2 = 1.0, g = 9.81, a = (m1 - m2) * g / (m1 + m2), t_end = std::sqrt(2.0 * 1.5 / a);
  const double v = a * t_end;
  const std::string shipped = shippedFile("atwood_machine.yaml");
  const std::string domain = "domain: [0, 3.0]}";
  ASSERT_NE(shipped.find(domain), std::string::npos);
  for (const double e : {0.0, 0.5})
  {
    SCOPED_TRACE(e);
    std::string text = shipped;
    text.replace(text.find(domain), domain.size(), "domain: [0, 3.0], stops: " + std::to_string(e) + "}");
    Simulation sim = simulationOf(text, "atwood_machine.yaml");
    const SystemDescription& d = sim.model().description();
    ASSERT_EQ(d.unilateral_constraints.size(), 2u);
    EXPECT_EQ(d.unilateral_constraints[0].name, "z_lower");
    EXPECT_EQ(d.unilateral_constraints[1].name, "z_upper");
    sim.advanceTo(t_end + 0.01);
    const std::vector<ContactEvent> events = sim.takeContactEvents();
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].constraint, "z_upper");
    EXPECT_EQ(events[0].kind, e == 0.0 ? "contact" : "impact");
    EXPECT_NEAR(events[0].time, t_end, 1e-9);
    EXPECT_NEAR(events[0].state.velocity[0], -e * v, 1e-9);
    EXPECT_NEAR(events[0].energy_lost, 0.5 * (m1 + m2) * v * v * (1.0 - e * e), 1e-9);
    if (e == 0.0)
    {
      sim.advanceTo(5.0);
      EXPECT_EQ(sim.contacts(), (std::vector<char>{0, 1}));
      EXPECT_NEAR(sim.state().position[0], 3.0, 1e-10);
    }
  }
  Simulation unstopped = simulationOf(shipped, "atwood_machine.yaml");
  EXPECT_THROW(unstopped.advanceTo(t_end + 0.01), IntegrationError);
  std::string bad = shipped;
  bad.replace(bad.find("{name: z, unit: m, domain: [0, 3.0]}"), 36, "{name: z, unit: m, stops: 0}");
  try
  {
    simulationOf(bad, "atwood_machine.yaml");
    ADD_FAILURE() << "stops without a domain accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("stops needs a domain"), std::string::npos) << error.what();
  }
}

// Impacts beside a kept constraint, under IDA: a bead of 0.5 kg kept on a frictionless incline y = -x tan(alpha)
// (alpha = 30 degrees, the DAE's constraint) slides from rest at the origin onto a one-sided stop x <= d = 1 m with
// restitution e = 0.5. Along the incline it runs s = d / cos(alpha) at g sin(alpha), meeting the stop at t_1 =
// sqrt(2 s / (g sin(alpha))) at v_1 = g sin(alpha) t_1; each impact reverses its speed along the incline to e times
// it (the impulse with the incline kept), taking (1 - e^2) of its kinetic energy, the flights 2 e^k v_1 / (g
// sin(alpha)) apart, and the sequence ends at rest on the stop at t_inf = t_1 (1 + e) / (1 - e). Times to 1e-9 s, the
// incline held to 1e-9 m, E - E0 + losses to 1e-9 J, at IDA's tolerances 1e-14, as the ball's e = 0.8 needs (at 1e-12
// the late bounces, of millimetres, are 1e-9 to 4e-9 s off).
TEST(Unilateral, ImpactsBesideAKeptConstraintUnderIda)
{
  const double m = 0.5, g = 9.81, alpha = M_PI / 6.0, d = 1.0, e = 0.5;
  const std::string text = R"(
name: bead_on_incline
parameters:
  m: {value: 0.5, unit: kg, min: 0}
  g: {value: 9.81, unit: m/s^2}
  alpha: {value: 0.5235987755982988, unit: rad}
  d: {value: 1.0, unit: m}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
particles:
  - {name: bead, mass: m, position: [x, y]}
potential: m*g*y
constraints:
  - {name: incline, f: y + x*tan(alpha)}
unilateral_constraints:
  - {name: stop, f: d - x, restitution: 0.5}
initial_position: [0.0, 0.0]
initial_velocity: [0.0, 0.0]
)";
  Simulation sim = simulationOf(text, "bead_on_incline.yaml", 1e-14, IntegratorType::kIda);
  const double a = g * std::sin(alpha), t1 = std::sqrt(2.0 * d / std::cos(alpha) / a), v1 = a * t1;
  const double t_inf = t1 * (1.0 + e) / (1.0 - e);
  const auto energy = [&]
  {
    const Dynamics dyn = sim.dynamics();
    return dyn.kinetic_energy + dyn.potential_energy;
  };
  const double e0 = energy();
  std::vector<ContactEvent> events;
  double worst_ledger = 0.0, worst_incline = 0.0;
  for (int k = 1; k <= 2500; ++k)
  {
    sim.advanceTo(k * 1e-3);
    for (const ContactEvent& c : sim.takeContactEvents())
      events.push_back(c);
    worst_ledger = std::max(worst_ledger, std::abs(energy() - e0 + sim.impactLosses()));
    const State s = sim.state();
    worst_incline = std::max(worst_incline, std::abs(s.position[1] + s.position[0] * std::tan(alpha)));
  }
  ASSERT_GE(events.size(), 3u);
  double t = t1, v = v1, worst_time = 0.0;
  for (std::size_t k = 0; k + 1 < events.size(); ++k)
  {
    SCOPED_TRACE(k);
    EXPECT_EQ(events[k].kind, "impact");
    EXPECT_NEAR(events[k].time, t, 1e-9);
    worst_time = std::max(worst_time, std::abs(events[k].time - t));
    EXPECT_NEAR(events[k].energy_lost, (1.0 - e * e) * 0.5 * m * v * v, 1e-9);
    const Eigen::Vector2d after = events[k].state.velocity;
    EXPECT_NEAR(after.norm(), e * v, 1e-9);  // back up the incline at e times its speed
    EXPECT_NEAR(after[0], -e * v * std::cos(alpha), 1e-9);
    t += 2.0 * e * v / a;
    v *= e;
  }
  EXPECT_EQ(events.back().kind, "contact");
  EXPECT_NEAR(events.back().time, t_inf, 1e-9);
  EXPECT_EQ(sim.contacts(), std::vector<char>{1});
  EXPECT_NEAR(sim.state().position[0], d, 1e-9);
  EXPECT_LE(worst_incline, 1e-9);
  EXPECT_LE(worst_ledger, 1e-9);
  std::printf(
      "bead on the incline under IDA: %zu events, the impacts within %.1e s of the closed form, the rest at "
      "%.9f s (closed form %.9f s); the incline held to %.1e m, E - E0 + losses within %.1e J\n",
      events.size(), worst_time, events.back().time, t_inf, worst_incline, worst_ledger);
}
