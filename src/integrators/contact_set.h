// The one-sided constraints of a running simulation: which are in contact, the event functions that locate their
// impacts and releases, q'' under the contacts' forces, and what each event does to the state (Newton's impacts, the
// Zeno rule, releases), with the events' log and the energy the impacts took. Simulation drives it: it owns the time
// and the form, and loads each state this returns. Private to the core.
#pragma once

#include <vector>

#include "contacts.h"
#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
class ContactSet
{
public:
  /// Over `model`'s one-sided constraints, evaluated in `workspace` (both outlive this).
  ContactSet(const Model& model, ModelWorkspace& workspace);
  int count() const { return u_; }
  /// In contact, each (Model::unilateralConstraints' order).
  const std::vector<char>& active() const { return active_; }
  bool anyActive() const;

  /// q'' under the active contacts' forces (and the kept constraints'), into qdd, and the contacts' generalised force,
  /// into force (n entries each; either may be null); false, writing nothing, when none is active.
  bool hold(double t, const double* q, const double* qd, const Input& input, double* qdd, double* force);
  /// Each one's event function at (t, q, q'): f while apart, its contact force while in contact.
  void events(double t, const double* q, const double* qd, const Input& input, double* g);

  /// The contacts of `state` found afresh: each on f = 0 and at rest on it to within Simulation::kContactDrift (a
  /// state the driver leaves as it is: a new input or a set state moves nothing), and pushing.
  void update(const State& state, double t, const Input& input);
  /// The zeros `found` at t met: releases, impacts and contacts logged, and the state they leave.
  State meet(const State& state, double t, const Input& input, const std::vector<int>& found);
  /// Whether the contacts' f or G q' drifted past Simulation::kContactDrift at `state`; if so `onto` is the state put
  /// back onto them.
  bool drifted(const State& state, double t, const Input& input, State& onto);

  /// f and the contacts' physical forces (Model::unilateralConstraintForces; 0 for those apart) at `state`.
  void forces(const State& state, double t, const Input& input, Eigen::VectorXd& values, Eigen::VectorXd& forces) const;

  double losses() const { return losses_; }
  /// The events since the last call, in time order, and forgets them.
  std::vector<ContactEvent> take();
  /// No events logged and no losses (a reset).
  void clear();
  /// The log and the losses of `previous` go on here (a reconfiguration's new set).
  void carry(ContactSet& previous);

private:
  /// The active ones less those whose force would pull at `state`, one at a time.
  void settle(const State& state, double t, const Input& input);
  /// The terms at (t, q, q') under `input`, evaluated once for the right side's and the events' calls at one state.
  const ContactTerms& terms(double t, const double* q, const double* qd, const Input& input);
  /// ContactEvent::point of constraint k at q: the point whose position moves most along M^-1 G_k^T.
  int pointMovedMost(const ContactTerms& terms, const Eigen::VectorXd& q, double t, int k) const;
  /// How far constraint k is off its surface or moving off it at `state`: the larger of |f_k| and |G_k q'|, each
  /// relative to its scale (the coordinates', the velocity's).
  double drift(const ContactTerms& terms, const State& state, int k) const;

  const Model& model_;
  ModelWorkspace& workspace_;
  const int n_, u_;
  std::vector<char> active_;
  double losses_ = 0.0;
  std::vector<ContactEvent> log_;
  // terms(): the last evaluation and where it was made.
  ContactTerms terms_;
  bool cached_ = false;
  double cached_t_ = 0.0;
  Eigen::VectorXd cached_x_;
  Input cached_input_;
};

}  // namespace lagrangian_sim
