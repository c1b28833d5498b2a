// The implicit solver's linear algebra, shared by its evaluation (assembly of the Jacobian)
// and its Newton iteration (factorization): Eigen kept out of implicit_solver.h.
#pragma once

#include "implicit_solver.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <vector>

namespace rockdem::sim {

inline constexpr int disk_dofs = 3;  // x, y, θ of a disk

// Eigen's supernodal SparseLU with COLAMD ordering: the Jacobian is not symmetric (the shear
// yield depends on the normal stress, the control row replaces the grip's equation) and is
// indefinite past the peak, which rules out Cholesky and LDLᵀ; the pattern of a 2-D contact
// network factors with little fill.
struct ImplicitSolver::Linear {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::SparseMatrix<double> jacobian;
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
};

}  // namespace rockdem::sim
