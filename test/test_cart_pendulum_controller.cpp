// The cart pendulum's controller in closed loop with the engine offline (a sample and a zero-order-held force every
// 10 ms, as over the topics at the node's 100 Hz): the plant read back from the linearisation, balancing from
// 0.2 rad, a push rejected, swing-up from hanging within the force limit, and balance mode idle outside its region.
#include <cmath>

#include <gtest/gtest.h>

#include "lagrangian_sim/control/cart_pendulum_controller.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::shared_ptr<const Model> cart()
{
  DefaultParameters defaults;
  return makeModel("cart_pendulum", defaults);
}

CartPendulumController controller(const Model& m, CartPendulumControllerSettings s)
{
  const Linearization lin = linearize(m, 0.0, makeState({0.0, 0.0}, {0.0, 0.0}), m.zeroInput());
  return CartPendulumController(s, lin.a, lin.b.col(0));
}

struct LoopRun
{
  double settled_at = -1.0;  ///< first time from which |theta| < tolerance held to the end
  double max_force = 0.0, max_cart = 0.0, final_angle = 0.0;
};

// Closed loop for `duration` s; push: a generalised force on theta of `push` N m during [5, 5.1) s.
LoopRun closedLoop(const Model& m, CartPendulumController& c, const State& initial, double duration, double tolerance,
                   double push = 0.0)
{
  Simulation sim(std::shared_ptr<const Model>(&m, [](const Model*) {}), IntegratorOptions{}, initial);
  LoopRun r;
  const double dt = 0.01;
  for (int k = 0; k * dt < duration; ++k)
  {
    const State s = sim.state();
    const Eigen::Vector4d x(s.position[0], s.position[1], s.velocity[0], s.velocity[1]);
    const double theta = std::atan2(std::sin(x[1]), std::cos(x[1]));
    if (std::abs(theta) < tolerance)
    {
      if (r.settled_at < 0.0)
        r.settled_at = k * dt;
    }
    else
      r.settled_at = -1.0;
    r.max_cart = std::max(r.max_cart, std::abs(x[0]));
    const auto command = c.update(x);
    r.max_force = std::max(r.max_force, std::abs(command.force));
    const double t = k * dt;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
    if (push != 0.0 && t >= 5.0 && t < 5.1)
      q[1] = push;
    sim.setInput(Input{Eigen::VectorXd::Constant(1, command.force), q});
    sim.advanceTo((k + 1) * dt);
    r.final_angle = theta;
  }
  return r;
}

TEST(CartPendulumController, ReadsThePlantFromTheLinearization)
{
  const auto m = cart();
  const CartPendulumController c = controller(*m, {});
  EXPECT_NEAR(c.plant().cart_mass, 1.0, 1e-12);
  EXPECT_NEAR(c.plant().bob_mass, 0.1, 1e-12);
  EXPECT_NEAR(c.plant().length, 0.5, 1e-12);
  EXPECT_NEAR(c.plant().gravity, 9.81, 1e-12);
}

// From 0.2 rad: |theta| < 0.01 rad within 5 s and held for 10 s more, the cart within 1 m; a push of 0.2 N m on
// theta for 0.1 s at 5 s is rejected.
TEST(CartPendulumController, BalancesAndRejectsAPush)
{
  const auto m = cart();
  CartPendulumController c = controller(*m, {});
  const LoopRun calm = closedLoop(*m, c, makeState({0.0, 0.2}, {0.0, 0.0}), 15.0, 0.01);
  EXPECT_GE(calm.settled_at, 0.0);
  EXPECT_LE(calm.settled_at, 5.0);
  EXPECT_LE(calm.max_cart, 1.0);
  EXPECT_LE(calm.max_force, 5.0 + 1e-12);
  c.restart();
  const LoopRun pushed = closedLoop(*m, c, makeState({0.0, 0.2}, {0.0, 0.0}), 15.0, 0.01, 0.2);
  EXPECT_GE(pushed.settled_at, 5.1);
  EXPECT_LE(pushed.settled_at, 10.0);
  RecordProperty("settled_at", std::to_string(calm.settled_at));
  RecordProperty("settled_after_push_at", std::to_string(pushed.settled_at));
  RecordProperty("max_cart", std::to_string(calm.max_cart));
}

// From hanging 0.05 rad off: upright (|theta| < 0.05 rad, held to the end) within 20 s, |F| <= 5 N throughout.
TEST(CartPendulumController, SwingsUpFromHangingWithinTheForceLimit)
{
  const auto m = cart();
  CartPendulumControllerSettings s;
  s.mode = ControlMode::kSwingUp;
  CartPendulumController c = controller(*m, s);
  const LoopRun r = closedLoop(*m, c, makeState({0.0, M_PI - 0.05}, {0.0, 0.0}), 30.0, 0.05);
  EXPECT_GE(r.settled_at, 0.0);
  EXPECT_LE(r.settled_at, 20.0);
  EXPECT_LE(r.max_force, 5.0 + 1e-12);
  RecordProperty("upright_at", std::to_string(r.settled_at));
  RecordProperty("max_cart", std::to_string(r.max_cart));
}

TEST(CartPendulumController, BalanceModeIsIdleOutsideItsRegion)
{
  const auto m = cart();
  CartPendulumController c = controller(*m, {});
  const auto command = c.update(Eigen::Vector4d(0.0, 1.0, 0.0, 0.0));
  EXPECT_EQ(command.action, ControlAction::kIdle);
  EXPECT_EQ(command.force, 0.0);
  EXPECT_THROW(controller(*m,
                          []
                          {
                            CartPendulumControllerSettings s;
                            s.r_weight = 0.0;
                            return s;
                          }()),
               std::invalid_argument);
  EXPECT_THROW(CartPendulumController({}, Eigen::MatrixXd::Zero(2, 2), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

}  // namespace
