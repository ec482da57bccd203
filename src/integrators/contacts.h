// One-sided constraints f_k(q) >= 0 (Model::unilateralConstraints) at a state: the multipliers that hold the active
// ones (in contact: f_k = 0, G_k q' = 0) at the acceleration level, and Newton's impact law for those that meet
// f_k = 0 from above. Frictionless throughout: every contact force and impulse is along G_k^T. Private to the core.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
/// The one-sided constraints' terms at (q, q') and the mass matrix there.
struct ContactTerms
{
  Eigen::VectorXd f;            ///< u
  Eigen::MatrixXd g;            ///< G = df/dq, u x n
  Eigen::VectorXd product;      ///< (d2f/dq2)[q', q']: f'' = G q'' + product
  Eigen::VectorXd restitution;  ///< e, u
  Eigen::MatrixXd mass;         ///< M, n x n
  Eigen::VectorXd free;         ///< q'' with no contact force, n
};
ContactTerms contactTerms(const Model& model, ModelWorkspace& workspace, const State& state, double t,
                          const Input& input);

/// The multipliers lambda (u entries, 0 for the inactive) that keep f_k'' = 0 for every active k, and q'' with their
/// forces G^T lambda: M q'' = Q - h + G_a^T lambda_a, G_a q'' + product_a = 0. Writes q'' into qdd (n entries).
Eigen::VectorXd holdContacts(const ContactTerms& terms, const std::vector<char>& active, double* qdd);

/// Newton's impact law on the constraints `hit` (their f at 0, moving into f < 0) with the active ones kept:
/// the impulses P >= 0 along G^T that give G_k q'+ = -e_k G_k q'- for each hit k and G_a q'+ = 0 for each active a.
/// Returns q'+ and writes the impulses (u entries, N s per unit of |grad f|).
Eigen::VectorXd impact(const ContactTerms& terms, const Eigen::VectorXd& velocity, const std::vector<char>& hit,
                       const std::vector<char>& active, Eigen::VectorXd& impulses);

/// q moved onto f_k = 0 for each k of `which`, and q' onto G_k q' = 0 for each: one Newton step each in M's metric
/// (the least kinetic-energy change), from the terms at (q, q').
Eigen::VectorXd ontoSurfaces(const ContactTerms& terms, const Eigen::VectorXd& q, const std::vector<char>& which);
Eigen::VectorXd alongSurfaces(const ContactTerms& terms, const Eigen::VectorXd& qd, const std::vector<char>& which);

}  // namespace lagrangian_sim
