// A running system: a Model, an integrator, the current time and state, the held input, and the accumulated input
// work and action. The Model stays a stateless description of the mechanics; all state lives here. Simulation is
// the driver: time, the minimal state, the held input, the work, action and reconfiguration ledgers, validation and
// reconfiguration. How the motion is integrated is a form's, one per way of integrating, each beside its integrator
// (src/integrators/integration_form.h): the ODE form x = [q, q', W, A] for CVODE and RK4, the stabilised index-2
// DAE form of the constrained equations for IDA, and the discrete form on (q, p) of the variational integrator; the
// work W and the action A are quadratures integrated beside the motion in each.
// A Simulation built from both formulations of a system (Formulations) speaks minimal coordinates whichever it
// integrates: state(), setState() and reset() take and give the minimal state, and constraintForces() reports the
// multipliers and the physical constraint forces in either formulation.
#pragma once

#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "lagrangian_sim/integrators/constrained_dynamics.h"
#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/integrators/integrator.h"
#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
class ContactSet;
class IntegrationForm;

/// Functions of the motion whose zeros end an advance: g_k(t, q, q') for k < count, in integratedModel()'s
/// coordinates. Located by the integrator's root finding (CVODE's, IDA's), not by sampling.
struct EventFunctions
{
  int count = 0;
  std::function<void(double t, const double* q, const double* qd, double* g)> evaluate;
};

/// A one-sided constraint's event: an impact (f reached 0 from above: Newton's law with its restitution, or the
/// contact's start where the impacts' sequence converges), or a release (its contact force reached 0).
struct ContactEvent
{
  double time = 0.0;         ///< s
  std::string constraint;    ///< its name
  std::string kind;          ///< "impact", "contact" (an impact that ends at rest on it) or "release"
  double impulse = 0.0;      ///< P along G^T (N s per unit of |grad f|); 0 for a release
  double energy_lost = 0.0;  ///< T before less T after, J (0 for e = 1 and for a release)
  State state;               ///< q and q' (integratedModel()'s coordinates) just after it
  /// The particle or body (Model::pointsInWorld's order) the constraint's force moves most at `state` (the one that
  /// meets the surface, where its marker flashes); -1 for a system of no points.
  int point = -1;
};

class Simulation final
{
public:
  ~Simulation();
  /// `model` in its own coordinates. Throws std::invalid_argument on bad options or a bad initial state (the message
  /// names the value), or a model with constraints and an integrator that cannot hold them (only IDA can).
  Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial);
  /// The system of `models` integrated in the formulation `which`, from the minimal state `initial` at time
  /// `start_time` (s).
  Simulation(const Formulations& models, Formulation which, const IntegratorOptions& options, const State& initial,
             double start_time = 0.0);

  /// The model whose coordinates state(), setState() and reset() use: the minimal one when built from Formulations.
  const Model& model() const { return *minimal_; }
  /// The model the integrator works on (the constrained formulation's, or model()); its coordinates are those of
  /// the inputs' generalised forces.
  const Model& integratedModel() const { return *model_; }
  Formulation formulation() const { return formulation_; }
  const IntegratorOptions& options() const { return options_; }
  double time() const { return t_; }
  /// q and q' in model()'s coordinates.
  State state() const;
  /// q and q' in integratedModel()'s coordinates.
  State integratedState() const;
  /// In integratedModel()'s terms.
  const Input& input() const { return input_; }
  /// Work done on the system by all applied forces Q since the start or the last reset, J. With no time-dependent
  /// Lagrangian term, E(t) - E(0) equals this (the work-energy balance).
  double inputWork() const;
  /// The jumps of E = T + U that reconfigure() made since the start or the last reset, J: a parameter change at a
  /// fixed state changes T and U. E(t) - E(0) = inputWork() + reconfigurationWork() for a Lagrangian without t.
  double reconfigurationWork() const { return reconfiguration_work_; }
  /// Integral of L dt since the start or the last reset, J s (Hamilton's action).
  double action() const;
  /// M, h, Q, q'', T, U, L of model() at state() under the inputs held (generalised forces on the Cartesian
  /// coordinates enter as Q = J^T F).
  Dynamics dynamics() const;
  /// The multipliers lambda, the physical forces, f(q) and G q' of the constraints of the system's constrained
  /// formulation at the current state and inputs, in either formulation (from the minimal state mapped to Cartesian
  /// coordinates when integrating the minimal one). Empty vectors when no constrained formulation is known.
  ConstrainedAcceleration constraintForces() const;
  /// The same at the minimal state `state` (model()'s coordinates) under the applied inputs of `input` (a direct
  /// generalised force loads no constraint: see constraintForces), at the current time. Empty vectors when no
  /// constrained formulation is known.
  ConstrainedAcceleration constraintForcesAt(const State& state, const Input& input) const;
  /// The constraints' names, in the order of constraintForces(): the holonomic ones, then the velocity constraints.
  const std::vector<ConstraintInfo>& constraints() const;
  long rhsEvaluations() const;

  /// Holds `input` from the current time on (validated: sizes, finiteness, and the current state judged under it by
  /// Model::stateViolation; std::invalid_argument otherwise, with the held input unchanged). A changed input restarts
  /// the integrator at this boundary; an unchanged one costs nothing.
  void setInput(const Input& input);
  /// Integrates to t >= time() with the input held, or to the first zero of the events before t (eventsFound() says
  /// which); returns the time reached, time(). Throws IntegrationError if the solver fails or the state leaves the
  /// coordinates' domain; the state and time then stay at the last good values and the next call restarts the
  /// integrator from them.
  double advanceTo(double t);
  /// From now on, advanceTo() stops at the zeros of `events` (count 0: none), the integrator restarting here. Throws
  /// std::invalid_argument, changing nothing, for an integrator that locates none (RK4, the variational one).
  void setEvents(EventFunctions events);
  /// Per event function, +1 (rising) or -1 (falling) if the last advanceTo() stopped at its zero, else 0.
  const std::vector<int>& eventsFound() const;
  /// Which one-sided constraints are in contact now (Model::unilateralConstraints' order).
  const std::vector<char>& contacts() const;
  /// The one-sided constraints' f (u entries) and their contact forces (Model::unilateralConstraintForces: along
  /// each one's force_direction, or lambda_k |grad f_k|) at the current state and inputs (0 for those apart), into
  /// `values` and `forces`.
  void contactForces(Eigen::VectorXd& values, Eigen::VectorXd& forces) const;
  /// The energy the impacts took since the start or the last reset, J: E(t) - E(0) = inputWork() +
  /// reconfigurationWork() - impactLosses() for a Lagrangian without t.
  double impactLosses() const;
  /// The one-sided constraints' events since the last call (in time order), and forgets them.
  std::vector<ContactEvent> takeContactEvents();
  /// The rule that ends a converging sequence of impacts (a ball bouncing to rest, Zeno's) in contact: when the
  /// flights that would follow an impact, each e times the last under the normal acceleration a there, would all be
  /// over within kRestTime (2 v+ / (|a| (1 - e)) <= it), the contact starts at that impact, its normal velocity
  /// taken (the series' remaining loss), and its "contact" event is stamped at the series' limit, exact for a constant
  /// a. Below this the bounces rise less than a micrometre on the notes' scales and the integrator's tolerances
  /// would decide their timing.
  static constexpr double kRestTime = 1e-3;
  /// How far a contact's f and G q' may drift (relative to the coordinates' and the velocity's scale) before the state
  /// is put back onto its surface.
  static constexpr double kContactDrift = 1e-10;
  /// Replaces q and q' (validated, under the inputs held); time, work and action go on.
  void setState(const State& state);
  /// Goes on with other models of the same system (new parameter values; the same coordinates and constraints) and
  /// other integrator options, from the current state, time, work, action and held input, exactly as a Simulation
  /// built here with them would (the integrator restarts). Throws std::invalid_argument, changing nothing, when the
  /// state or the held input is not valid under the new models or the options are bad.
  void reconfigure(const Formulations& models, const IntegratorOptions& options);
  /// Back to `state` at t = 0, with work and action zero and the input cleared.
  void reset(const State& state);

  /// The largest |x'| entry the integrators are given. CVODE's error control takes weighted RMS norms, which square
  /// f_i / (rel_tol |x_i| + abs_tol) with abs_tol down to 1e-20: at |f_i| = 1e100 that is 1e240, short of overflow
  /// (1.8e308), while a 1e308 N push on a finite state would wreck the solver's step size without one non-finite
  /// value. No system of the notes comes near (1e100 m/s^2).
  static constexpr double kMaxDerivative = 1e100;

private:
  /// Everything but the state: the models, the form and its integrator (the constructor's and reconfigure()'s).
  void build(const Formulations& models, Formulation which, const IntegratorOptions& options);
  /// The integrated model's state for a state in model()'s coordinates.
  State integratedFrom(const State& state) const;
  void load(const State& state);
  /// advanceTo() without the one-sided constraints' events.
  double advanceSegment(double t_out);
  std::shared_ptr<const Model> model_;         ///< integrated
  std::unique_ptr<ModelWorkspace> workspace_;  ///< model_'s, for every evaluation of the integration
  std::shared_ptr<const Model> minimal_;       ///< whose coordinates state() speaks
  std::shared_ptr<const Model> constrained_;   ///< whose constraints constraintForces() reports (may be null)
  Formulation formulation_ = Formulation::kMinimal;
  IntegratorOptions options_;
  int n_ = 0;
  int m_ = 0;            ///< constraints of model_
  int s_ = 0;            ///< velocity constraints of model_
  State minimal_state_;  ///< state() when model_ is not minimal_: updated with every change of the state
  std::unique_ptr<EventFunctions> events_;  ///< the form's (held where a move of this leaves them)
  std::vector<int> events_found_;
  std::unique_ptr<IntegrationForm> form_;        ///< over model_, workspace_ and events_ (declared after them)
  std::vector<ConstraintInfo> constraint_info_;  ///< constraints(): the constrained model's, both kinds
  double t_ = 0.0;
  double reconfiguration_work_ = 0.0;
  // Work and action up to the last reconfigure(), which starts the form's quadratures again from 0, as a
  // Simulation built there would: the error weights, and so every step, are then that simulation's.
  double work_before_ = 0.0, action_before_ = 0.0;
  Input input_;
  std::unique_ptr<ContactSet> contacts_;  ///< model_'s one-sided constraints (null: none), over workspace_
};

}  // namespace lagrangian_sim
