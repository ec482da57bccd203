#include "contact_set.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lagrangian_sim
{
ContactSet::ContactSet(const Model& model, ModelWorkspace& workspace)
    : model_(model),
      workspace_(workspace),
      n_(model.coordinateCount()),
      u_(model.unilateralConstraintCount()),
      active_(static_cast<std::size_t>(u_), 0)
{
}

bool ContactSet::anyActive() const
{
  return std::find(active_.begin(), active_.end(), 1) != active_.end();
}

const ContactTerms& ContactSet::terms(double t, const double* q, const double* qd, const Input& input)
{
  const Eigen::Map<const Eigen::VectorXd> position(q, n_), velocity(qd, n_);
  if (cached_ && t == cached_t_ && cached_x_.head(n_) == position && cached_x_.tail(n_) == velocity &&
      cached_input_.applied == input.applied && cached_input_.generalized == input.generalized)
    return terms_;
  terms_ = contactTerms(model_, workspace_, State{position, velocity}, t, input);
  cached_ = true;
  cached_t_ = t;
  cached_x_.resize(2 * n_);
  cached_x_ << position, velocity;
  cached_input_ = input;
  return terms_;
}

bool ContactSet::hold(double t, const double* q, const double* qd, const Input& input, double* qdd, double* force)
{
  if (!anyActive())
    return false;
  holdContacts(terms(t, q, qd, input), active_, qdd, force);
  return true;
}

void ContactSet::events(double t, const double* q, const double* qd, const Input& input, double* g)
{
  if (!anyActive())  // f alone: no forces to find
  {
    model_.unilateralConstraints(workspace_, q, qd, g, nullptr, nullptr, nullptr);
    return;
  }
  const ContactTerms& c = terms(t, q, qd, input);
  Eigen::VectorXd qdd(n_);
  const Eigen::VectorXd lambda = holdContacts(c, active_, qdd.data());
  for (int k = 0; k < u_; ++k)
    g[k] = active_[k] ? lambda[k] : c.f[k];
}

int ContactSet::pointMovedMost(const ContactTerms& c, const Eigen::VectorXd& q, double t, int k) const
{
  // Each point's displacement along the constraint force's direction in q, by a difference of the points' positions
  // (exact enough to rank them, and the same for particles, bodies and a tree's links).
  const Eigen::VectorXd direction = c.mass.ldlt().solve(c.g.row(k).transpose());
  const double h = 1e-6 * std::max(1.0, q.norm()) / std::max(direction.norm(), 1e-300);
  const std::vector<Eigen::Vector3d> here = model_.pointsInWorld(q, t),
                                     moved = model_.pointsInWorld(q + h * direction, t);
  int best = -1;
  double most = -1.0;
  for (std::size_t i = 0; i < here.size(); ++i)
    if (const double by = (moved[i] - here[i]).norm(); by > most)
      most = by, best = static_cast<int>(i);
  return best;
}

double ContactSet::drift(const ContactTerms& c, const State& s, int k) const
{
  double scale = 1.0;
  for (int j = 0; j < n_; ++j)
    scale = std::max(scale, std::abs(s.position[j]));
  return std::max(std::abs(c.f[k]) / scale, std::abs(c.g.row(k).dot(s.velocity)) / std::max(1.0, s.velocity.norm()));
}

void ContactSet::update(const State& state, double t, const Input& input)
{
  const ContactTerms& c = terms(t, state.position.data(), state.velocity.data(), input);
  for (int k = 0; k < u_; ++k)
    active_[k] = drift(c, state, k) <= Simulation::kContactDrift;
  settle(state, t, input);
}

void ContactSet::settle(const State& state, double t, const Input& input)
{
  const ContactTerms& c = terms(t, state.position.data(), state.velocity.data(), input);
  // Of those on their surfaces at rest, the ones whose force would pull let go, one at a time (the others' forces
  // change with each); the rest push.
  for (bool changed = true; changed;)
  {
    changed = false;
    Eigen::VectorXd qdd(n_);
    const Eigen::VectorXd lambda = holdContacts(c, active_, qdd.data());
    for (int k = 0; k < u_ && !changed; ++k)
      if (active_[k] && !(lambda[k] > 0.0))
        active_[k] = 0, changed = true;
  }
}

State ContactSet::meet(const State& state, double t, const Input& input, const std::vector<int>& found)
{
  State s = state;
  const ContactTerms c = terms(t, s.position.data(), s.velocity.data(), input);
  const SystemDescription& d = model_.description();
  std::vector<char> hit(static_cast<std::size_t>(u_), 0);
  for (int k = 0; k < u_; ++k)
  {
    if (found[k] == 0)
      continue;
    if (active_[k])
    {
      active_[k] = 0;  // its force reached zero: it lets go
      log_.push_back(
          {t, d.unilateral_constraints[k].name, "release", 0.0, 0.0, s, pointMovedMost(c, s.position, t, k)});
    }
    else if (c.g.row(k).dot(s.velocity) < 0.0)
      hit[k] = 1;
  }
  if (std::find(hit.begin(), hit.end(), 1) == hit.end())
  {
    settle(s, t, input);
    return s;
  }
  const double before = 0.5 * s.velocity.dot(c.mass * s.velocity);
  Eigen::VectorXd impulses;
  Eigen::VectorXd velocity = impact(c, s.velocity, hit, active_, impulses);
  // A sequence of impacts that converges ends in contact at its limit (the rule of Simulation::kRestTime): the
  // flights that would follow, each e times the last under the normal acceleration a here, sum to
  // 2 v+ / (|a| (1 - e)).
  std::vector<char> rest = active_, resting(static_cast<std::size_t>(u_), 0);
  std::vector<double> limit(static_cast<std::size_t>(u_), t);
  for (int k = 0; k < u_; ++k)
  {
    if (!hit[k])
      continue;
    const double away = c.g.row(k).dot(velocity), back = c.g.row(k).dot(c.free) + c.product[k];
    const double e = c.restitution[k], remaining = e == 0.0 ? 0.0 : 2.0 * away / (-back * (1.0 - e));
    if (e == 0.0 || (back < 0.0 && e < 1.0 && remaining <= Simulation::kRestTime))
    {
      rest[k] = resting[k] = 1;
      limit[k] = t + remaining;
    }
  }
  if (std::find(resting.begin(), resting.end(), 1) != resting.end())
  {
    Eigen::VectorXd more;
    velocity = impact(c, velocity, std::vector<char>(static_cast<std::size_t>(u_), 0), rest, more);
    impulses += more;
  }
  const double after = 0.5 * velocity.dot(c.mass * velocity);
  losses_ += before - after;
  const std::size_t first = log_.size();
  for (int k = 0; k < u_; ++k)
    if (hit[k])
      log_.push_back({limit[k], d.unilateral_constraints[k].name, resting[k] ? "contact" : "impact", impulses[k],
                      before - after, State{}, pointMovedMost(c, s.position, t, k)});
  s.velocity = velocity;
  // Onto f = 0 of those hit, where the root finding left them to within its tolerance: a flight that starts a hair
  // below the surface and ends below it within the integrator's first step would show it no zero.
  std::vector<char> touching = active_;
  for (int k = 0; k < u_; ++k)
    touching[k] = touching[k] || hit[k];
  s.position = ontoSurfaces(c, s.position, touching);
  for (std::size_t i = first; i < log_.size(); ++i)
    log_[i].state = s;
  for (int k = 0; k < u_; ++k)
    active_[k] = active_[k] || resting[k];
  settle(s, t, input);  // a resting one that would pull lets go
  return s;
}

bool ContactSet::drifted(const State& state, double t, const Input& input, State& onto)
{
  // Only once the drift is past kContactDrift: each projection moves the state across the energy's level set by what
  // it corrects (m g times a height, say), and the integration's own drift is far below the tolerance of a contact.
  if (!anyActive())
    return false;
  const ContactTerms& c = terms(t, state.position.data(), state.velocity.data(), input);
  bool past = false;
  for (int k = 0; k < u_; ++k)
    past = past || (active_[k] && drift(c, state, k) > Simulation::kContactDrift);
  if (!past)
    return false;
  onto = State{ontoSurfaces(c, state.position, active_), alongSurfaces(c, state.velocity, active_)};
  return true;
}

void ContactSet::forces(const State& state, double t, const Input& input, Eigen::VectorXd& values,
                        Eigen::VectorXd& forces) const
{
  const ContactTerms c = contactTerms(model_, workspace_, state, t, input);
  Eigen::VectorXd qdd(n_);
  const Eigen::VectorXd lambda = holdContacts(c, active_, qdd.data());
  values = c.f;
  forces.resize(u_);
  model_.unilateralConstraintForces(workspace_, state.position.data(), lambda.data(), forces.data());
}

std::vector<ContactEvent> ContactSet::take()
{
  std::vector<ContactEvent> out;
  out.swap(log_);
  return out;
}

void ContactSet::clear()
{
  log_.clear();
  losses_ = 0.0;
}

void ContactSet::carry(ContactSet& previous)
{
  log_ = std::move(previous.log_);
  losses_ = previous.losses_;
}

}  // namespace lagrangian_sim
