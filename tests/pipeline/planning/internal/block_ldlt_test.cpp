#include "pipeline/planning/internal/block_ldlt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace pccbf::pipeline::internal {
namespace {

// A sparse symmetric matrix as 1-based lower-triangle triplets, and the same matrix dense.
struct Sparse {
  int n = 0;
  std::vector<int> rows;
  std::vector<int> cols;
  std::vector<double> values;
  Eigen::MatrixXd dense;

  void Add(int r, int c, double v) {
    if (r < c) std::swap(r, c);
    rows.push_back(r + 1);
    cols.push_back(c + 1);
    values.push_back(v);
    dense(r, c) += v;
    if (r != c) dense(c, r) += v;
  }
};

// The KKT matrix [H J^T; J 0] of a random optimal control problem with `stages` stages of
// 3 states and 2 inputs, dynamics rows coupling consecutive stages, `extra` inequality rows
// (with slacks) per stage coupling a stage's state with the next one's, as Ipopt builds it
// for the NMPC. H is indefinite where `indefinite`.
Sparse RandomKkt(int stages, int extra, bool indefinite, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nx = 3;
  const int nu = 2;
  const int states = nx * (stages + 1);
  const int inputs = nu * stages;
  const int slacks = extra * stages;
  const int primal = states + inputs + slacks;
  const int duals = nx * stages + extra * stages;
  Sparse m;
  m.n = primal + duals;
  m.dense = Eigen::MatrixXd::Zero(m.n, m.n);
  auto x = [&](int k, int j) { return nx * k + j; };
  auto in = [&](int k, int j) { return states + nu * k + j; };
  auto s = [&](int k, int j) { return states + inputs + extra * k + j; };
  auto y = [&](int k, int j) { return primal + nx * k + j; };
  auto z = [&](int k, int j) { return primal + nx * stages + extra * k + j; };
  for (int k = 0; k <= stages; ++k) {
    for (int j = 0; j < nx; ++j) m.Add(x(k, j), x(k, j), indefinite ? u(*rng) : 1.0 + u(*rng) * u(*rng));
    m.Add(x(k, 1), x(k, 0), 0.3 * u(*rng));  // duplicates of an entry sum
    m.Add(x(k, 1), x(k, 0), 0.2 * u(*rng));
  }
  for (int k = 0; k < stages; ++k) {
    for (int j = 0; j < nu; ++j) m.Add(in(k, j), in(k, j), 1.0 + std::abs(u(*rng)));
    m.Add(in(k, 0), x(k, 2), u(*rng));
    for (int j = 0; j < nx; ++j) {
      m.Add(y(k, j), x(k + 1, j), 1.0);
      m.Add(y(k, j), x(k, j), -1.0);
      m.Add(y(k, j), in(k, j % nu), 0.1 * u(*rng));
    }
    m.Add(y(k, 0), x(k, 2), 0.1 * u(*rng));
    for (int j = 0; j < extra; ++j) {
      m.Add(s(k, j), s(k, j), 0.5 + std::abs(u(*rng)));
      m.Add(z(k, j), s(k, j), -1.0);
      m.Add(z(k, j), x(k, 0), u(*rng));
      m.Add(z(k, j), x(k, 1), u(*rng));
      m.Add(z(k, j), x(k + 1, 0), u(*rng));
      m.Add(z(k, j), x(k + 1, 1), u(*rng));
    }
  }
  return m;
}

struct Factored {
  std::vector<int> order;
  std::vector<int> segments;
  std::vector<int> block_starts;
  std::vector<int> coupled_rows;
  std::vector<int> pivots;
  std::vector<double> storage;
  BlockLdltFactorisation result;
  BlockLdltFactors factors;
};

Factored Factor(const Sparse& m, int min_block) {
  Factored f;
  f.order.resize(m.n);
  f.segments.resize(m.n + 1);
  const int nnz = static_cast<int>(m.values.size());
  const int segments =
      AnalyseBlockOrder(m.n, nnz, m.rows.data(), m.cols.data(), 1, min_block, f.order.data(), f.segments.data());
  const BlockOrder order{m.n, segments, f.order.data(), f.segments.data()};
  f.block_starts.resize(m.n + 1);
  f.coupled_rows.resize(m.n);
  f.pivots.resize(m.n);
  f.storage.resize(BlockLdltStorageSize(order));
  for (;;) {
    BlockLdltArrays out{f.block_starts.data(), f.coupled_rows.data(), f.pivots.data(), f.storage.data(),
                        f.storage.size()};
    f.result = FactorBlockLdlt(order, nnz, m.rows.data(), m.cols.data(), m.values.data(), 1, out);
    if (f.result.status != BlockLdltStatus::kNeedsStorage) break;
    EXPECT_GT(f.result.storage_needed, f.storage.size());
    f.storage.resize(f.result.storage_needed);
  }
  f.factors = {m.n,
               f.result.num_blocks,
               f.order.data(),
               f.block_starts.data(),
               f.coupled_rows.data(),
               f.pivots.data(),
               f.storage.data()};
  return f;
}

Eigen::VectorXd Solve(const Factored& f, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  SolveBlockLdlt(f.factors, x.data());
  return x;
}

int NegativeEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  return static_cast<int>((eig.array() < 0.0).count());
}

TEST(BlockLdlt, OrderIsBlockTridiagonal) {
  std::mt19937 rng(3);
  const Sparse m = RandomKkt(30, 4, false, &rng);
  const Factored f = Factor(m, 12);
  ASSERT_EQ(f.result.status, BlockLdltStatus::kOk);
  ASSERT_GT(f.result.num_blocks, 5);
  std::vector<int> block_of(m.n, -1);
  for (int b = 0; b < f.result.num_blocks; ++b) {
    for (int p = f.block_starts[b]; p < f.block_starts[b + 1]; ++p) block_of[f.order[p]] = b;
  }
  for (int v : block_of) ASSERT_GE(v, 0);  // a permutation
  for (std::size_t e = 0; e < m.rows.size(); ++e) {
    EXPECT_LE(std::abs(block_of[m.rows[e] - 1] - block_of[m.cols[e] - 1]), 1);
  }
  EXPECT_LT(LargestBlock(f.factors), 40);  // the chain gives small blocks
}

TEST(BlockLdlt, SolvesAndCountsNegativeEigenvaluesAsADenseSolver) {
  // Every factorisation it gives is right. It may call a nonsingular matrix singular where a
  // block stays singular after merging kMaxMergedRows rows (a row of multipliers whose
  // variables all lie in the next block): Ipopt then regularises; that must stay rare.
  std::mt19937 rng(7);
  int factorised = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    const bool indefinite = trial % 2 == 1;
    const Sparse m = RandomKkt(5 + trial, trial % 5, indefinite, &rng);
    const Factored f = Factor(m, 1 + trial % 16);
    if (f.result.status != BlockLdltStatus::kOk) continue;
    ++factorised;
    EXPECT_EQ(f.result.negative_eigenvalues, NegativeEigenvalues(m.dense)) << trial;
    const Eigen::VectorXd b = Eigen::VectorXd::Random(m.n);
    const Eigen::VectorXd x = Solve(f, b);
    EXPECT_LT((m.dense * x - b).norm(), 1e-9 * (1.0 + b.norm()) * (1.0 + m.dense.norm())) << trial;
  }
  EXPECT_GE(factorised, trials * 9 / 10);
}

TEST(BlockLdlt, DisconnectedPartsAndSingleRows) {
  Sparse m;
  m.n = 5;
  m.dense = Eigen::MatrixXd::Zero(5, 5);
  m.Add(0, 0, 2.0);
  m.Add(3, 0, 1.0);
  m.Add(3, 3, -1.0);
  m.Add(1, 1, -4.0);  // alone
  m.Add(2, 2, 3.0);
  m.Add(4, 2, 1.0);  // 4 has no diagonal entry
  const Factored f = Factor(m, 1);
  ASSERT_EQ(f.result.status, BlockLdltStatus::kOk);
  EXPECT_EQ(f.result.negative_eigenvalues, NegativeEigenvalues(m.dense));
  Eigen::VectorXd b(5);
  b << 1, 2, 3, 4, 5;
  const Eigen::VectorXd x = Solve(f, b);
  EXPECT_LT((m.dense * x - b).norm(), 1e-12);
}

TEST(BlockLdlt, ASingularMatrixIsReported) {
  Sparse m;
  m.n = 3;
  m.dense = Eigen::MatrixXd::Zero(3, 3);
  m.Add(0, 0, 1.0);
  m.Add(1, 0, 1.0);
  m.Add(1, 1, 1.0);  // rows 0 and 1 equal
  m.Add(2, 1, 1.0);
  m.Add(2, 0, 1.0);
  EXPECT_EQ(Factor(m, 1).result.status, BlockLdltStatus::kSingular);
  EXPECT_EQ(Factor(m, 3).result.status, BlockLdltStatus::kSingular);
}

}  // namespace
}  // namespace pccbf::pipeline::internal
