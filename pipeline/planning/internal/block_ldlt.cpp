#include "pipeline/planning/internal/block_ldlt.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work, const int* lwork,
             int* info);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info);
}

namespace pccbf::pipeline::internal {
namespace {

using MatrixMap = Eigen::Map<Eigen::MatrixXd>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd>;

// A pivot of the last block this small in its row-scaled block counts as zero.
constexpr double kSingularPivotRatio = 1e-13;

// The symmetric adjacency of the pattern, without the diagonal, each row sorted and unique.
struct Graph {
  std::vector<int> offsets;
  std::vector<int> neighbours;
  int Degree(int v) const { return offsets[v + 1] - offsets[v]; }
};

Graph MakeGraph(int n, int nnz, const int* rows, const int* cols, int base) {
  std::vector<std::vector<int>> adjacent(n);
  for (int e = 0; e < nnz; ++e) {
    const int r = rows[e] - base;
    const int c = cols[e] - base;
    if (r == c) continue;
    adjacent[r].push_back(c);
    adjacent[c].push_back(r);
  }
  Graph g;
  g.offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) {
    std::vector<int>& a = adjacent[v];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    g.offsets[v + 1] = g.offsets[v] + static_cast<int>(a.size());
    g.neighbours.insert(g.neighbours.end(), a.begin(), a.end());
  }
  return g;
}

// Breadth-first levels from `root` over the unvisited part of the graph: appends the visit
// order to `out` and returns the first index of each level in `out` (plus the end).
std::vector<int> Levels(const Graph& g, int root, std::vector<int>* mark, int stamp, std::vector<int>* out) {
  std::vector<int> level_starts;
  const std::size_t first = out->size();
  out->push_back(root);
  (*mark)[root] = stamp;
  std::size_t begin = first;
  while (begin < out->size()) {
    const std::size_t end = out->size();
    level_starts.push_back(static_cast<int>(begin));
    for (std::size_t i = begin; i < end; ++i) {
      const int v = (*out)[i];
      for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const int w = g.neighbours[e];
        if ((*mark)[w] == stamp) continue;
        (*mark)[w] = stamp;
        out->push_back(w);
      }
    }
    begin = end;
  }
  level_starts.push_back(static_cast<int>(out->size()));
  return level_starts;
}

// The node of smallest degree (then index) among out[from, to).
int MinDegreeNode(const Graph& g, const std::vector<int>& nodes, int from, int to) {
  int best = nodes[from];
  for (int i = from + 1; i < to; ++i) {
    const int v = nodes[i];
    if (g.Degree(v) < g.Degree(best) || (g.Degree(v) == g.Degree(best) && v < best)) best = v;
  }
  return best;
}

// The inertia of a dsytrf 'L' factor's D; false when a pivot is not above `tiny`.
bool CountNegativePivots(const MatrixMap& f, const int* ipiv, double tiny, int* negatives) {
  const int n = static_cast<int>(f.rows());
  for (int k = 0; k < n; ++k) {
    if (ipiv[k] > 0) {
      const double d = f(k, k);
      if (!(std::abs(d) > tiny)) return false;
      *negatives += d < 0.0;
      continue;
    }
    const double a = f(k, k);
    const double b = f(k + 1, k);
    const double c = f(k + 1, k + 1);
    const double det = a * c - b * b;
    if (!(std::abs(det) > tiny * (std::abs(a) + std::abs(b) + std::abs(c)))) return false;
    *negatives += det < 0.0 ? 1 : (a + c < 0.0 ? 2 : 0);
    ++k;
  }
  return true;
}

}  // namespace

int AnalyseBlockOrder(int n, int nnz, const int* rows, const int* cols, int index_base, int min_block, int* order,
                      int* starts) {
  const Graph g = MakeGraph(n, nnz, rows, cols, index_base);
  std::vector<int> visited(n, 0);
  std::vector<int> probe_mark(n, 0);
  std::vector<int> sequence;
  sequence.reserve(n);
  std::vector<int> level_bounds;  // starts of every level in `sequence`, all components
  int stamp = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (visited[seed] != 0) continue;
    // The component's nodes, to pick a start of minimum degree.
    std::vector<int> component;
    Levels(g, seed, &visited, 1, &component);
    int root = MinDegreeNode(g, component, 0, static_cast<int>(component.size()));
    // George-Liu: move to a node of least degree in the last level while the depth grows.
    std::vector<int> probe;
    std::vector<int> levels = Levels(g, root, &probe_mark, ++stamp, &probe);
    for (;;) {
      const int depth = static_cast<int>(levels.size()) - 1;
      const int candidate = MinDegreeNode(g, probe, levels[depth - 1], levels[depth]);
      std::vector<int> candidate_probe;
      std::vector<int> candidate_levels = Levels(g, candidate, &probe_mark, ++stamp, &candidate_probe);
      if (static_cast<int>(candidate_levels.size()) - 1 <= depth) break;
      root = candidate;
      probe = std::move(candidate_probe);
      levels = std::move(candidate_levels);
    }
    const int offset = static_cast<int>(sequence.size());
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) level_bounds.push_back(offset + levels[l]);
    sequence.insert(sequence.end(), probe.begin(), probe.end());
  }
  level_bounds.push_back(n);

  std::copy(sequence.begin(), sequence.end(), order);
  int num_blocks = 0;
  starts[0] = 0;
  int block_begin = 0;
  for (std::size_t l = 1; l < level_bounds.size(); ++l) {
    if (level_bounds[l] - block_begin >= min_block || level_bounds[l] == n) {
      block_begin = level_bounds[l];
      starts[++num_blocks] = block_begin;
    }
  }
  return num_blocks;
}

namespace {

// Doubles of one block's factor: its scaled dsytrf factor, then its scaling.
std::size_t FactorSize(std::size_t rows) { return rows * rows + rows; }

}  // namespace

std::size_t BlockLdltStorageSize(const BlockOrder& order) {
  std::size_t total = 0;
  for (int b = 0; b < order.num_segments; ++b) {
    const std::size_t size = order.segment_starts[b + 1] - order.segment_starts[b];
    const std::size_t next = b + 1 < order.num_segments ? order.segment_starts[b + 2] - order.segment_starts[b + 1] : 0;
    total += FactorSize(size) + 2 * size * next;
  }
  return total;
}

namespace {

// The lower triangle in position space, by row: entries (q <= p) of row p.
struct PositionRows {
  std::vector<int> offsets;
  std::vector<int> columns;
  std::vector<double> values;
};

PositionRows ToPositions(const BlockOrder& order, int nnz, const int* rows, const int* cols, const double* values,
                         int base) {
  std::vector<int> position(order.n);
  for (int p = 0; p < order.n; ++p) position[order.order[p]] = p;
  PositionRows m;
  m.offsets.assign(order.n + 1, 0);
  for (int e = 0; e < nnz; ++e) {
    ++m.offsets[1 + std::max(position[rows[e] - base], position[cols[e] - base])];
  }
  for (int p = 0; p < order.n; ++p) m.offsets[p + 1] += m.offsets[p];
  m.columns.resize(nnz);
  m.values.resize(nnz);
  std::vector<int> fill(m.offsets.begin(), m.offsets.end() - 1);
  for (int e = 0; e < nnz; ++e) {
    const int p = position[rows[e] - base];
    const int q = position[cols[e] - base];
    const int slot = fill[std::max(p, q)]++;
    m.columns[slot] = std::min(p, q);
    m.values[slot] = values[e];
  }
  return m;
}

// The symmetric block of positions [s, e), both triangles.
void AssembleBlock(const PositionRows& m, int s, int e, MatrixMap* block) {
  block->setZero();
  for (int p = s; p < e; ++p) {
    for (int i = m.offsets[p]; i < m.offsets[p + 1]; ++i) {
      const int q = m.columns[i];
      if (q < s) continue;
      (*block)(p - s, q - s) += m.values[i];
      if (p != q) (*block)(q - s, p - s) += m.values[i];
    }
  }
}

// The coupling of rows [e, e2) with columns [s, e).
void AssembleCoupling(const PositionRows& m, int s, int e, int e2, MatrixMap* coupling) {
  coupling->setZero();
  for (int p = e; p < e2; ++p) {
    for (int i = m.offsets[p]; i < m.offsets[p + 1]; ++i) {
      const int q = m.columns[i];
      if (q >= s && q < e) (*coupling)(p - e, q - s) += m.values[i];
    }
  }
}

// A merged block stops growing here: a breakdown that spreads this far comes from a matrix that
// is singular (or nearly) as a whole, and a dense block of all of it would cost O(n^3) to learn so.
constexpr int kMaxMergedRows = 64;

// A block whose smallest pivot is below this (row-scaled) takes in the next
// segment (its error would grow by the inverse); only the last block is then singular, below
// kSingularPivotRatio.
constexpr double kMergePivotRatio = 1e-10;

}  // namespace

BlockLdltFactorisation FactorBlockLdlt(const BlockOrder& order, int nnz, const int* rows, const int* cols,
                                       const double* values, int index_base, const BlockLdltArrays& out) {
  const PositionRows m = ToPositions(order, nnz, rows, cols, values, index_base);
  const int n = order.n;
  BlockLdltFactorisation result;
  // Storage ran out at `need` doubles: ask for room for the rest too.
  const auto short_of_storage = [&](std::size_t need) {
    result.status = BlockLdltStatus::kNeedsStorage;
    result.storage_needed = std::max(2 * out.storage_capacity, need + BlockLdltStorageSize(order));
    return result;
  };
  std::vector<double> work;
  std::size_t offset = 0;
  // The block before: its start, size and where its C and X are.
  int prev_size = 0;
  int prev_coupled = 0;
  std::size_t prev_c = 0;
  std::size_t prev_x = 0;
  int segment = 0;
  for (int s = 0; s < n;) {
    int e = order.segment_starts[segment + 1];
    int negatives = 0;
    for (;;) {
      const int b = e - s;
      const std::size_t need = offset + FactorSize(b);
      if (need > out.storage_capacity) return short_of_storage(need);
      MatrixMap block(out.storage + offset, b, b);
      AssembleBlock(m, s, e, &block);
      if (prev_size > 0) {
        const ConstMatrixMap c(out.storage + prev_c, prev_coupled, prev_size);
        const ConstMatrixMap x(out.storage + prev_x, prev_size, prev_coupled);
        block.topLeftCorner(prev_coupled, prev_coupled).noalias() -= c * x;
      }
      // Each row scaled to a largest entry of about 1, so that pivots compare with their own
      // rows (KKT rows of multipliers are many orders below those of the variables).
      Eigen::Map<Eigen::VectorXd> scaling(out.storage + offset + static_cast<std::size_t>(b) * b, b);
      scaling = block.cwiseAbs().rowwise().maxCoeff();
      const bool zero_row = scaling.minCoeff() == 0.0;
      scaling = scaling.cwiseSqrt().cwiseInverse();
      if (!zero_row) block = scaling.asDiagonal() * block * scaling.asDiagonal();
      const int lwork = 32 * b;
      work.resize(lwork);
      int info = 0;
      if (!zero_row) dsytrf_("L", &b, block.data(), &b, out.pivots + s, work.data(), &lwork, &info);
      const bool last = e == n || order.segment_starts[segment + 2] - s > kMaxMergedRows;
      negatives = 0;
      if (!zero_row && info == 0 &&
          CountNegativePivots(block, out.pivots + s, last ? kSingularPivotRatio : kMergePivotRatio, &negatives)) {
        break;
      }
      if (last) {
        result.status = BlockLdltStatus::kSingular;
        return result;
      }
      e = order.segment_starts[++segment + 1];
    }
    const int b = e - s;
    result.negative_eigenvalues += negatives;
    out.block_starts[result.num_blocks] = s;
    const int e2 = e < n ? order.segment_starts[segment + 2] : e;
    const int coupled = e2 - e;
    out.coupled_rows[result.num_blocks] = coupled;
    ++result.num_blocks;
    const std::size_t c_offset = offset + FactorSize(b);
    const std::size_t x_offset = c_offset + static_cast<std::size_t>(coupled) * b;
    const std::size_t end = x_offset + static_cast<std::size_t>(b) * coupled;
    if (end > out.storage_capacity) return short_of_storage(end);
    if (coupled > 0) {
      MatrixMap c(out.storage + c_offset, coupled, b);
      AssembleCoupling(m, s, e, e2, &c);
      MatrixMap x(out.storage + x_offset, b, coupled);
      const Eigen::Map<const Eigen::VectorXd> scaling(out.storage + offset + static_cast<std::size_t>(b) * b, b);
      x = scaling.asDiagonal() * c.transpose();
      int info = 0;
      dsytrs_("L", &b, &coupled, out.storage + offset, &b, out.pivots + s, x.data(), &b, &info);
      x = scaling.asDiagonal() * x;
    }
    prev_size = b;
    prev_coupled = coupled;
    prev_c = c_offset;
    prev_x = x_offset;
    offset = end;
    s = e;
    ++segment;
  }
  out.block_starts[result.num_blocks] = n;
  return result;
}

int LargestBlock(const BlockLdltFactors& f) {
  int largest = 0;
  for (int b = 0; b < f.num_blocks; ++b) largest = std::max(largest, f.block_starts[b + 1] - f.block_starts[b]);
  return largest;
}

void SolveBlockLdlt(const BlockLdltFactors& f, double* rhs) {
  Eigen::VectorXd z(f.n);
  for (int p = 0; p < f.n; ++p) z[p] = rhs[f.order[p]];
  std::vector<std::size_t> x_offsets(f.num_blocks);
  const int one = 1;
  int info = 0;
  std::size_t offset = 0;
  for (int b = 0; b < f.num_blocks; ++b) {
    const int s = f.block_starts[b];
    const int size = f.block_starts[b + 1] - s;
    const int coupled = f.coupled_rows[b];
    const Eigen::Map<const Eigen::VectorXd> scaling(f.storage + offset + static_cast<std::size_t>(size) * size, size);
    z.segment(s, size).array() *= scaling.array();
    dsytrs_("L", &size, &one, f.storage + offset, &size, f.pivots + s, z.data() + s, &size, &info);
    z.segment(s, size).array() *= scaling.array();
    const std::size_t c_offset = offset + FactorSize(size);
    x_offsets[b] = c_offset + static_cast<std::size_t>(coupled) * size;
    if (coupled > 0) {
      const ConstMatrixMap c(f.storage + c_offset, coupled, size);
      z.segment(s + size, coupled).noalias() -= c * z.segment(s, size);
    }
    offset = x_offsets[b] + static_cast<std::size_t>(size) * coupled;
  }
  for (int b = f.num_blocks - 2; b >= 0; --b) {
    const int s = f.block_starts[b];
    const int size = f.block_starts[b + 1] - s;
    const int coupled = f.coupled_rows[b];
    if (coupled == 0) continue;
    const ConstMatrixMap x(f.storage + x_offsets[b], size, coupled);
    z.segment(s, size).noalias() -= x * z.segment(s + size, coupled);
  }
  for (int p = 0; p < f.n; ++p) rhs[f.order[p]] = z[p];
}

}  // namespace pccbf::pipeline::internal
