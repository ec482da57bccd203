#include "lagrangian_sim/ros/simulator_services.h"

#include <sstream>
#include <stdexcept>
#include <utility>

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
}

bool SimulatorServices::onGetEnergy(GetEnergy::Request& /*req*/, GetEnergy::Response& res)
{
  auto lock = guard_.forCallback();
  res.energy = energyMessage(sim_, sim_.dynamics(), settings_.frame_id, stamp_());
  return true;
}

bool SimulatorServices::onGetEquations(GetEquations::Request& /*req*/, GetEquations::Response& res)
{
  const SystemDescription& d = sim_.model().description();
  Dynamics dyn;
  {
    auto lock = guard_.forCallback();
    dyn = sim_.dynamics();
  }
  res.system = d.name;
  for (const auto& c : d.coordinates)
    res.coordinates.emplace_back(c.name);
  res.degrees_of_freedom = d.degreesOfFreedom();
  res.particles = static_cast<int>(d.particles.size());
  res.holonomic_constraints = d.eliminated_constraints;
  res.nonholonomic_constraints = 0;
  for (Eigen::Index i = 0; i < dyn.mass_matrix.rows(); ++i)
    for (Eigen::Index j = 0; j < dyn.mass_matrix.cols(); ++j)
      res.mass_matrix.push_back(dyn.mass_matrix(i, j));
  res.bias = toStd(dyn.bias);
  res.generalized_force = toStd(dyn.generalized_force);
  res.acceleration = toStd(dyn.acceleration);
  const EquationText& eq = settings_.equations;
  res.lagrangian = eq.lagrangian;
  res.lagrangian_latex = eq.lagrangian_latex;
  res.kinetic_energy = eq.kinetic_energy;
  res.potential_energy = eq.potential_energy;
  res.generalized_forces = eq.generalized_forces;
  res.equations = eq.equations;
  res.equations_latex = eq.equations_latex;
  return true;
}

bool SimulatorServices::onReset(std_srvs::Empty::Request& /*req*/, std_srvs::Empty::Response& /*res*/)
{
  auto lock = guard_.forCallback();
  sim_.reset(settings_.initial);
  on_reset_();
  if (run_.recover())
    ROS_INFO("%s: recovered from the integration failure by reset", name());
  ROS_INFO("%s: reset to the initial state, t = 0", name());
  return true;
}

bool SimulatorServices::onSetState(SetState::Request& req, SetState::Response& res)
{
  const auto toEigen = [](const std::vector<double>& v)
  { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); };
  const State state{toEigen(req.position), toEigen(req.velocity)};  // copied before the lock is taken
  auto lock = guard_.forCallback();
  try
  {
    sim_.setState(state);
  }
  catch (const std::invalid_argument& e)
  {
    res.success = false;
    res.message = e.what();
    return true;
  }
  if (run_.recover())
    ROS_INFO("%s: recovered from the integration failure by set_state", name());
  res.success = true;
  std::ostringstream msg;
  msg << "state set at t = " << sim_.time() << " s";
  res.message = msg.str();
  return true;
}

bool SimulatorServices::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  auto lock = guard_.forCallback();
  const std::string refused = run_.setPaused(req.data);
  if (!refused.empty())
  {
    res.success = false;
    res.message = refused;
    return true;
  }
  std::ostringstream msg;
  msg << (run_.paused() ? "paused" : "resumed") << " at t = " << sim_.time() << " s";
  res.success = true;
  res.message = msg.str();
  ROS_INFO("%s: %s", name(), res.message.c_str());
  return true;
}

}  // namespace lagrangian_sim
