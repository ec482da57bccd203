#include "lagrangian_sim/integrators/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact_set.h"
#include "integration_form.h"

namespace lagrangian_sim
{
Simulation::Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial)
    : Simulation(Formulations{model, model && model->keepsConstraints() ? model : nullptr, {}}, Formulation::kMinimal,
                 options, initial)
{
}

Simulation::Simulation(const Formulations& models, Formulation which, const IntegratorOptions& options,
                       const State& initial, double start_time)
{
  if (!std::isfinite(start_time))
    throw std::invalid_argument("Simulation: the start time " + std::to_string(start_time) + " s is not finite");
  build(models, which, options);
  minimal_->checkState(initial);
  t_ = start_time;
  minimal_state_ = initial;
  const State start = integratedFrom(initial);
  model_->checkState(start);
  load(start);
}

void Simulation::build(const Formulations& models, Formulation which, const IntegratorOptions& options)
{
  minimal_ = models.minimal;
  constrained_ = models.constrained;
  formulation_ = which;
  options_ = options;
  if (!minimal_ || (which == Formulation::kConstrained && !constrained_))
    throw std::invalid_argument("Simulation: no model for the " + std::string(toString(which)) + " formulation");
  model_ = which == Formulation::kConstrained ? constrained_ : minimal_;
  form_.reset();  // it refers to the workspace replaced here
  workspace_ = model_->makeWorkspace();
  n_ = model_->coordinateCount();
  m_ = model_->constraintCount();
  s_ = model_->velocityConstraintCount();
  const bool dae = options_.type == IntegratorType::kIda;
  if (m_ > 0 && !dae && options_.type != IntegratorType::kVariational)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " keeps " + std::to_string(m_) +
        " holonomic constraints f(q) = 0, which the ODE integrators ('cvode_adams', 'cvode_bdf' or 'rk4') cannot hold: "
        "use 'ida' or 'variational'");
  if (s_ > 0 && !dae)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " keeps " + std::to_string(s_) +
        " velocity constraints A q' + a0 = 0, which only 'ida' holds: the ODE integrators cannot, and the "
        "variational integrator rests on Hamilton's principle, which needs independent variations of every "
        "coordinate (a non-holonomic system's motion is not a stationary path of the action)");
  const int u = model_->unilateralConstraintCount();
  if (u > 0 && options_.type != IntegratorType::kCvodeAdams && options_.type != IntegratorType::kCvodeBdf && !dae)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " has " + std::to_string(u) +
        " one-sided constraints f(q) >= 0, whose impacts and releases are located here by 'cvode_adams', "
        "'cvode_bdf' or 'ida' (root finding on f and on the contact forces); " +
        (options_.type == IntegratorType::kVariational
             ? "the variational integrator would need a variational collision integrator (Fetecau, Marsden, Ortiz "
               "and West 2003), which this package does not have"
             : std::string("'") + toString(options_.type) + "' does not locate them"));
  contacts_ = u > 0 ? std::make_unique<ContactSet>(*model_, *workspace_) : nullptr;
  constraint_info_.clear();
  if (constrained_)
  {
    const SystemDescription& d = constrained_->description();
    constraint_info_ = d.constraints;
    constraint_info_.insert(constraint_info_.end(), d.velocity_constraints.begin(), d.velocity_constraints.end());
  }
  input_ = model_->zeroInput();
  if (contacts_)  // each one's zero: f while apart, the contact force while in contact
    events_ = std::make_unique<EventFunctions>(EventFunctions{
        u, [this](double t, const double* q, const double* qd, double* g) { contacts_->events(t, q, qd, input_, g); }});
  else if (!events_ || events_->count > 0)
    events_ = std::make_unique<EventFunctions>();
  form_ = makeIntegrationForm(options_, *model_, *workspace_, *events_);
  if (contacts_)
    form_->setContactAcceleration([this](double t, const double* q, const double* qd, double* qdd, double* force)
                                  { return contacts_->hold(t, q, qd, input_, qdd, force); });
  events_found_.assign(static_cast<std::size_t>(events_->count), 0);
}

void Simulation::reconfigure(const Formulations& models, const IntegratorOptions& options)
{
  const State s = state();
  // Everything is judged on a simulation restarted here first, so that a refused change leaves this one as it was.
  Simulation restarted(models, formulation_, options, s, t_);
  if (restarted.n_ != n_ || restarted.m_ != m_ || restarted.s_ != s_ ||
      restarted.minimal_->coordinateCount() != minimal_->coordinateCount())
    throw std::invalid_argument(model_->description().name +
                                ": a reconfiguration keeps the coordinates and constraints; the new model has " +
                                std::to_string(restarted.n_) + " coordinates and " + std::to_string(restarted.m_) +
                                " constraints, this one " + std::to_string(n_) + " and " + std::to_string(m_));
  const Input held = input_;
  restarted.setInput(held);  // the held inputs must be valid at this state under the new model too
  if (!contacts_)
    restarted.setEvents(*events_);  // and the events under the new integrator (one-sided constraints have their own)
  const Dynamics before = dynamics();
  const double work = inputWork(), action_so_far = action(), t = t_;
  const double reconfiguration_work = reconfiguration_work_;
  std::unique_ptr<ContactSet> contacts = std::move(contacts_);
  build(models, formulation_, options);
  if (contacts_)  // the new set goes on with the events logged and the losses
    contacts_->carry(*contacts);
  t_ = t;
  minimal_state_ = s;
  input_ = held;
  load(integratedFrom(s));
  work_before_ = work;
  action_before_ = action_so_far;
  const Dynamics after = dynamics();
  reconfiguration_work_ = reconfiguration_work + (after.kinetic_energy + after.potential_energy) -
                          (before.kinetic_energy + before.potential_energy);
}

State Simulation::integratedFrom(const State& state) const
{
  return model_ == minimal_ ? state : constrainedState(*minimal_, state);
}

State Simulation::state() const
{
  return model_ == minimal_ ? integratedState() : minimal_state_;
}

State Simulation::integratedState() const
{
  return form_->state();
}

double Simulation::inputWork() const
{
  return work_before_ + form_->work();
}

double Simulation::action() const
{
  return action_before_ + form_->action();
}

Simulation::~Simulation() = default;

long Simulation::rhsEvaluations() const
{
  return form_->evaluations();
}

Dynamics Simulation::dynamics() const
{
  if (model_ == minimal_)
    return model_->dynamics(state(), t_, input_);
  const State s = state();
  return minimal_->dynamics(s, t_,
                            Input{input_.applied, minimalGeneralizedForce(*minimal_, s.position, input_.generalized)});
}

const std::vector<ConstraintInfo>& Simulation::constraints() const
{
  return constraint_info_;
}

ConstrainedAcceleration Simulation::constraintForces() const
{
  if (!constrained_ || model_ == constrained_)  // no constraints (empty vectors), or the integrated ones
  {
    // The active one-sided contacts' force acts beside Q: the kept constraints' multipliers are those with it.
    const State s = integratedState();
    Input held = input_;
    Eigen::VectorXd contact(n_);
    if (contacts_ && model_->keepsConstraints() &&
        contacts_->hold(t_, s.position.data(), s.velocity.data(), input_, nullptr, contact.data()))
      held.generalized += contact;
    return constrainedDynamics(*model_, t_, s, held);
  }
  return constraintForcesAt(state(), input_);
}

ConstrainedAcceleration Simulation::constraintForcesAt(const State& state, const Input& input) const
{
  if (!constrained_)
    return constrainedDynamics(*model_, t_, integratedFrom(state), model_->zeroInput());  // empty vectors
  if (constrained_ == minimal_)
    return constrainedDynamics(*minimal_, t_, state, input);
  // From the minimal state: the same particles, moving the same way, under the same applied forces. A direct
  // generalised force of the minimal coordinates loads no constraint when it is spread over the particles in
  // proportion to their masses (F_i = m_i J_i M^-1 Q: then G M_p^-1 F = G J M^-1 Q = 0, since G J = 0), which is the
  // distribution these forces assume.
  const Input cartesian{input.applied, Eigen::VectorXd::Zero(constrained_->coordinateCount())};
  return constrainedDynamics(*constrained_, t_, constrainedState(*minimal_, state), cartesian);
}

void Simulation::load(const State& state)
{
  if (contacts_)
    contacts_->update(state, t_, input_);
  form_->load(state, t_);
}

const std::vector<char>& Simulation::contacts() const
{
  static const std::vector<char> none;
  return contacts_ ? contacts_->active() : none;
}

void Simulation::contactForces(Eigen::VectorXd& values, Eigen::VectorXd& forces) const
{
  values.resize(0);
  forces.resize(0);
  if (contacts_)
    contacts_->forces(form_->state(), t_, input_, values, forces);
}

double Simulation::impactLosses() const
{
  return contacts_ ? contacts_->losses() : 0.0;
}

std::vector<ContactEvent> Simulation::takeContactEvents()
{
  return contacts_ ? contacts_->take() : std::vector<ContactEvent>{};
}

void Simulation::setInput(const Input& input)
{
  model_->checkInput(input);
  Input next{input.applied, input.generalized.size() ? input.generalized : Eigen::VectorXd::Zero(n_)};
  if (next.applied == input_.applied && next.generalized == input_.generalized)
    return;
  // Finite inputs can still overflow Q = sum_i F_i . dr_i/dq_j (1e308 N times a lever arm): judge the held state
  // under the new inputs here, where they enter, so that no published generalised force is infinite.
  const double* x = form_->held().data();
  const std::string why =
      model_->stateViolation(*workspace_, x, x + n_, t_, next.applied.data(), next.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": the inputs" + describeInputs(*model_, next) +
                                " are refused at the current state: " + why);
  input_ = std::move(next);
  form_->restart();
  if (contacts_)  // a contact the new forces would pull off lets go here
    contacts_->update(form_->state(), t_, input_);
}

double Simulation::advanceTo(double t_out)
{
  if (!contacts_)
    return advanceSegment(t_out);
  if (!(t_out >= t_))
    throw std::invalid_argument("Simulation::advanceTo: time " + std::to_string(t_out) +
                                " s is before the current time " + std::to_string(t_) + " s");
  // From event to event: each zero of f or of a contact force ends a segment, met there, and the integration goes on
  // from the state it leaves.
  constexpr int kMaxEvents = 100000;
  for (int events = 0; t_ < t_out; ++events)
  {
    if (events == kMaxEvents)
      throw IntegrationError(model_->description().name + ": more than " + std::to_string(kMaxEvents) +
                             " one-sided constraint events before t = " + std::to_string(t_out) + " s");
    advanceSegment(t_out);
    State onto;
    if (std::any_of(events_found_.begin(), events_found_.end(), [](int e) { return e != 0; }))
      form_->load(contacts_->meet(form_->state(), t_, input_, events_found_), t_);  // the integrator restarts
    else if (contacts_->drifted(form_->state(), t_, input_, onto))
      form_->load(onto, t_);
  }
  return t_;
}

double Simulation::advanceSegment(double t_out)
{
  if (!(t_out >= t_))
    throw std::invalid_argument("Simulation::advanceTo: time " + std::to_string(t_out) +
                                " s is before the current time " + std::to_string(t_) + " s");
  std::fill(events_found_.begin(), events_found_.end(), 0);
  if (t_out == t_)
    return t_;
  // The time reached: t_out, or the first zero of the events before it. On an exception the form and t_ still hold
  // the last good state.
  const double t = form_->advance(t_, t_out, input_);
  // An integrator can carry the state smoothly out of the coordinates' domain (the spring pendulum through r = 0,
  // where no evaluation is singular but the polar description stops meaning what it says), or to where the equations
  // lose their precision: refuse that step with the same judgement as a state that is set (Model::stateViolation),
  // so that the held state is always one whose equations can be evaluated.
  const Eigen::VectorXd& end = form_->pending();
  std::string why = end.allFinite() ? model_->stateViolation(*workspace_, end.data(), end.data() + n_, t,
                                                             input_.applied.data(), input_.generalized.data())
                                    : std::string("non-finite state");
  State minimal;
  if (why.empty() && model_ != minimal_)
  {
    try
    {
      const Eigen::VectorXd guess = minimal_state_.position + (t - t_) * minimal_state_.velocity;
      minimal = minimalState(*minimal_, State{end.head(n_), end.segment(n_, n_)}, guess);
    }
    catch (const std::invalid_argument& e)
    {
      why = e.what();
    }
  }
  if (!why.empty())
  {
    form_->restart();
    throw IntegrationError(model_->description().name + ": the state left its domain between t = " +
                           std::to_string(t_) + " s and " + std::to_string(t) + " s: " + why);
  }
  form_->accept();
  t_ = t;
  if (model_ != minimal_)
    minimal_state_ = minimal;
  if (events_->count > 0)
    events_found_ = form_->eventsFound();
  return t_;
}

void Simulation::setEvents(EventFunctions events)
{
  if (contacts_)
    throw std::invalid_argument("Simulation::setEvents: " + model_->description().name +
                                " has one-sided constraints, whose events are the simulation's own");
  if (events.count < 0 || (events.count > 0 && !events.evaluate))
    throw std::invalid_argument("Simulation::setEvents: " + std::to_string(events.count) + " event functions, and " +
                                (events.evaluate ? "a" : "no") + " function for them");
  // The new form is made (and so judged) first: a refusal changes nothing.
  auto next_events = std::make_unique<EventFunctions>(std::move(events));
  std::unique_ptr<IntegrationForm> next = makeIntegrationForm(options_, *model_, *workspace_, *next_events);
  next->load(form_->state(), t_);
  next->setQuadratures(form_->work(), form_->action());
  form_ = std::move(next);
  events_ = std::move(next_events);
  events_found_.assign(static_cast<std::size_t>(events_->count), 0);
}

const std::vector<int>& Simulation::eventsFound() const
{
  return events_found_;
}

void Simulation::setState(const State& state)
{
  minimal_->checkState(state);
  const State integrated = integratedFrom(state);
  model_->checkState(integrated);
  // Under the inputs held, too: a force that is fine at one state can overflow Q at another (r F at large r).
  const std::string why = model_->stateViolation(*workspace_, integrated.position.data(), integrated.velocity.data(),
                                                 t_, input_.applied.data(), input_.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": under the inputs held, " + why);
  load(integrated);  // time, work and action go on
  minimal_state_ = state;
}

void Simulation::reset(const State& state)
{
  minimal_->checkState(state);
  const State integrated = integratedFrom(state);
  model_->checkState(integrated);
  form_->clear();
  t_ = 0.0;
  reconfiguration_work_ = work_before_ = action_before_ = 0.0;
  if (contacts_)
    contacts_->clear();
  input_ = model_->zeroInput();
  load(integrated);
  minimal_state_ = state;
}

}  // namespace lagrangian_sim
