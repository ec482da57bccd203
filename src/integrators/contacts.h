// One-sided constraints f_k(q) >= 0 (Model::unilateralConstraints) at a state: the multipliers that hold the active
// ones (in contact: f_k = 0, G_k q' = 0) at the acceleration level, and Newton's impact law for those that meet
// f_k = 0 from above, with the model's kept constraints (holonomic f = 0 and velocity A q' + a0 = 0, the rows
// C = [G; A]) held throughout. Frictionless: every contact force and impulse is along G_k^T. Private to the core.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
/// The one-sided constraints' terms at (q, q'), the kept constraints' and the mass matrix there.
struct ContactTerms
{
  Eigen::VectorXd f;            ///< u
  Eigen::MatrixXd g;            ///< G = df/dq, u x n
  Eigen::VectorXd product;      ///< (d2f/dq2)[q', q']: f'' = G q'' + product
  Eigen::VectorXd restitution;  ///< e, u
  Eigen::MatrixXd mass;         ///< M, n x n
  Eigen::VectorXd free;         ///< q'' with the kept constraints held and no contact force, n
  Eigen::VectorXd unforced;     ///< M^-1 (Q - h): q'' with no constraint force at all, n
  int holonomic = 0;            ///< m: the first m rows of `kept` are holonomic
  Eigen::MatrixXd kept;         ///< C, (m + s) x n
  Eigen::VectorXd kept_rate;    ///< C q'' + kept_rate = 0 along the motion
  Eigen::VectorXd kept_value;   ///< f of the holonomic ones (m)
  Eigen::VectorXd kept_motion;  ///< G q' and A q' + a0 (m + s)
};
ContactTerms contactTerms(const Model& model, ModelWorkspace& workspace, const State& state, double t,
                          const Input& input);

/// The multipliers lambda (u entries, 0 for the inactive) that keep f_k'' = 0 for every active k with the kept
/// constraints held, and q'' under all their forces. Writes q'' into qdd (n entries, or null) and the contacts' force
/// G_a^T lambda_a into force (n entries, or null).
Eigen::VectorXd holdContacts(const ContactTerms& terms, const std::vector<char>& active, double* qdd,
                             double* force = nullptr);

/// Newton's impact law on the constraints `hit` (their f at 0, moving into f < 0) with the active ones and the kept
/// constraints kept: the impulses P >= 0 along G^T that give G_k q'+ = -e_k G_k q'- for each hit k, G_a q'+ = 0 for
/// each active a, and C q'+ = C q'-. Returns q'+ and writes the impulses (u entries, N s per unit of |grad f|).
Eigen::VectorXd impact(const ContactTerms& terms, const Eigen::VectorXd& velocity, const std::vector<char>& hit,
                       const std::vector<char>& active, Eigen::VectorXd& impulses);

/// q moved onto f_k = 0 for each k of `which` (and the kept holonomic constraints onto theirs), and q' onto G_k q' = 0
/// for each (and C q' + a0 = 0): one Newton step each in M's metric (the least kinetic-energy change), from the terms
/// at (q, q').
Eigen::VectorXd ontoSurfaces(const ContactTerms& terms, const Eigen::VectorXd& q, const std::vector<char>& which);
Eigen::VectorXd alongSurfaces(const ContactTerms& terms, const Eigen::VectorXd& qd, const std::vector<char>& which);

}  // namespace lagrangian_sim
