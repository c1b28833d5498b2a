// Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996), the preconditioner
// of the implicit solver's large systems. A sparse LU of a planar contact network costs
// n^1.5 and its fill takes gigabytes at 600,000 unknowns; one cycle of this costs a few
// products with the matrix, and GMRES needs about as many cycles at any size where the
// near-nullspace is right (13 measured from 45,000 to 240,000 unknowns on Tako lattices).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>

#include <cstdint>
#include <vector>

namespace rockdem::sim {

class AggregationMultigrid {
public:
    // Builds the hierarchy for `matrix`'s leading block of node.size() unknowns (the rest are
    // not its business: the implicit solver's control row). They are grouped into nodes (node[u], numbered
    // from 0: a disk's x, y, θ), and `modes` are its near-nullspace, a column each: the
    // motions that the matrix (almost) does not resist, which smoothing cannot reduce and the
    // coarse levels must therefore represent. False where the matrix has a zero diagonal.
    bool build(const Eigen::SparseMatrix<double>& matrix, const std::vector<std::int32_t>& node, const Eigen::MatrixXd& modes);

    // One V-cycle for matrix x = b from x = 0: a fixed linear approximation of the inverse.
    Eigen::VectorXd cycle(const Eigen::VectorXd& b) const;

    // What one cycle and the build cost, in multiply-adds, to weigh a rebuild against cycles.
    double cycle_work() const { return cycle_work_; }
    double build_work() const { return build_work_; }
    std::size_t levels() const { return levels_.size() + 1; }

private:
    using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
    struct Level {
        RowMatrix matrix;
        Eigen::VectorXd inverse_diagonal;
        double spectral_radius = 0.0;  // of D⁻¹A, the range the Chebyshev smoother damps
        RowMatrix prolongation;  // its transpose restricts
    };
    void smooth(const Level& level, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool from_zero) const;
    Eigen::VectorXd cycle_from(std::size_t level, const Eigen::VectorXd& b) const;

    Eigen::VectorXd scaling_;  // |diag|^-½: the levels see the Jacobi-scaled matrix, free of units
    std::vector<Level> levels_;
    Eigen::SparseMatrix<double> coarsest_;
    Eigen::UmfPackLU<Eigen::SparseMatrix<double>> coarsest_lu_;
    double cycle_work_ = 0.0, build_work_ = 0.0;
};

}  // namespace rockdem::sim
