// Smoothed-aggregation AMG (sim/solvers/implicit/multigrid.h) on a 2-D Dirichlet Laplacian: a V-cycle is a fixed
// symmetric operator, CG preconditioned by it reaches the direct solution fast; small systems are solved by LU.
#include "sim/solvers/implicit/multigrid.h"

#include <Eigen/SparseCholesky>
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <utility>
#include <vector>

using namespace rockdem::sim;

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// The 5-point Laplacian on m × m nodes (× 1e9, like stiffnesses) and `extra` rows coupled to unknown 0 (a control row).
Sparse laplacian(int m, int extra = 0) {
    std::vector<Eigen::Triplet<double>> t;
    const auto id = [m](int i, int j) { return i * m + j; };
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            t.emplace_back(id(i, j), id(i, j), 4e9);
            if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1e9);
            if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1e9);
            if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1e9);
            if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1e9);
        }
    for (int e = m * m; e < m * m + extra; ++e) t.insert(t.end(), {{e, e, 1.0}, {e, 0, 5.0}, {0, e, 5.0}});
    Sparse a(m * m + extra, m * m + extra);
    a.setFromTriplets(t.begin(), t.end());
    return a;
}

// One unknown a node, the constants as the near-nullspace.
bool build(AggregationMultigrid& amg, const Sparse& a, Eigen::Index n) {
    std::vector<std::int32_t> node(static_cast<std::size_t>(n));
    std::iota(node.begin(), node.end(), 0);
    return amg.build(a, node, Eigen::MatrixXd::Ones(n, 1));
}

// Conjugate gradients to |r| ≤ 1e-10 |b|, preconditioned by `m`; the number of iterations.
int cg(const Sparse& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& m) {
    x.setZero(b.size());
    Eigen::VectorXd r = b, p = m(r);
    double rz = r.dot(p);
    for (int k = 1; k <= 2000; ++k) {
        const Eigen::VectorXd ap = a * p;
        const double alpha = rz / p.dot(ap);
        x += alpha * p;
        r -= alpha * ap;
        if (r.norm() <= 1e-10 * b.norm()) return k;
        const Eigen::VectorXd z = m(r);
        const double next = r.dot(z);
        p = z + (next / std::exchange(rz, next)) * p;
    }
    return -1;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// 4900 unknowns (above the 2000 solved by LU) need a hierarchy; PCG must match the LDLᵀ solution and beat plain CG.
TEST_CASE("AMG-preconditioned CG converges to the direct solution in few iterations") {
    const Sparse a = laplacian(70);
    AggregationMultigrid amg;
    REQUIRE(build(amg, a, a.rows()));
    CHECK(amg.levels() >= 2);
    CHECK(amg.cycle_work() > 6.0 * double(a.nonZeros()));  // 3 + 3 Chebyshev products with A, and more
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), -1e3, 2e3).array().sin();
    const Eigen::VectorXd direct = Eigen::SimplicialLDLT<Sparse>(a).solve(b);
    Eigen::VectorXd x, plain_x;  // CG preconditioned by a cycle, and by nothing
    const int with_amg = cg(a, b, x, [&](const Eigen::VectorXd& r) { return amg.cycle(r); });
    const int plain = cg(a, b, plain_x, [](const Eigen::VectorXd& r) { return r; });
    REQUIRE(with_amg > 0);
    CHECK((x - direct).norm() <= 1e-8 * direct.norm());
    CHECK(with_amg <= 30);
    CHECK(with_amg * 4 < plain);
}

// CG needs a fixed symmetric preconditioner: the cycle is linear (M(2u + v) = 2Mu + Mv) and u·Mv = v·Mu.
TEST_CASE("a V-cycle is a fixed symmetric linear operator") {
    const Sparse a = laplacian(60);
    AggregationMultigrid amg;
    REQUIRE(build(amg, a, a.rows()));
    const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(a.rows(), 0.0, 500.0).array().cos();
    const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(a.rows(), 3.0, 900.0).array().sin();
    const Eigen::VectorXd mu = amg.cycle(u), mv = amg.cycle(v);
    CHECK((amg.cycle(2.0 * u + v) - (2.0 * mu + mv)).norm() <= 1e-12 * mu.norm());
    CHECK(u.dot(mv) == doctest::Approx(v.dot(mu)).epsilon(1e-9));
    CHECK(u.dot(mu) > 0.0);  // positive definite
    CHECK(amg.cycle(u) == mu);  // the same bits each time
}

// Up to 2000 unknowns a cycle is the exact solve of the leading block (rows beyond node.size() ignored) by LU.
TEST_CASE("a small system's leading block is solved directly") {
    const Sparse a = laplacian(20, 1);
    const Eigen::Index n = 400;
    AggregationMultigrid amg;
    REQUIRE(build(amg, a, n));
    CHECK(amg.levels() == 1);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    CHECK((Sparse(a.topLeftCorner(n, n)) * amg.cycle(b) - b).norm() <= 1e-12 * b.norm());
}

// A zero (or non-finite) diagonal has no Jacobi scaling: build says no.
TEST_CASE("build refuses a matrix with a zero diagonal") {
    Sparse a = laplacian(10);
    a.coeffRef(17, 17) = 0.0;
    AggregationMultigrid amg;
    CHECK_FALSE(build(amg, a, a.rows()));
    a.coeffRef(17, 17) = NAN;
    CHECK_FALSE(build(amg, a, a.rows()));
}

TEST_SUITE_END();
