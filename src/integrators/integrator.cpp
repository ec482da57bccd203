#include "lagrangian_sim/integrators/integrator.h"

#include <cmath>
#include <sstream>

#include "cvode_integrator.h"
#include "ida_integrator.h"
#include "lagrangian_sim/model/system.h"
#include "rk4_integrator.h"

namespace lagrangian_sim
{
IntegratorType parseIntegratorType(const std::string& name)
{
  if (name == "cvode_adams")
    return IntegratorType::kCvodeAdams;
  if (name == "cvode_bdf")
    return IntegratorType::kCvodeBdf;
  if (name == "rk4")
    return IntegratorType::kRk4;
  if (name == "ida")
    return IntegratorType::kIda;
  if (name == "variational")
    return IntegratorType::kVariational;
  throw std::invalid_argument(std::string("parameter 'integrator' must be ") + integratorTypeNames() + ", got '" +
                              name + "'");
}

const char* integratorTypeNames()
{
  return "'cvode_adams', 'cvode_bdf', 'rk4', 'ida' or 'variational'";
}

const char* toString(IntegratorType type)
{
  switch (type)
  {
    case IntegratorType::kCvodeAdams:
      return "cvode_adams";
    case IntegratorType::kCvodeBdf:
      return "cvode_bdf";
    case IntegratorType::kRk4:
      return "rk4";
    case IntegratorType::kIda:
      return "ida";
    case IntegratorType::kVariational:
      return "variational";
  }
  return "unknown";
}

void IntegratorOptions::validate() const
{
  const auto positive = [](const char* name, double v, const char* unit)
  {
    if (inDomain(v, ParameterDomain::kPositive))
      return;
    std::ostringstream msg;
    msg << "parameter '" << name << "' must be " << domainText(ParameterDomain::kPositive) << " (" << unit << "), got "
        << v;
    throw std::invalid_argument(msg.str());
  };
  positive("rel_tol", rel_tol, "dimensionless");
  positive("abs_tol", abs_tol, "SI units of the state");
  positive("rk4_step", rk4_step, "s");
  positive("variational_step", variational_step, "s");
  if (variational_order < 2 || variational_order > 8 || variational_order % 2 != 0)
    throw std::invalid_argument("parameter 'variational_order' must be 2, 4, 6 or 8, got " +
                                std::to_string(variational_order));
  if (max_steps <= 0)
    throw std::invalid_argument("parameter 'max_steps' must be positive, got " + std::to_string(max_steps));
}

std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options, OdeSystem& system)
{
  options.validate();
  if (options.type == IntegratorType::kRk4)
    return std::make_unique<Rk4Integrator>(options.rk4_step, system);
  if (options.type == IntegratorType::kIda)
    throw std::invalid_argument("integrator 'ida' integrates the DAE form of the equations, not an ODE");
  if (options.type == IntegratorType::kVariational)
    throw std::invalid_argument("integrator 'variational' discretises the action, not an ODE: Simulation builds it");
  return std::make_unique<CvodeIntegrator>(options, system);
}

std::unique_ptr<DaeIntegrator> makeDaeIntegrator(const IntegratorOptions& options, DaeSystem& system)
{
  options.validate();
  if (options.type != IntegratorType::kIda)
    throw std::invalid_argument(std::string("integrator '") + toString(options.type) +
                                "' integrates an ODE; the DAE form needs 'ida'");
  return std::make_unique<IdaIntegrator>(options, system);
}

}  // namespace lagrangian_sim
