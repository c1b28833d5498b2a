// The implicit solver's linear algebra, shared by its evaluation (assembly of the Jacobian)
// and its Newton iteration (factorization): Eigen and SuiteSparse kept out of implicit_solver.h.
#pragma once

#include "implicit_solver.h"

#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace rockdem::sim {

inline constexpr int disk_dofs = 3;  // x, y, θ of a disk

// UMFPACK (SuiteSparse) sparse LU: the Jacobian is not symmetric (the shear yield depends on
// the normal stress, the control row replaces the grip's equation) and is indefinite past the
// peak, which rules out Cholesky and LDLᵀ. Measured on this machine against Eigen's SparseLU
// (COLAMD) and KLU: 2–3× faster than SparseLU on Jacobians of the Kimachi lattice (3,700 and
// 60,000 unknowns), and KLU took 3.4× as long over the hexagonal lattice's whole test.
//
// The symbolic analysis (ordering, elimination tree) is redone only where the pattern changed:
// a contact made or lost, the control switched, an entry that became zero (a broken bond).
// Zeros are left out rather than kept for a fixed pattern: they change the ordering and so
// the round-off of every solve.
struct ImplicitSolver::Linear {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::SparseMatrix<double> jacobian;
    Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
    std::vector<int> analyzed_outer, analyzed_inner;  // the pattern of the last analysis
    // What the factorization in `lu` was of: the number of unknowns and the control row.
    std::int32_t factored_unknowns = -1, factored_contact = -1;
    bool factored_opening = false;

    bool factored_for(std::int32_t unknowns, bool opening, std::int32_t contact) const {
        return factored_unknowns == unknowns && factored_opening == opening && (!opening || factored_contact == contact);
    }

    bool factorize(std::int32_t unknowns, bool opening, std::int32_t contact) {
        factored_unknowns = -1;
        const auto* outer = jacobian.outerIndexPtr();
        const auto* inner = jacobian.innerIndexPtr();
        const std::size_t columns = std::size_t(jacobian.outerSize()) + 1, entries = std::size_t(jacobian.nonZeros());
        if (analyzed_outer.size() != columns || analyzed_inner.size() != entries || !std::equal(outer, outer + columns, analyzed_outer.begin()) ||
            !std::equal(inner, inner + entries, analyzed_inner.begin())) {
            lu.analyzePattern(jacobian);
            analyzed_outer.assign(outer, outer + columns);
            analyzed_inner.assign(inner, inner + entries);
        }
        lu.factorize(jacobian);
        if (lu.info() != Eigen::Success) return false;
        factored_unknowns = unknowns;
        factored_opening = opening;
        factored_contact = contact;
        return true;
    }
};

}  // namespace rockdem::sim
