// The implicit solver's linear algebra, shared by its evaluation (assembly of the Jacobian)
// and its Newton iteration (factorization): Eigen and SuiteSparse kept out of implicit_solver.h.
#pragma once

#include "sim/solvers/implicit/implicit_solver.h"
#include "sim/solvers/implicit/multigrid.h"

#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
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

// Eigen's UMFPACK wrapper keeps UMFPACK's statistics (Info) to itself; the flop counts of a
// factorization are read through this.
class UmfPackLU : public Eigen::UmfPackLU<Eigen::SparseMatrix<double>> {
public:
    double statistic(int index) const { return m_umfpackInfo(index); }
};

// What the multigrid hierarchy needs of the unknowns but λ (the grip's displacement): the
// disk each belongs to (numbered from 0 in order of first appearance) and the motions that
// the Jacobian barely resists, a column each: the x and y translations, the rigid rotation
// about the specimen's centre, and the "gear" mode, neighbours counter-rotating by ±1/R (a
// 2-colouring of the contact graph), which costs no energy wherever the graph is bipartite
// (the square lattices) and is held there by the regularization alone (an eigenvalue of 4.6e-10
// of the Jacobi-scaled Tako lattice's Jacobian, the next 8.7e-6). Without the gear mode GMRES
// took 67–136 iterations on the Tako lattices, growing with the size; with it, 12 at any size.
struct MultigridLayout {
    std::vector<std::int32_t> node;
    Eigen::MatrixXd modes;
};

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
    UmfPackLU lu;
    std::vector<int> analyzed_outer, analyzed_inner;  // the pattern of the last analysis
    // What the factorization in `lu` was of: the number of unknowns and the control row.
    std::int32_t factored_unknowns = -1, factored_contact = -1;
    bool factored_opening = false;
    // What a factorization costs in GMRES iterations (each a solve with L and U and a product
    // with the Jacobian), from UMFPACK's flop counts, and what GMRES has spent on the one in `lu`.
    double factorization_cost = 0.0, krylov_spent = 0.0;
    // Where `factored` is a large displacement-controlled Jacobian without softening contacts,
    // its approximate inverse is a multigrid hierarchy of its equilibrium rows instead of `lu`.
    // An LU of a planar contact network costs n^1.5 and its fill grows as n log n: on the Tako
    // lattice of 80,000 disks (240,000 unknowns) UMFPACK factored in 7.5 s, the hierarchy was
    // built in 1.25 s, and each solve took 12 GMRES iterations to 1e-10 at any size.
    bool multigrid = false;
    AggregationMultigrid hierarchy;
    Eigen::VectorXd grip_column;  // `factored`'s column of λ in the equilibrium rows
    std::unique_ptr<MultigridLayout> layout;  // made on the first hierarchy (ImplicitSolver)

    // M⁻¹ v for M = `factored`: an LU solve, or one multigrid cycle. Under displacement control
    // the control row is λ's unit row, so M = [K g; 0 1] and M⁻¹ v = [K⁻¹(v − g v_λ); v_λ].
    Eigen::VectorXd precondition(const Eigen::VectorXd& v) {
        if (!multigrid) return solve(v, false);
        const Eigen::Index lambda = v.size() - 1;
        Eigen::VectorXd out(v.size());
        out.head(lambda) = hierarchy.cycle(v.head(lambda) - v(lambda) * grip_column);
        out(lambda) = v(lambda);
        return out;
    }

    // Modified Newton's solve with the factored Jacobian: exact with the LU; with the
    // hierarchy, GMRES on `factored` to `tolerance` of the residual (a Newton correction needs
    // no more than the residual it leaves to be below the convergence test's).
    Eigen::VectorXd stale_solve(const Eigen::VectorXd& rhs, double tolerance) {
        if (!multigrid) return solve(rhs, false);
        Eigen::VectorXd x;
        preconditioned_gmres(factored, [&](const Eigen::VectorXd& v) { return precondition(v); }, rhs, x, multigrid_iterations, tolerance);
        return x;
    }
    static constexpr int multigrid_iterations = 40;

    // A solve with the factorization. UMFPACK's iterative refinement (residuals against the
    // factored matrix) is for the Jacobian it was factored from: for a stale factorization
    // (modified Newton) that matrix is itself out of date, and the refinement's two extra
    // solves and products would only sharpen the answer to the wrong system.
    Eigen::VectorXd solve(const Eigen::VectorXd& rhs, bool refine) {
        lu.umfpackControl()(UMFPACK_IRSTEP) = refine ? UMFPACK_DEFAULT_IRSTEP : 0;
        return lu.solve(rhs);
    }

    // GMRES on `current` (this iterate's Jacobian), right-preconditioned by the factorization in
    // `lu` of an earlier one, while what GMRES has spent on that factorization stays below the
    // cost of a new one (ski rental: once the rent would have bought it, buy), and at most
    // `max_iterations`; false where it does not converge then (the caller factors `current`),
    // or where the caller expects it to take more than that (`expected_iterations`).
    // A factorization that has grown stale fails or costs iterations, and so gets replaced.
    // Measured without the bound on the Akiyoshi irregular compression: 926 of 1,383 solves
    // failed after 28 iterations on average, each followed by the factorization all the same.
    bool krylov_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int max_iterations, double tolerance, std::int64_t expected_iterations) {
        const int budget = std::min(max_iterations, int(factorization_cost - krylov_spent));
        if (budget <= 0 || expected_iterations > budget) return false;
        const KrylovOutcome o = preconditioned_gmres(current, [&](const Eigen::VectorXd& v) { return precondition(v); }, b, x, budget, tolerance);
        krylov_spent += o.iterations;
        return o.converged;
    }

    // A solve with the factorization just made, refined by GMRES on the factored matrix itself
    // to the true residual's `tolerance` (at most refinement_iterations). These Jacobians are
    // ill-conditioned (a condition number of 5e16 measured on the Akiyoshi irregular packing:
    // counter-rotating "gear" modes of disks held by the regularization alone), and a plain
    // UMFPACK solve left relative residuals of 1e-4 to 1e-5: Newton then crept. On the Kimachi
    // random packing it took 960 factorizations with UMFPACK's refined solve, 75 with this one.
    // Where GMRES does not get there, UMFPACK's refined solve is taken: GMRES's unconverged
    // answer served Newton worse (once measured: the Akiyoshi irregular compression took 1,345
    // factorizations instead of 222).
    // With the hierarchy, GMRES gets multigrid_iterations, and where it does not converge in
    // them (the hierarchy is made for a positive definite matrix) `factored` is factored by LU.
    Eigen::VectorXd refined_solve(const Eigen::VectorXd& b, double tolerance) {
        constexpr int refinement_iterations = 10;
        Eigen::VectorXd x;
        if (preconditioned_gmres(factored, [&](const Eigen::VectorXd& v) { return precondition(v); }, b, x,
                                 multigrid ? multigrid_iterations : refinement_iterations, tolerance)
                .converged)
            return x;
        if (multigrid) {
            if (!factor_lu()) return x;
            return refined_solve(b, tolerance);
        }
        return solve(b, true);
    }

    bool factored_for(std::int32_t unknowns, bool opening, std::int32_t contact) const {
        return factored_unknowns == unknowns && factored_opening == opening && (!opening || factored_contact == contact);
    }

    std::int64_t lu_factorizations = 0, hierarchies = 0;  // made so far

    // Factors `current`, which becomes `factored`: by a multigrid hierarchy where `with_multigrid`
    // (and `layout` is made), else by LU.
    bool factorize(std::int32_t unknowns, bool opening, std::int32_t contact, bool with_multigrid) {
        factored_unknowns = -1;
        factored.swap(current);
        krylov_spent = 0.0;
        if (!(with_multigrid && build_hierarchy()) && !factor_lu()) return false;
        factored_unknowns = unknowns;
        factored_opening = opening;
        factored_contact = contact;
        return true;
    }

    bool build_hierarchy() {
        const Eigen::Index lambda = factored.rows() - 1;
        multigrid = hierarchy.build(factored, layout->node, layout->modes);
        if (!multigrid) return false;
        ++hierarchies;
        grip_column = factored.col(lambda).head(lambda);
        // A GMRES iteration is a cycle and a product with the Jacobian.
        factorization_cost = hierarchy.build_work() / (hierarchy.cycle_work() + double(factored.nonZeros()));
        return true;
    }

    bool factor_lu() {
        multigrid = false;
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
        ++lu_factorizations;
        if (lu.info() != Eigen::Success) return false;
        const double iteration_flops = 2.0 * (lu.statistic(UMFPACK_LNZ) + lu.statistic(UMFPACK_UNZ) + double(factored.nonZeros()));
        factorization_cost = lu.statistic(UMFPACK_FLOPS) / iteration_flops;
        return true;
    }
};

}  // namespace rockdem::sim
