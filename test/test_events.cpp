// Events located by the integrators' root finding (Simulation::setEvents; CVODE's and IDA's root functions, issue 37's
// ground for one-sided constraints): a particle thrown up in uniform gravity reaches a height at the closed-form
// times, to 1e-10 s, rising and falling, under Adams, BDF and IDA (on the minimal and on the constrained
// formulation of a bead on a straight wire); the first of two events ends the advance; an advance goes on from an
// event to the next; and RK4 and the variational integrator, which locate none, refuse events with the reason.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"

using namespace lagrangian_sim;

namespace
{
constexpr double kG = 9.81, kY0 = 1.0, kV0 = 4.0;

// A particle of 2 kg in the vertical plane, y up, thrown up at kV0 from height kY0, x moving at 1 m/s; or, with
// `wire`, a bead on a wire along y, x = 0 kept as a constraint (its multiplier in IDA's state).
std::string throwFile(bool wire)
{
  return std::string(R"(
name: thrown
parameters:
  m: {value: 2.0, unit: kg, min: 0}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
particles:
  - {name: ball, mass: m, position: [x, y]}
potential: m*g*y
initial_position: [0.0, 1.0]
)") + (wire ? "initial_velocity: [0.0, 4.0]\nconstraints:\n  - {name: wire, f: x}\n"
            : "initial_velocity: [1.0, 4.0]\n");
}

// y(t) = y0 + v0 t - g t^2 / 2 reaches h at t = (v0 -+ sqrt(v0^2 - 2 g (h - y0))) / g, rising then falling.
double crossing(double h, bool rising)
{
  const double root = std::sqrt(kV0 * kV0 - 2.0 * kG * (h - kY0));
  return (kV0 + (rising ? -root : root)) / kG;
}

// g_0 = y - h (the coordinates' second entry), and g_1 = y - h2 when two heights are given.
EventFunctions heights(std::vector<double> h)
{
  EventFunctions e;
  e.count = static_cast<int>(h.size());
  e.evaluate = [h](double, const double* q, const double*, double* g)
  {
    for (std::size_t k = 0; k < h.size(); ++k)
      g[k] = q[1] - h[k];
  };
  return e;
}

Simulation throwSimulation(IntegratorType type)
{
  IntegratorOptions options;
  options.type = type;
  const SystemFile file = parseSystemFile(throwFile(false), "thrown.yaml");
  const Formulations models = compileSystemFormulations(file);
  const State start{Eigen::Vector2d(file.initial_position[0], file.initial_position[1]),
                    Eigen::Vector2d(file.initial_velocity[0], file.initial_velocity[1])};
  return Simulation(models, Formulation::kMinimal, options, start);
}
}  // namespace

// The ball passes y = 1.5 m rising and falling, at the closed-form times to 1e-10 s, each event reported with its
// direction; between the two the advance goes on from the first; after the second it reaches its requested time.
TEST(Events, LocatedAtTheClosedFormTimes)
{
  for (IntegratorType type : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kIda})
  {
    SCOPED_TRACE(toString(type));
    Simulation sim = throwSimulation(type);
    sim.setEvents(heights({1.5}));
    const double up = sim.advanceTo(2.0);
    EXPECT_NEAR(up, crossing(1.5, true), 1e-10);
    EXPECT_EQ(sim.time(), up);
    EXPECT_EQ(sim.eventsFound(), std::vector<int>{1});
    EXPECT_NEAR(sim.state().position[1], 1.5, 1e-9);
    const double down = sim.advanceTo(2.0);
    EXPECT_NEAR(down, crossing(1.5, false), 1e-10);
    EXPECT_EQ(sim.eventsFound(), std::vector<int>{-1});
    // The state at the event is the motion's: y' = v0 - g t there.
    EXPECT_NEAR(sim.state().velocity[1], kV0 - kG * down, 1e-9);
    std::printf("%s: the crossings located within %.1e and %.1e s of the closed form\n", toString(type),
                std::abs(up - crossing(1.5, true)), std::abs(down - crossing(1.5, false)));
    EXPECT_EQ(sim.advanceTo(2.0), 2.0);
    EXPECT_EQ(sim.eventsFound(), std::vector<int>{0});
    EXPECT_NEAR(sim.state().position[1], kY0 + kV0 * 2.0 - 0.5 * kG * 4.0, 1e-9);
  }
}

// Of two heights, the lower is reached first, and only it is reported; then the higher.
TEST(Events, TheFirstOfSeveralEndsTheAdvance)
{
  Simulation sim = throwSimulation(IntegratorType::kCvodeAdams);
  sim.setEvents(heights({1.8, 1.2}));
  EXPECT_NEAR(sim.advanceTo(1.0), crossing(1.2, true), 1e-10);
  EXPECT_EQ(sim.eventsFound(), (std::vector<int>{0, 1}));
  EXPECT_NEAR(sim.advanceTo(1.0), crossing(1.8, true), 1e-10);
  EXPECT_EQ(sim.eventsFound(), (std::vector<int>{1, 0}));
}

// Events on a formulation that keeps a constraint, under IDA (the DAE form, its multipliers in the state): the bead
// on its wire reaches the height at the same times.
TEST(Events, OnTheConstrainedEquations)
{
  IntegratorOptions options;
  options.type = IntegratorType::kIda;
  const Formulations models = compileSystemFormulations(parseSystemFile(throwFile(true), "bead.yaml"));
  Simulation sim(models, Formulation::kMinimal, options, State{Eigen::Vector2d(0.0, kY0), Eigen::Vector2d(0.0, kV0)});
  ASSERT_EQ(sim.integratedModel().constraintCount(), 1);
  sim.setEvents(heights({1.5}));
  EXPECT_NEAR(sim.advanceTo(2.0), crossing(1.5, true), 1e-10);
  EXPECT_NEAR(sim.advanceTo(2.0), crossing(1.5, false), 1e-10);
  EXPECT_NEAR(sim.state().position[0], 0.0, 1e-12);
}

// Events set mid-way restart the integrator at the held state, with the work and action going on; cleared (count 0)
// the advance goes to its time again.
TEST(Events, SetMidwayAndCleared)
{
  Simulation with = throwSimulation(IntegratorType::kCvodeAdams),
             without = throwSimulation(IntegratorType::kCvodeAdams);
  with.advanceTo(0.05);
  without.advanceTo(0.05);
  with.setEvents(heights({1.5}));
  EXPECT_NEAR(with.advanceTo(2.0), crossing(1.5, true), 1e-10);
  with.setEvents(EventFunctions{});
  EXPECT_EQ(with.advanceTo(1.0), 1.0);
  without.advanceTo(1.0);
  EXPECT_NEAR(with.state().position[1], without.state().position[1], 1e-9);
  EXPECT_NEAR(with.action(), without.action(), 1e-9);
}

TEST(Events, RefusedWhereNoneCanBeLocated)
{
  for (IntegratorType type : {IntegratorType::kRk4, IntegratorType::kVariational})
  {
    Simulation sim = throwSimulation(type);
    try
    {
      sim.setEvents(heights({1.5}));
      ADD_FAILURE() << toString(type) << " took events";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(std::string("integrator '") + toString(type) + "' locates no events"),
                std::string::npos)
          << e.what();
    }
    // Nothing changed: it goes on as before.
    EXPECT_EQ(sim.advanceTo(0.1), 0.1);
    EXPECT_TRUE(sim.eventsFound().empty());
  }
}
