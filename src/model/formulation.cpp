#include "lagrangian_sim/model/formulation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
Formulation parseFormulation(const std::string& name)
{
  if (name == "minimal")
    return Formulation::kMinimal;
  if (name == "constrained")
    return Formulation::kConstrained;
  throw std::invalid_argument("parameter 'formulation' must be 'minimal' or 'constrained', got '" + name + "'");
}

const char* toString(Formulation formulation)
{
  return formulation == Formulation::kMinimal ? "minimal" : "constrained";
}

namespace
{
Eigen::VectorXd flatPositions(const Model& minimal, const Eigen::VectorXd& q)
{
  const std::vector<Vec2<double>> r = minimal.particlePositions(q);
  Eigen::VectorXd out(2 * static_cast<int>(r.size()));
  for (std::size_t i = 0; i < r.size(); ++i)
  {
    out[2 * i] = r[i].x;
    out[2 * i + 1] = r[i].y;
  }
  return out;
}
}  // namespace

State constrainedState(const Model& minimal, const State& s)
{
  return State{flatPositions(minimal, s.position), minimal.particleJacobian(s.position) * s.velocity};
}

State minimalState(const Model& minimal, const State& c, const Eigen::VectorXd& guess)
{
  const std::string& name = minimal.description().name;
  if (guess.size() != minimal.coordinateCount() ||
      c.position.size() != 2 * static_cast<int>(minimal.description().particles.size()))
    throw std::invalid_argument(name + ": minimalState: wrong sizes");
  Eigen::VectorXd q = guess;
  Eigen::VectorXd residual = c.position - flatPositions(minimal, q);
  // Gauss-Newton converges quadratically from the previous output step's position; a handful of iterations reach
  // rounding, and a step that no longer shrinks the residual means it has.
  for (int iteration = 0; iteration < 50; ++iteration)
  {
    const Eigen::MatrixXd jacobian = minimal.particleJacobian(q);
    const Eigen::VectorXd step = jacobian.colPivHouseholderQr().solve(residual);
    const Eigen::VectorXd next = q + step;
    const Eigen::VectorXd next_residual = c.position - flatPositions(minimal, next);
    if (!(next_residual.norm() < residual.norm()))
      break;
    q = next;
    residual = next_residual;
    if (step.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + q.lpNorm<Eigen::Infinity>()))
      break;
  }
  const double off = residual.lpNorm<Eigen::Infinity>();
  if (!(off <= 1e-8 * (1.0 + c.position.lpNorm<Eigen::Infinity>())))
  {
    std::ostringstream msg;
    msg << name << ": the Cartesian state is " << off << " m from any configuration of the minimal coordinates";
    throw std::invalid_argument(msg.str());
  }
  // An angle (a coordinate in rad) is found only modulo 2 pi when the particles repeat with it: keep the turn
  // nearest the guess, so that a pendulum that spins goes on counting its turns.
  const std::vector<CoordinateInfo>& coordinates = minimal.description().coordinates;
  for (int j = 0; j < q.size(); ++j)
  {
    if (coordinates[j].unit != "rad")
      continue;
    const double turns = std::round((guess[j] - q[j]) / (2.0 * M_PI));
    if (turns == 0.0)
      continue;
    Eigen::VectorXd shifted = q;
    shifted[j] += 2.0 * M_PI * turns;
    const Eigen::VectorXd shifted_residual = c.position - flatPositions(minimal, shifted);
    if (shifted_residual.lpNorm<Eigen::Infinity>() <= std::max(off, 1e-15) * 16.0 + 1e-13)
      q = shifted;
  }
  const Eigen::VectorXd qd = minimal.particleJacobian(q).colPivHouseholderQr().solve(c.velocity);
  return State{q, qd};
}

Eigen::VectorXd minimalGeneralizedForce(const Model& minimal, const Eigen::VectorXd& q, const Eigen::VectorXd& force)
{
  return minimal.particleJacobian(q).transpose() * force;
}

}  // namespace lagrangian_sim
