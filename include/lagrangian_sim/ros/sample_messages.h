// The messages of one sample of a simulation, shared by the topics and the services that answer with the same data.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>

#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
/// T, U, E = T + U, L, the input work and the action at the simulation's current state (d: its dynamics()).
Energy energyMessage(const Simulation& sim, const Dynamics& d, const std::string& frame_id, const ros::Time& stamp);
/// q, q' and, as effort, the generalised forces Q, named by the coordinates.
sensor_msgs::JointState jointStateMessage(const SystemDescription& description, const State& state, const Dynamics& d,
                                          const ros::Time& stamp);
/// The constraints of the system's constrained formulation and their forces at the current state, in either
/// formulation (Simulation::constraintForces).
ConstraintForces constraintForcesMessage(const Simulation& sim, const std::string& frame_id, const ros::Time& stamp);
std::vector<double> toStd(const Eigen::VectorXd& v);

}  // namespace lagrangian_sim
