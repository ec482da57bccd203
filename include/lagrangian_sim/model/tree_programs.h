// The programs of the one evaluator (CompiledModel) for a kinematic tree, traced from its recursions on a tape
// (tape.h, kinematic_tree.h) instead of compiled from an expanded symbolic L: M column by column from Newton-Euler
// with unit accelerations (each column only the links the joint moves), h from one Newton-Euler pass, T and U link
// by link, and every derivative (p = dL/dq', dL/dq, dM/dq, ...) taken on the tape. The same layout as a symbolic
// system's (compiled_model.h), so that every integrator, formulation and analysis runs a tree unchanged. Plain C++.
#pragma once

#include <memory>

#include "lagrangian_sim/model/compiled_model.h"
#include "lagrangian_sim/model/kinematic_tree.h"

namespace lagrangian_sim
{
/// The tree's system: its programs, described by `description` (describeTree's, or a front end's own: a system
/// file's). Validates the tree first (KinematicTree::validate); every coordinate's domain is the real line.
CompiledSystem compileTree(const KinematicTree& tree, SystemDescription description);

/// A tree's description of itself: a coordinate per joint, a body per link, at rest at q = 0 by default.
SystemDescription describeTree(const KinematicTree& tree);

/// The tree's system with its own description, as a model.
std::shared_ptr<const CompiledModel> treeModel(const KinematicTree& tree);

}  // namespace lagrangian_sim
