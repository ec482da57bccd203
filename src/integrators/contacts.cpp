#include "contacts.h"

namespace lagrangian_sim
{
namespace
{
// For the contact rows S of `which` and the first `kept` rows of C, and right sides for each (u entries, those of S
// read; kept entries): the multipliers y solving (B M^-1 B^T) y = r with B = [G_S; C_kept], the contacts' scattered
// into u entries (0 elsewhere), and the change M^-1 B^T y they make (n), the contacts' part of it M^-1 G_S^T y_S.
// Holding contacts, Newton's impacts and the projections onto the surfaces are each this one solve.
struct Correction
{
  Eigen::VectorXd multipliers;
  Eigen::VectorXd change;
  Eigen::VectorXd contact_force;  ///< G_S^T y_S
};
Correction correction(const ContactTerms& terms, const std::vector<char>& which, const Eigen::VectorXd& right_side,
                      int kept, const Eigen::VectorXd& kept_right_side)
{
  const int u = static_cast<int>(terms.f.size()), n = static_cast<int>(terms.mass.rows());
  Correction out{Eigen::VectorXd::Zero(u), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  std::vector<int> s;
  for (int k = 0; k < u; ++k)
    if (which[k])
      s.push_back(k);
  const auto contacts = static_cast<Eigen::Index>(s.size()), rows = contacts + kept;
  if (rows == 0)
    return out;
  Eigen::MatrixXd b(rows, n);
  Eigen::VectorXd r(rows);
  for (Eigen::Index i = 0; i < contacts; ++i)
  {
    b.row(i) = terms.g.row(s[i]);
    r[i] = right_side[s[i]];
  }
  b.bottomRows(kept) = terms.kept.topRows(kept);
  r.tail(kept) = kept_right_side.head(kept);
  const Eigen::MatrixXd m_inverse_bt = Eigen::LDLT<Eigen::MatrixXd>(terms.mass).solve(b.transpose());
  const Eigen::VectorXd y = (b * m_inverse_bt).ldlt().solve(r);
  for (Eigen::Index i = 0; i < contacts; ++i)
    out.multipliers[s[i]] = y[i];
  out.change = m_inverse_bt * y;
  out.contact_force = b.topRows(contacts).transpose() * y.head(contacts);
  return out;
}

int keptRows(const ContactTerms& terms)
{
  return static_cast<int>(terms.kept.rows());
}
}  // namespace

ContactTerms contactTerms(const Model& model, ModelWorkspace& workspace, const State& state, double t,
                          const Input& input)
{
  const int u = model.unilateralConstraintCount(), n = model.coordinateCount();
  const int m = model.constraintCount(), s = model.velocityConstraintCount();
  ContactTerms c;
  c.f.resize(u);
  c.product.resize(u);
  c.restitution.resize(u);
  Eigen::MatrixXd g_column_major(u, n);
  model.unilateralConstraints(workspace, state.position.data(), state.velocity.data(), c.f.data(),
                              g_column_major.data(), c.product.data(), c.restitution.data());
  c.g = g_column_major;
  const Dynamics d = model.dynamics(state, t, input);
  c.mass = d.mass_matrix;
  c.unforced = d.acceleration;
  c.holonomic = m;
  c.kept.resize(m + s, n);
  c.kept_rate.resize(m + s);
  c.kept_value.resize(m);
  c.kept_motion.resize(m + s);
  if (m > 0)
  {
    Eigen::MatrixXd g(m, n);
    Eigen::VectorXd rate(m);
    model.constraints(workspace, state.position.data(), state.velocity.data(), c.kept_value.data(), g.data(),
                      rate.data());
    c.kept.topRows(m) = g;
    c.kept_rate.head(m) = rate;
    c.kept_motion.head(m) = g * state.velocity;
  }
  if (s > 0)
  {
    Eigen::MatrixXd a(s, n);
    Eigen::VectorXd value(s), rate(s);
    model.velocityConstraints(workspace, state.position.data(), state.velocity.data(), t, value.data(), a.data(),
                              rate.data(), nullptr);
    c.kept.bottomRows(s) = a;
    c.kept_rate.tail(s) = rate;
    c.kept_motion.tail(s) = value;
  }
  c.free = c.unforced;
  if (m + s > 0)
    c.free += correction(c, std::vector<char>(static_cast<std::size_t>(u), 0), Eigen::VectorXd::Zero(u), m + s,
                         -(c.kept * c.unforced + c.kept_rate))
                  .change;
  return c;
}

Eigen::VectorXd holdContacts(const ContactTerms& terms, const std::vector<char>& active, double* qdd, double* force)
{
  const Correction held = correction(terms, active, -(terms.g * terms.unforced + terms.product), keptRows(terms),
                                     -(terms.kept * terms.unforced + terms.kept_rate));
  if (qdd)
    Eigen::Map<Eigen::VectorXd>(qdd, terms.unforced.size()) = terms.unforced + held.change;
  if (force)
    Eigen::Map<Eigen::VectorXd>(force, terms.unforced.size()) = held.contact_force;
  return held.multipliers;
}

Eigen::VectorXd impact(const ContactTerms& terms, const Eigen::VectorXd& velocity, const std::vector<char>& hit,
                       const std::vector<char>& active, Eigen::VectorXd& impulses)
{
  // The normal velocities' jumps: -(1 + e) v- for a hit, -v- for a contact, none for a kept constraint.
  const Eigen::VectorXd normal = terms.g * velocity;
  Eigen::VectorXd jump(normal.size());
  std::vector<char> involved(hit.size());
  for (Eigen::Index k = 0; k < normal.size(); ++k)
  {
    involved[k] = hit[k] || active[k];
    jump[k] = hit[k] ? -(1.0 + terms.restitution[k]) * normal[k] : -normal[k];
  }
  const Correction p = correction(terms, involved, jump, keptRows(terms), Eigen::VectorXd::Zero(keptRows(terms)));
  impulses = p.multipliers;
  return velocity + p.change;
}

Eigen::VectorXd ontoSurfaces(const ContactTerms& terms, const Eigen::VectorXd& q, const std::vector<char>& which)
{
  return q + correction(terms, which, -terms.f, terms.holonomic, -terms.kept_value).change;
}

Eigen::VectorXd alongSurfaces(const ContactTerms& terms, const Eigen::VectorXd& qd, const std::vector<char>& which)
{
  return qd + correction(terms, which, -(terms.g * qd), keptRows(terms), -terms.kept_motion).change;
}

}  // namespace lagrangian_sim
