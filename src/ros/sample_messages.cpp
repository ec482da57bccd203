#include "lagrangian_sim/ros/sample_messages.h"

namespace lagrangian_sim
{
std::vector<double> toStd(const Eigen::VectorXd& v)
{
  return std::vector<double>(v.data(), v.data() + v.size());
}

Energy energyMessage(const Simulation& sim, const Dynamics& d, const std::string& frame_id, const ros::Time& stamp)
{
  Energy e;
  e.header.stamp = stamp;
  e.header.frame_id = frame_id;
  e.kinetic = d.kinetic_energy;
  e.potential = d.potential_energy;
  e.total = d.kinetic_energy + d.potential_energy;
  e.lagrangian = d.lagrangian;
  e.jacobi_integral = d.jacobi_integral;
  e.input_work = sim.inputWork();
  e.reconfiguration_work = sim.reconfigurationWork();
  e.impact_losses = sim.impactLosses();
  e.action = sim.action();
  return e;
}

ConstraintForces constraintForcesMessage(const Simulation& sim, const std::string& frame_id, const ros::Time& stamp)
{
  ConstraintForces m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  for (const ConstraintInfo& c : sim.constraints())
    m.names.push_back(c.name);
  const ConstrainedAcceleration c = sim.constraintForces();
  m.multipliers = toStd(c.multipliers);
  m.forces = toStd(c.forces);
  m.residuals = toStd(c.residuals);
  m.velocity_residuals = toStd(c.velocity_residuals);
  for (const ConstraintInfo& k : sim.integratedModel().description().unilateral_constraints)
    m.one_sided_names.push_back(k.name);
  m.one_sided_active.assign(sim.contacts().begin(), sim.contacts().end());
  Eigen::VectorXd values, forces;
  sim.contactForces(values, forces);
  m.one_sided_forces = toStd(forces);
  m.one_sided_values = toStd(values);
  return m;
}

sensor_msgs::JointState jointStateMessage(const SystemDescription& description, const State& state, const Dynamics& d,
                                          const ros::Time& stamp)
{
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  for (const auto& c : description.coordinates)
    js.name.emplace_back(c.name);
  js.position = toStd(state.position);
  js.velocity = toStd(state.velocity);
  js.effort = toStd(d.generalized_force);
  // A mimic joint's value follows its coordinate's; its force acts through that coordinate's effort (0 here).
  for (const SystemDescription::FollowingJoint& f : description.following_joints)
  {
    js.name.push_back(f.name);
    js.position.push_back(f.multiplier * state.position[f.coordinate] + f.offset);
    js.velocity.push_back(f.multiplier * state.velocity[f.coordinate]);
    js.effort.push_back(0.0);
  }
  return js;
}

}  // namespace lagrangian_sim
