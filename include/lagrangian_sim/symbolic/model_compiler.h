// From a system's definition to the one evaluator (CompiledModel): the symbolic derivation is the intermediate form,
// with two front-ends, the built-in systems' C++ definitions (instantiated with GiNaC::ex as their scalar, as the
// equations tool does) and the system files (system_file.h). Everything the integrators need (M, h, Q, T, U, L, the
// partials, the positions, the constraints and their forces) is differentiated symbolically from the derivation and
// compiled once at the parameters' values.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "lagrangian_sim/model/compiled_model.h"
#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/built_in_systems/registry.h"

namespace lagrangian_sim
{
/// The programs of `c` (see compiled_model.h) from the derivation `d` at the parameters' values `at` (each of
/// d.parameters to a number), and c.dimension. Throws std::invalid_argument when an expression does not compile.
void compilePrograms(const SymbolicDerivation& d, const GiNaC::exmap& at, CompiledSystem& c);
/// Of those, the one-sided constraints' program (f >= 0: f, G = df/dq, (d2f/dq2)[q', q'] and the restitutions, each
/// checked to be a number from 0 to 1 at the parameters' values; std::invalid_argument naming the constraint if
/// not), for a tree's model too.
void compileUnilateralConstraints(const SymbolicDerivation& d, const GiNaC::exmap& at, CompiledSystem& c);

/// The model of a built-in system (a definition template over its scalar, CartPendulum, CartPendulumCartesian, ...)
/// with the parameters and options of `system`, which are validated first (std::invalid_argument naming a bad one).
/// `gauge`: a function G(q) in GiNaC syntax whose dG/dt is added to L (SymbolicOptions::gauge; none if empty).
template <template <class> class SystemT>
std::shared_ptr<const CompiledModel> compileBuiltIn(const SystemT<double>& system, const std::string& gauge = "")
{
  using System = SystemT<double>;
  constexpr int n = System::kDof;
  system.validate();
  SymbolicOptions options;
  options.gauge = gauge;
  if constexpr (HasOptions<System>::value)
    for (const auto& o : System::options())
      options.options[o.name] = o.get(system);
  const SymbolicDerivation d = deriveSymbolic<SystemT>(options);
  GiNaC::exmap at;
  std::size_t i = 0;
  for (const auto& p : System::parameters())
    at[d.parameters[i++]] = exactValue(system.*(p.member));

  CompiledSystem c;
  SystemDescription& desc = c.description;
  desc.name = System::kName;
  desc.title = System::kTitle;
  desc.coordinates.assign(System::coordinates().begin(), System::coordinates().end());
  desc.particles.assign(System::particles().begin(), System::particles().end());
  desc.inputs.assign(System::inputs().begin(), System::inputs().end());
  desc.eliminated_constraints = System::kEliminatedConstraints;
  if constexpr (ConstraintCount<System>::value > 0 || IsConstrainedFormulation<System>::value)
    desc.constraints.assign(System::constraintInfo().begin(), System::constraintInfo().end());
  desc.default_state_description = System::kDefaultStateDescription;
  for (const auto& p : System::parameters())
    desc.parameters.push_back({p.name, p.symbol, p.unit, p.default_value, p.domain, p.description, system.*(p.member)});
  if constexpr (HasOptions<System>::value)
    for (const auto& o : System::options())
      desc.options.push_back({o.name, o.get(system), o.default_value, o.allowed, o.description});
  c.domains.assign(n, {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
  c.domain_violation = [system](const double* q)
  {
    std::array<double, n> a;
    std::copy(q, q + n, a.begin());
    return system.domainViolation(a);
  };
  if constexpr (IsConstrainedFormulation<System>::value)
  {
    // The minimal formulation's default state in these coordinates, the particles' r_i(q0) and J(q0) q0' (no frames
    // or shapes of its own: a node draws and publishes the minimal formulation's).
    desc.formulation = "constrained";
    using Minimal = typename System::Minimal;
    const Minimal& minimal = system;
    constexpr int nm = Minimal::kDof;
    std::array<GiNaC::ex, nm> q;
    std::vector<GiNaC::symbol> symbols;
    GiNaC::exmap at_default;
    for (int j = 0; j < nm; ++j)
    {
      symbols.emplace_back();
      q[j] = symbols[j];
      at_default[symbols[j]] = Minimal::kDefaultPosition[j];
    }
    for (const auto& r : minimal.positions(q))
      for (const GiNaC::ex& x : {r.x, r.y})
      {
        const auto number = [&](const GiNaC::ex& e)
        { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(at_default))).to_double(); };
        desc.default_position.push_back(number(x));
        double rate = 0.0;
        for (int j = 0; j < nm; ++j)
          rate += number(x.diff(symbols[j])) * Minimal::kDefaultVelocity[j];
        desc.default_velocity.push_back(rate);
      }
  }
  else
  {
    desc.frames = SystemGeometry<System>::frames(system);
    desc.default_position.assign(System::kDefaultPosition.begin(), System::kDefaultPosition.end());
    desc.default_velocity.assign(System::kDefaultVelocity.begin(), System::kDefaultVelocity.end());
  }
  if constexpr (BodyCount<System>::value > 0)
    for (const auto& b : System::bodies())
    {
      BodyInfo info{b.name, b.description};  // drawn by SystemGeometry's visuals, not from a shape
      info.spatial = DimensionOf<System>::value == 3;
      desc.bodies.push_back(info);
    }
  if constexpr (VelocityConstraintCount<System>::value > 0)
  {
    desc.velocity_constraints.assign(System::velocityConstraintInfo().begin(), System::velocityConstraintInfo().end());
    GiNaC::exmap initial = at;
    for (int j = 0; j < n; ++j)
      initial[d.q[j]] = desc.default_position[j];
    initial[timeSymbol()] = 0;
    checkVelocityConstraints(d, initial, desc.default_position, desc.default_velocity, c.domains,
                             [](std::size_t, const std::string& why)
                             { throw std::invalid_argument(std::string(System::kName) + ": " + why); });
  }
  compilePrograms(d, at, c);
  return std::make_shared<const CompiledModel>(std::move(c));
}

/// How a built-in system is shown and driven: its shapes (SystemGeometry) sized from the parameters of `system`, and
/// two inputs as one planar force (the built-in systems' two inputs are F_x and F_y).
template <class System>
Presentation builtInPresentation(const System& system)
{
  Presentation p;
  p.inputs_are_planar_force = System::kInputs == 2;
  p.visuals = [system](double density) { return SystemGeometry<System>::visuals(system, density); };
  return p;
}

/// The model of the built-in system `name` with its parameters and options from `source`, validated. Throws
/// std::invalid_argument naming an unknown system or a bad parameter.
std::shared_ptr<const Model> makeModel(const std::string& name, ParameterSource& source);

/// The built-in system `name` in both its formulations (minimal and constrained), from one reading of its parameters
/// and options; throws like makeModel.
Formulations makeFormulations(const std::string& name, ParameterSource& source);

}  // namespace lagrangian_sim
