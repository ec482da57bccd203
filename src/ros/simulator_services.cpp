#include "lagrangian_sim/ros/simulator_services.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "lagrangian_sim/analyses/equilibrium.h"
#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/ros/sample_messages.h"

namespace lagrangian_sim
{
SimulatorServices::SimulatorServices(ros::NodeHandle& nh, Simulation& sim, StateGuard& guard, RunControl& run,
                                     const NodeSettings& settings, std::function<ros::Time()> stamp,
                                     std::function<void()> on_reset)
    : sim_(sim), guard_(guard), run_(run), settings_(settings), stamp_(std::move(stamp)), on_reset_(std::move(on_reset))
{
  servers_.push_back(nh.advertiseService("get_energy", &SimulatorServices::onGetEnergy, this));
  servers_.push_back(nh.advertiseService("get_equations", &SimulatorServices::onGetEquations, this));
  servers_.push_back(nh.advertiseService("reset", &SimulatorServices::onReset, this));
  servers_.push_back(nh.advertiseService("set_state", &SimulatorServices::onSetState, this));
  servers_.push_back(nh.advertiseService("pause", &SimulatorServices::onPause, this));
  servers_.push_back(nh.advertiseService("find_equilibrium", &SimulatorServices::onFindEquilibrium, this));
  servers_.push_back(nh.advertiseService("linearize", &SimulatorServices::onLinearize, this));
}

bool SimulatorServices::onGetEnergy(GetEnergy::Request& /*req*/, GetEnergy::Response& res)
{
  auto lock = guard_.forCallback();
  res.energy = energyMessage(sim_, sim_.dynamics(), settings_.frame_id, stamp_());
  return true;
}

bool SimulatorServices::onGetEquations(GetEquations::Request& /*req*/, GetEquations::Response& res)
{
  // In the constrained formulation every vector is in its Cartesian coordinates, with the multipliers; a system file
  // that keeps constraints in its own coordinates has them in its one model, so the same holds for it.
  const bool constrained = sim_.formulation() == Formulation::kConstrained || sim_.integratedModel().keepsConstraints();
  const SystemDescription& d = constrained ? sim_.integratedModel().description() : sim_.model().description();
  Dynamics dyn;
  ConstrainedAcceleration kkt;
  {
    auto lock = guard_.forCallback();
    if (constrained)
    {
      dyn = sim_.integratedModel().dynamics(sim_.integratedState(), sim_.time(), sim_.input());
      kkt = sim_.constraintForces();
      dyn.acceleration = kkt.acceleration;
    }
    else
      dyn = sim_.dynamics();
  }
  res.system = d.name;
  res.formulation = toString(sim_.formulation());
  for (const auto& c : d.constraints)
    res.constraint_names.emplace_back(c.name);
  for (const auto& c : d.velocity_constraints)
    res.velocity_constraint_names.emplace_back(c.name);
  res.multipliers = toStd(kkt.multipliers);
  for (const auto& c : d.coordinates)
    res.coordinates.emplace_back(c.name);
  res.degrees_of_freedom = d.coordinateCount();
  res.particles = static_cast<int>(d.particles.size());
  res.bodies = static_cast<int>(d.bodies.size());
  res.holonomic_constraints = d.eliminated_constraints + static_cast<int>(d.constraints.size());
  res.nonholonomic_constraints = static_cast<int>(d.velocity_constraints.size());
  for (Eigen::Index i = 0; i < dyn.mass_matrix.rows(); ++i)
    for (Eigen::Index j = 0; j < dyn.mass_matrix.cols(); ++j)
      res.mass_matrix.push_back(dyn.mass_matrix(i, j));
  res.bias = toStd(dyn.bias);
  res.generalized_force = toStd(dyn.generalized_force);
  res.acceleration = toStd(dyn.acceleration);
  const EquationText& eq = settings_.equations.get();
  res.lagrangian = eq.lagrangian;
  res.lagrangian_latex = eq.lagrangian_latex;
  res.kinetic_energy = eq.kinetic_energy;
  res.potential_energy = eq.potential_energy;
  res.generalized_forces = eq.generalized_forces;
  res.equations = eq.equations;
  res.equations_latex = eq.equations_latex;
  res.constraints = eq.constraints;
  res.constraints_latex = eq.constraints_latex;
  res.velocity_constraints = eq.velocity_constraints;
  res.velocity_constraints_latex = eq.velocity_constraints_latex;
  // The notes' M: the velocities' freedom, each kept constraint of either kind taking one.
  res.degrees_of_freedom = eq.degrees_of_freedom - static_cast<int>(eq.constraint_names.size()) -
                           static_cast<int>(eq.velocity_constraint_names.size());
  return true;
}

bool SimulatorServices::onFindEquilibrium(FindEquilibrium::Request& req, FindEquilibrium::Response& res)
{
  const Model& model = sim_.model();
  const int n = model.coordinateCount(), inputs = model.inputCount();
  Eigen::VectorXd guess;
  {
    auto lock = guard_.forCallback();
    guess = sim_.state().position;
  }
  const auto refuse = [&](const std::string& why)
  {
    res.success = false;
    res.message = std::string(name()) + ": find_equilibrium: " + why;
    return true;
  };
  if (!req.position.empty())
  {
    if (static_cast<int>(req.position.size()) != n)
      return refuse("position has " + std::to_string(req.position.size()) + " entries, expected " + std::to_string(n) +
                    " (minimal coordinates, as in joint_states)");
    guess = Eigen::Map<const Eigen::VectorXd>(req.position.data(), n);
  }
  Input input = model.zeroInput();
  if (!req.input.empty())
  {
    if (static_cast<int>(req.input.size()) != inputs)
      return refuse("input has " + std::to_string(req.input.size()) + " entries, expected " + std::to_string(inputs) +
                    " (as on the force topic)");
    input.applied = Eigen::Map<const Eigen::VectorXd>(req.input.data(), inputs);
  }
  // Newton has an iteration cap and judges every state it visits: no lock is needed, the model is stateless.
  Equilibrium e;
  try
  {
    model.checkInput(input);
    e = findEquilibrium(model, guess, input);
  }
  catch (const std::exception& ex)
  {
    return refuse(ex.what());
  }
  res.success = e.found;
  res.message = e.message;
  if (!e.found)
    return true;
  // The forces at rest, from the constrained formulation at the same configuration and inputs (q' = 0).
  ConstrainedAcceleration c;
  try
  {
    c = sim_.constraintForcesAt(State{e.position, Eigen::VectorXd::Zero(n)}, input);
  }
  catch (const std::exception& ex)
  {
    return refuse(std::string("the constraint forces at the equilibrium: ") + ex.what());
  }
  if (!c.multipliers.allFinite() || !c.forces.allFinite())
    return refuse(
        "the constraint forces at the equilibrium found are not finite under the input given (an input too "
        "large for the statics to be represented)");
  res.position = toStd(e.position);
  res.potential = e.potential;
  res.hessian_eigenvalues = toStd(e.stiffness_eigenvalues);
  res.neutral_directions = e.neutral_directions;
  res.classification = toString(e.kind);
  res.stable = e.stable();
  res.multipliers = toStd(c.multipliers);
  res.forces = toStd(c.forces);
  return true;
}

bool SimulatorServices::onLinearize(Linearize::Request& req, Linearize::Response& res)
{
  const Model& model = sim_.model();  // minimal: the coordinates of joint_states, in every formulation
  const int n = model.coordinateCount(), m = model.inputCount();
  State state;
  Input input;
  double t;
  {
    auto lock = guard_.forCallback();
    state = sim_.state();
    t = sim_.time();
    input = sim_.input();
  }
  if (sim_.formulation() == Formulation::kConstrained)  // the held generalised forces, in minimal coordinates
    input.generalized = minimalGeneralizedForce(model, state.position, input.generalized);
  const auto refuse = [&](const std::string& why)
  {
    res.success = false;
    res.message = std::string(name()) + ": linearize: " + why;
    return true;
  };
  const auto take = [&](const std::vector<double>& from, const char* what, int expected, const std::string& layout,
                        Eigen::VectorXd& to)
  {
    if (from.empty())
      return std::string();
    if (static_cast<int>(from.size()) != expected)
      return std::string(what) + " has " + std::to_string(from.size()) + " entries, expected " +
             std::to_string(expected) + " (" + layout + ")";
    to = Eigen::Map<const Eigen::VectorXd>(from.data(), expected);
    return std::string();
  };
  Eigen::VectorXd u(m + n);
  u << input.applied, input.generalized;
  for (const std::string& why :
       {take(req.position, "position", n, "minimal coordinates, as in joint_states", state.position),
        take(req.velocity, "velocity", n, "minimal coordinates, as in joint_states", state.velocity),
        take(req.input, "input", m + n, "the force topic's components, then one generalised force per coordinate", u)})
    if (!why.empty())
      return refuse(why);
  input.applied = u.head(m);
  input.generalized = u.tail(n);
  Linearization lin;
  try
  {
    lin = linearize(model, t, state, input);  // the model is stateless: no lock
  }
  catch (const std::invalid_argument& e)
  {
    return refuse(e.what());
  }
  res.success = true;
  res.state_names = lin.state_names;
  res.input_names = lin.input_names;
  for (Eigen::Index i = 0; i < lin.a.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < lin.a.cols(); ++j)
      res.a.push_back(lin.a(i, j));
    for (Eigen::Index j = 0; j < lin.b.cols(); ++j)
      res.b.push_back(lin.b(i, j));
  }
  int unstable = 0;
  for (Eigen::Index i = 0; i < lin.eigenvalues.size(); ++i)
  {
    res.eigenvalues_real.push_back(lin.eigenvalues[i].real());
    res.eigenvalues_imag.push_back(lin.eigenvalues[i].imag());
    unstable += lin.eigenvalues[i].real() > 1e-9 * (1.0 + std::abs(lin.eigenvalues[i])) ? 1 : 0;
  }
  std::ostringstream msg;
  msg << "A is " << 2 * n << " x " << 2 * n << ", B " << 2 * n << " x " << m + n << "; " << unstable
      << " pole(s) in the right half-plane";
  res.message = msg.str();
  return true;
}

void SimulatorServices::reset()
{
  sim_.reset(settings_.initial);
  on_reset_();
  if (run_.recover())
    ROS_INFO("%s: recovered from the integration failure by reset", name());
  ROS_INFO("%s: reset to the initial state, t = 0", name());
}

std::string SimulatorServices::setState(const State& state)
{
  try
  {
    sim_.setState(state);
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  if (run_.recover())
    ROS_INFO("%s: recovered from the integration failure by set_state", name());
  return {};
}

std::string SimulatorServices::setPaused(bool paused)
{
  const std::string refused = run_.setPaused(paused);
  if (refused.empty())
    ROS_INFO("%s: %s at t = %.6g s", name(), run_.paused() ? "paused" : "resumed", sim_.time());
  return refused;
}

bool SimulatorServices::onReset(std_srvs::Empty::Request& /*req*/, std_srvs::Empty::Response& /*res*/)
{
  auto lock = guard_.forCallback();
  reset();
  return true;
}

bool SimulatorServices::onSetState(SetState::Request& req, SetState::Response& res)
{
  const auto toEigen = [](const std::vector<double>& v)
  { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); };
  const State state{toEigen(req.position), toEigen(req.velocity)};  // copied before the lock is taken
  auto lock = guard_.forCallback();
  res.message = setState(state);
  res.success = res.message.empty();
  if (res.success)
  {
    std::ostringstream msg;
    msg << "state set at t = " << sim_.time() << " s";
    res.message = msg.str();
  }
  return true;
}

bool SimulatorServices::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  auto lock = guard_.forCallback();
  res.message = setPaused(req.data);
  res.success = res.message.empty();
  if (res.success)
  {
    std::ostringstream msg;
    msg << (run_.paused() ? "paused" : "resumed") << " at t = " << sim_.time() << " s";
    res.message = msg.str();
  }
  return true;
}

}  // namespace lagrangian_sim
