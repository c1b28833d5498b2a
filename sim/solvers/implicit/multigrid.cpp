#include "sim/solvers/implicit/multigrid.h"

#include <algorithm>
#include <cmath>

namespace rockdem::sim {

namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Below this many unknowns a level is solved by sparse LU: a further level would cost about
// as much as the LU it saves.
constexpr Eigen::Index coarsest_unknowns_at_most = 2000;
constexpr std::size_t most_levels = 12;
// Chebyshev smoothing damps D⁻¹A's spectrum over [ρ/30, 1.1 ρ] (ρ by power iteration, which
// falls short of the true radius, hence the 10 %), in a polynomial of this degree.
constexpr int chebyshev_degree = 3;
constexpr double chebyshev_lower_fraction = 1.0 / 30.0, chebyshev_upper_margin = 1.1;
constexpr int power_iterations = 15;

// Multiply-adds of the product a b: each entry (i, k) of a meets row k of b.
double product_work(const RowMatrix& a, const RowMatrix& b) {
    double work = 0.0;
    for (Eigen::Index i = 0; i < a.outerSize(); ++i)
        for (RowMatrix::InnerIterator e(a, i); e; ++e) work += double(b.outerIndexPtr()[e.index() + 1] - b.outerIndexPtr()[e.index()]);
    return work;
}

// Greedy aggregation of the nodes' graph (an edge wherever two nodes' unknowns are coupled):
// first every node none of whose neighbours is taken makes an aggregate with them, then what
// is left joins a neighbouring aggregate, then whatever is still left (no neighbours) stands
// alone. Node order throughout, so the same matrix gives the same aggregates.
std::vector<std::int32_t> aggregate(const RowMatrix& a, const std::vector<std::int32_t>& node, std::int32_t nodes, std::int32_t& aggregates) {
    std::vector<std::vector<std::int32_t>> neighbours{std::size_t(nodes)};
    for (Eigen::Index u = 0; u < a.outerSize(); ++u)
        for (RowMatrix::InnerIterator e(a, u); e; ++e)
            if (node[std::size_t(u)] != node[std::size_t(e.index())]) neighbours[std::size_t(node[std::size_t(u)])].push_back(node[std::size_t(e.index())]);
    for (auto& list : neighbours) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    std::vector<std::int32_t> of(std::size_t(nodes), -1);
    aggregates = 0;
    for (std::int32_t i = 0; i < nodes; ++i) {
        const auto& list = neighbours[std::size_t(i)];
        if (of[std::size_t(i)] >= 0 || std::any_of(list.begin(), list.end(), [&](std::int32_t k) { return of[std::size_t(k)] >= 0; })) continue;
        of[std::size_t(i)] = aggregates;
        for (std::int32_t k : list) of[std::size_t(k)] = aggregates;
        ++aggregates;
    }
    std::vector<std::int32_t> joined = of;
    for (std::int32_t i = 0; i < nodes; ++i) {
        if (of[std::size_t(i)] >= 0) continue;
        for (std::int32_t k : neighbours[std::size_t(i)])
            if (of[std::size_t(k)] >= 0) {
                joined[std::size_t(i)] = of[std::size_t(k)];
                break;
            }
    }
    for (std::int32_t& a_of : joined)
        if (a_of < 0) a_of = aggregates++;
    return joined;
}

// Row i of a times weight(i), in place (Eigen's diagonal product copies the weights per row).
void scale_rows(RowMatrix& a, const Eigen::VectorXd& weight) {
    for (Eigen::Index i = 0; i < a.outerSize(); ++i)
        for (RowMatrix::InnerIterator e(a, i); e; ++e) e.valueRef() *= weight(i);
}

// ρ(D⁻¹A) by power iteration from a fixed start, so that the same matrix gives the same bits.
double spectral_radius(const RowMatrix& a, const Eigen::VectorXd& inverse_diagonal) {
    Eigen::VectorXd v(a.rows());
    for (Eigen::Index u = 0; u < v.size(); ++u) v(u) = 0.5 + double((std::uint64_t(u) * 2654435761u) % 1000u) / 1000.0;
    double radius = 0.0;
    for (int k = 0; k < power_iterations; ++k) {
        v /= v.norm();
        const Eigen::VectorXd w = inverse_diagonal.cwiseProduct(a * v);
        radius = w.norm();
        if (!(radius > 0.0)) return 0.0;
        v = w;
    }
    return radius;
}

// Each aggregate's unknowns, in order: aggregate g's are members[start[g] … start[g + 1]).
struct AggregateMembers {
    std::vector<Eigen::Index> start, members;
};
AggregateMembers members_of(const std::vector<std::int32_t>& of, const std::vector<std::int32_t>& level_node, Eigen::Index rows,
                            std::int32_t aggregates) {
    AggregateMembers m{std::vector<Eigen::Index>(std::size_t(aggregates) + 1, 0), std::vector<Eigen::Index>(std::size_t(rows))};
    for (Eigen::Index u = 0; u < rows; ++u) ++m.start[std::size_t(of[std::size_t(level_node[std::size_t(u)])]) + 1];
    for (std::size_t k = 1; k < m.start.size(); ++k) m.start[k] += m.start[k - 1];
    std::vector<Eigen::Index> fill(m.start.begin(), m.start.end() - 1);
    for (Eigen::Index u = 0; u < rows; ++u) m.members[std::size_t(fill[std::size_t(of[std::size_t(level_node[std::size_t(u)])])]++)] = u;
    return m;
}

// The tentative prolongation: on each aggregate, an orthonormal basis of the modes `b`
// restricted to it (Gram–Schmidt, twice; a mode the others already span is dropped), and the
// coarse modes the coefficients of the restricted modes in that basis.
struct Tentative {
    std::vector<Eigen::Triplet<double>> prolongation;
    std::vector<Eigen::VectorXd> coarse_rows;
    std::vector<std::int32_t> coarse_node;  // the aggregate of each coarse unknown
};
Tentative tentative_prolongation(const Eigen::MatrixXd& b, const AggregateMembers& m) {
    Tentative t;
    for (std::int32_t g = 0; g + 1 < std::int32_t(m.start.size()); ++g) {
        const Eigen::Index first = m.start[std::size_t(g)], count = m.start[std::size_t(g) + 1] - first;
        Eigen::MatrixXd local(count, b.cols());
        for (Eigen::Index r = 0; r < count; ++r) local.row(r) = b.row(m.members[std::size_t(first + r)]);
        Eigen::MatrixXd basis(count, 0);
        for (Eigen::Index mode = 0; mode < local.cols(); ++mode) {
            Eigen::VectorXd v = local.col(mode);
            const double before = v.norm();
            for (int pass = 0; pass < 2; ++pass)
                for (Eigen::Index q = 0; q < basis.cols(); ++q) v -= basis.col(q).dot(v) * basis.col(q);
            if (!(v.norm() > 1e-10 * before)) continue;
            basis.conservativeResize(Eigen::NoChange, basis.cols() + 1);
            basis.col(basis.cols() - 1) = v / v.norm();
        }
        for (Eigen::Index q = 0; q < basis.cols(); ++q) {
            const auto column = std::int32_t(t.coarse_rows.size());
            for (Eigen::Index r = 0; r < count; ++r) t.prolongation.emplace_back(m.members[std::size_t(first + r)], column, basis(r, q));
            t.coarse_rows.push_back(local.transpose() * basis.col(q));
            t.coarse_node.push_back(g);
        }
    }
    return t;
}

}  // namespace

bool AggregationMultigrid::build(const Eigen::SparseMatrix<double>& matrix, const std::vector<std::int32_t>& node, const Eigen::MatrixXd& modes) {
    levels_.clear();
    levels_.reserve(most_levels);  // a reallocation would copy every level
    cycle_work_ = build_work_ = 0.0;
    const auto n = Eigen::Index(node.size());
    scaling_.resize(n);
    for (Eigen::Index u = 0; u < n; ++u) {
        const double diagonal = std::abs(matrix.coeff(u, u));
        if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return false;
        scaling_(u) = 1.0 / std::sqrt(diagonal);
    }
    RowMatrix a = matrix.topLeftCorner(n, n);
    for (Eigen::Index u = 0; u < n; ++u)
        for (RowMatrix::InnerIterator e(a, u); e; ++e) e.valueRef() *= scaling_(u) * scaling_(e.index());
    Eigen::MatrixXd b = scaling_.cwiseInverse().asDiagonal() * modes;
    std::vector<std::int32_t> level_node = node;
    std::int32_t nodes = n > 0 ? *std::max_element(node.begin(), node.end()) + 1 : 0;
    while (a.rows() > coarsest_unknowns_at_most && levels_.size() < most_levels) {
        Level& level = levels_.emplace_back();  // in place: Eigen's sparse matrices have no move
        level.inverse_diagonal = a.diagonal().cwiseInverse();
        if (!level.inverse_diagonal.allFinite()) return false;
        level.spectral_radius = spectral_radius(a, level.inverse_diagonal);
        if (!(level.spectral_radius > 0.0)) return false;
        std::int32_t aggregates = 0;
        const std::vector<std::int32_t> of = aggregate(a, level_node, nodes, aggregates);
        Tentative tentative = tentative_prolongation(b, members_of(of, level_node, a.rows(), aggregates));
        const auto coarse = Eigen::Index(tentative.coarse_rows.size());
        if (coarse >= a.rows()) {  // nothing to gain: solve this level directly
            levels_.pop_back();
            break;
        }
        RowMatrix p0(a.rows(), coarse);
        p0.setFromTriplets(tentative.prolongation.begin(), tentative.prolongation.end());
        // Smoothing the prolongation by one damped Jacobi step, (I − ω D⁻¹A) P₀ with ω = 4/(3ρ),
        // makes the coarse functions low in energy; Galerkin's RAP makes the coarse matrix.
        RowMatrix jacobi_ap0 = a * p0;
        scale_rows(jacobi_ap0, (-4.0 / (3.0 * level.spectral_radius)) * level.inverse_diagonal);
        level.prolongation = p0 + jacobi_ap0;
        const RowMatrix restriction = level.prolongation.transpose();
        const RowMatrix ap = a * level.prolongation;
        build_work_ += product_work(a, p0) + 2.0 * product_work(a, level.prolongation) + product_work(restriction, ap);
        RowMatrix next = restriction * ap;
        b.resize(coarse, modes.cols());
        for (Eigen::Index r = 0; r < coarse; ++r) b.row(r) = tentative.coarse_rows[std::size_t(r)].transpose();
        // A cycle's products on this level: 2 × degree with A (the smoothers' residuals and the
        // restricted one), one with P and one with R.
        cycle_work_ += double(2 * chebyshev_degree) * double(a.nonZeros()) + 2.0 * double(level.prolongation.nonZeros());
        level.matrix.swap(a);
        a.swap(next);
        level_node = std::move(tentative.coarse_node);
        nodes = aggregates;
    }
    // The coarsest LU (at most coarsest_unknowns_at_most unknowns) is left out of the work:
    // measured, it is a few per cent of a cycle's.
    coarsest_ = a;
    coarsest_lu_.compute(coarsest_);
    return coarsest_lu_.info() == Eigen::Success;
}

void AggregationMultigrid::smooth(const Level& level, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool from_zero) const {
    const double upper = chebyshev_upper_margin * level.spectral_radius, lower = chebyshev_lower_fraction * upper;
    const double centre = 0.5 * (upper + lower), half_width = 0.5 * (upper - lower), sigma = centre / half_width;
    double rho = 1.0 / sigma;
    Eigen::VectorXd residual = level.inverse_diagonal.cwiseProduct(from_zero ? b : Eigen::VectorXd(b - level.matrix * x));
    if (from_zero) x.setZero(b.size());
    Eigen::VectorXd direction = residual / centre;
    for (int k = 0; k < chebyshev_degree; ++k) {
        x += direction;
        if (k == chebyshev_degree - 1) break;
        residual = level.inverse_diagonal.cwiseProduct(b - level.matrix * x);
        const double next_rho = 1.0 / (2.0 * sigma - rho);
        direction = next_rho * rho * direction + (2.0 * next_rho / half_width) * residual;
        rho = next_rho;
    }
}

Eigen::VectorXd AggregationMultigrid::cycle_from(std::size_t index, const Eigen::VectorXd& b) const {
    if (index == levels_.size()) return coarsest_lu_.solve(b);
    const Level& level = levels_[index];
    Eigen::VectorXd x;
    smooth(level, b, x, true);
    x += level.prolongation * cycle_from(index + 1, level.prolongation.transpose() * (b - level.matrix * x));
    smooth(level, b, x, false);
    return x;
}

Eigen::VectorXd AggregationMultigrid::cycle(const Eigen::VectorXd& b) const {
    return scaling_.cwiseProduct(cycle_from(0, scaling_.cwiseProduct(b)));
}

}  // namespace rockdem::sim
