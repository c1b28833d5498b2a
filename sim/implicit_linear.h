// The implicit solver's linear algebra, shared by its evaluation (assembly of the Jacobian)
// and its Newton iteration (factorization): Eigen and SuiteSparse kept out of implicit_solver.h.
#pragma once

#include "implicit_solver.h"

#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rockdem::sim {

inline constexpr int disk_dofs = 3;  // x, y, θ of a disk

struct KrylovOutcome {
    bool converged = false;
    int iterations = 0;
};

// GMRES on `matrix` x = b, right-preconditioned by `precondition` (v ↦ M⁻¹ v), from x = 0. With
// M a factorization of an earlier Jacobian, where a few contacts changed their tangent since
// (one sliding, another at its limit), matrix M⁻¹ is the identity plus a term of that low rank
// and GMRES converges in about as many iterations, each a solve and a product instead of a
// factorization. Converged once the true residual ‖b − matrix x‖ ≤ tolerance ‖b‖.
template <class Precondition>
KrylovOutcome preconditioned_gmres(const Eigen::SparseMatrix<double>& matrix, const Precondition& precondition, const Eigen::VectorXd& b,
                                   Eigen::VectorXd& x, int max_iterations, double tolerance) {
    const Eigen::Index n = b.size();
    const double norm = b.norm();
    x.setZero(n);
    if (norm == 0.0) return {true, 0};
    Eigen::MatrixXd basis(n, max_iterations + 1);
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(max_iterations + 1, max_iterations);
    Eigen::VectorXd cosine(max_iterations), sine(max_iterations), g = Eigen::VectorXd::Zero(max_iterations + 1);
    basis.col(0) = b / norm;
    g(0) = norm;
    int m = 0;
    while (m < max_iterations) {
        Eigen::VectorXd w = matrix * precondition(basis.col(m));
        for (int i = 0; i <= m; ++i) {  // modified Gram–Schmidt
            h(i, m) = w.dot(basis.col(i));
            w -= h(i, m) * basis.col(i);
        }
        const double subdiagonal = w.norm();
        for (int i = 0; i < m; ++i) {  // the earlier Givens rotations
            const double upper = h(i, m), lower = h(i + 1, m);
            h(i, m) = cosine(i) * upper + sine(i) * lower;
            h(i + 1, m) = -sine(i) * upper + cosine(i) * lower;
        }
        const double radius = std::hypot(h(m, m), subdiagonal);
        if (radius == 0.0) break;
        cosine(m) = h(m, m) / radius;
        sine(m) = subdiagonal / radius;
        h(m, m) = radius;
        g(m + 1) = -sine(m) * g(m);
        g(m) *= cosine(m);
        ++m;
        if (std::abs(g(m)) <= tolerance * norm || subdiagonal == 0.0) break;
        basis.col(m) = w / subdiagonal;
    }
    if (m == 0) return {false, 0};
    const Eigen::VectorXd y = h.topLeftCorner(m, m).triangularView<Eigen::Upper>().solve(g.head(m));
    x = precondition(basis.leftCols(m) * y);
    return {(b - matrix * x).norm() <= tolerance * norm, m};
}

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
    static constexpr Eigen::Index nested_dissection_unknowns = 100'000;
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::SparseMatrix<double> current;   // the Jacobian of the iterate last assembled
    Eigen::SparseMatrix<double> factored;  // the one factored in `lu` (which refers to it)
    Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
    std::vector<int> analyzed_outer, analyzed_inner;  // the pattern of the last analysis
    // What the factorization in `lu` was of: the number of unknowns and the control row.
    std::int32_t factored_unknowns = -1, factored_contact = -1;
    bool factored_opening = false;

    // A solve with the factorization. UMFPACK's iterative refinement (residuals against the
    // factored matrix) is for the Jacobian it was factored from: for a stale factorization
    // (modified Newton) that matrix is itself out of date, and the refinement's two extra
    // solves and products would only sharpen the answer to the wrong system.
    Eigen::VectorXd solve(const Eigen::VectorXd& rhs, bool refine) {
        lu.umfpackControl()(UMFPACK_IRSTEP) = refine ? UMFPACK_DEFAULT_IRSTEP : 0;
        return lu.solve(rhs);
    }

    // GMRES on `current` (this iterate's Jacobian), right-preconditioned by the factorization in
    // `lu` of an earlier one; false where it does not converge (the caller factors `current`).
    bool krylov_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int max_iterations, double tolerance) {
        return preconditioned_gmres(current, [&](const Eigen::VectorXd& v) { return solve(v, false); }, b, x, max_iterations, tolerance)
            .converged;
    }

    bool factored_for(std::int32_t unknowns, bool opening, std::int32_t contact) const {
        return factored_unknowns == unknowns && factored_opening == opening && (!opening || factored_contact == contact);
    }

    // Factors `current`, which becomes `factored`.
    bool factorize(std::int32_t unknowns, bool opening, std::int32_t contact) {
        factored_unknowns = -1;
        factored.swap(current);
        const auto* outer = factored.outerIndexPtr();
        const auto* inner = factored.innerIndexPtr();
        const std::size_t columns = std::size_t(factored.outerSize()) + 1, entries = std::size_t(factored.nonZeros());
        if (analyzed_outer.size() != columns || analyzed_inner.size() != entries || !std::equal(outer, outer + columns, analyzed_outer.begin()) ||
            !std::equal(inner, inner + entries, analyzed_inner.begin())) {
            // Nested dissection (METIS) for large systems: on the 200,000-disk Tako packing
            // (600,000 unknowns) it factored 9 % faster in 5 % less memory than AMD, on 80,000
            // disks 3–7 % faster. Smaller systems keep AMD, the ordering whose round-off the
            // exact tests were measured with.
            lu.umfpackControl()(UMFPACK_ORDERING) = factored.rows() >= nested_dissection_unknowns ? UMFPACK_ORDERING_METIS : UMFPACK_ORDERING_AMD;
            lu.analyzePattern(factored);
            analyzed_outer.assign(outer, outer + columns);
            analyzed_inner.assign(inner, inner + entries);
        }
        lu.factorize(factored);
        if (lu.info() != Eigen::Success) return false;
        factored_unknowns = unknowns;
        factored_opening = opening;
        factored_contact = contact;
        return true;
    }
};

}  // namespace rockdem::sim
