#include "lagrangian_sim/systems/registry.h"

#include "lagrangian_sim/lagrangian_engine.h"

namespace lagrangian_sim
{
std::shared_ptr<const Model> makeModel(const std::string& name, ParameterSource& source)
{
  return withSystem(name,
                    [&](auto tag) -> std::shared_ptr<const Model>
                    {
                      using System = typename decltype(tag)::template Type<double>;
                      // The engine validates every physical parameter.
                      return std::make_shared<LagrangianEngine<System>>(readSystem<System>(source));
                    });
}

Formulations makeFormulations(const std::string& name, ParameterSource& source)
{
  return withSystem(name,
                    [&](auto tag) -> Formulations
                    {
                      using System = typename decltype(tag)::template Type<double>;
                      using Constrained = typename System::ConstrainedFormulation;
                      const System system = readSystem<System>(source);
                      Constrained constrained;
                      static_cast<System&>(constrained) = system;  // the same parameters and options
                      return {std::make_shared<LagrangianEngine<System>>(system),
                              std::make_shared<LagrangianEngine<Constrained>>(constrained)};
                    });
}

}  // namespace lagrangian_sim
