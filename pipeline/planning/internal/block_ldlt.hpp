#pragma once

// A sparse symmetric indefinite LDL^T for the NMPC's KKT systems, with the inertia Ipopt needs.
//
// Why: the NMPC's KKT matrix (n + m about 250 to 600) is a chain of horizon stages. MUMPS
// (Debian 12's 5.5.1) spends most of a warm solve in per-call overhead, not in arithmetic:
// every factorisation and every back solve walks its whole data structure to size a
// save file (DMUMPS_COMPUTE_MEMORY_SAVE), and symbolic analysis runs once per solve.
//
// How: the rows are ordered by breadth-first levels of the matrix graph from a
// pseudo-peripheral node (George and Liu, "Computer Solution of Large Sparse Positive Definite
// Systems", 1981, §4.3). In that order every entry couples one level with itself or with the
// next, so grouping consecutive levels into blocks of at least `min_block` rows makes the
// matrix block tridiagonal: diagonal blocks D_i, couplings C_i (block i + 1 by block i). It is
// factorised as K = L diag(S_i) L^T, with S_0 = D_0, S_{i+1} = D_{i+1} - C_i S_i^-1 C_i^T and
// L_{i+1,i} = C_i S_i^-1, each S_i by LAPACK's Bunch-Kaufman dsytrf (1x1 and 2x2 pivots). By
// Sylvester's law of inertia the eigenvalue signs of K are those of the S_i, read off their D
// factors. Where a block S_i is singular (or nearly: a pivot tiny against the block's largest
// entry) although K need not be, it is merged with the next segment of levels and factorised
// again (a delayed pivot, as multifrontal solvers do); only the last block being singular
// makes K singular for Ipopt, which then regularises it.
//
// Storage is caller-owned (Ipopt's MA27 interface hands over plain arrays): the order, the
// factors and the pivots live in arrays whose sizes the functions below state.

#include <cstddef>

namespace pccbf::pipeline::internal {

/// The analysed order: `order[p]` is the row at position p; segment b holds positions
/// [segment_starts[b], segment_starts[b + 1]). Views into caller-owned arrays.
struct BlockOrder {
  int n = 0;
  int num_segments = 0;
  const int* order = nullptr;           ///< n entries, 0-based rows.
  const int* segment_starts = nullptr;  ///< num_segments + 1 entries.
};

/// Orders the n x n symmetric pattern of the `nnz` entries (rows[e], cols[e]) (indices from
/// `index_base`; either triangle, duplicates sum) and writes `order` (n entries) and
/// `segment_starts` (up to n + 1 entries). Returns the number of segments. Entries must be in
/// range.
int AnalyseBlockOrder(int n, int nnz, const int* rows, const int* cols, int index_base, int min_block, int* order,
                      int* segment_starts);

/// Doubles of storage a factorisation needs when no segments merge (a good first size).
std::size_t BlockLdltStorageSize(const BlockOrder& order);

/// Where FactorBlockLdlt writes: the blocks it used (consecutive segments, merged where a
/// block alone was singular or nearly so), the rows of each block coupled to the block before
/// it, the pivots and the dense factors. Caller-owned.
struct BlockLdltArrays {
  int* block_starts = nullptr;  ///< n + 1 entries.
  int* coupled_rows = nullptr;  ///< n entries: the leading rows of block b + 1 coupled to b.
  int* pivots = nullptr;        ///< n entries.
  double* storage = nullptr;
  std::size_t storage_capacity = 0;  ///< doubles at `storage`.
};

enum class BlockLdltStatus { kOk, kSingular, kNeedsStorage };

struct BlockLdltFactorisation {
  BlockLdltStatus status = BlockLdltStatus::kOk;
  int negative_eigenvalues = 0;
  int num_blocks = 0;
  std::size_t storage_needed = 0;  ///< With kNeedsStorage: a capacity to retry with.
};

/// Factorises the matrix of the entries (rows, cols, values), summed as in AnalyseBlockOrder.
BlockLdltFactorisation FactorBlockLdlt(const BlockOrder& order, int nnz, const int* rows, const int* cols,
                                       const double* values, int index_base, const BlockLdltArrays& out);

/// A finished factorisation, read-only.
struct BlockLdltFactors {
  int n = 0;
  int num_blocks = 0;
  const int* order = nullptr;
  const int* block_starts = nullptr;
  const int* coupled_rows = nullptr;
  const int* pivots = nullptr;
  const double* storage = nullptr;
};

/// The largest block of a factorisation, rows.
int LargestBlock(const BlockLdltFactors& factors);

/// Solves K x = rhs in place with a factorisation whose status was kOk.
void SolveBlockLdlt(const BlockLdltFactors& factors, double* rhs);

}  // namespace pccbf::pipeline::internal
