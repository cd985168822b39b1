#include "pipeline/planning/internal/ipopt_block_ldlt.hpp"

#include <coin/HSLLoader.h>

#include <algorithm>
#include <mutex>

#include "pipeline/planning/internal/block_ldlt.hpp"

namespace pccbf::pipeline::internal {
namespace {

// MA27's INFO(1) codes that Ipopt reads (IpMa27TSolverInterface.cpp).
constexpr ipfint kOk = 0;
constexpr ipfint kIndexOutOfRange = 1;
constexpr ipfint kIwTooSmall = -3;
constexpr ipfint kATooSmall = -4;
constexpr ipfint kSingular = -5;

// IKEEP (3n ints, kept from analysis to factorisation): the order, then the segment starts.
// IW (kept from a factorisation to its solves): a header, then the order, the block starts,
// the coupled rows and the pivots. A: the matrix values (NZ of them), then the factors.
enum IwHeader { kIwValuesCount, kIwBlocks, kIwHeaderSize };

ipfint IwSize(ipfint n) { return kIwHeaderSize + 4 * n + 1; }

int* IwOrder(ipfint* iw) { return iw + kIwHeaderSize; }

BlockLdltFactors FactorsInIw(ipfint n, const ipfint* iw, const double* a) {
  BlockLdltFactors f;
  f.n = n;
  f.num_blocks = iw[kIwBlocks];
  f.order = iw + kIwHeaderSize;
  f.block_starts = f.order + n;
  f.coupled_rows = f.block_starts + n + 1;
  f.pivots = f.coupled_rows + n;
  f.storage = a + iw[kIwValuesCount];
  return f;
}

void ClearInfo(ipfint* info) { std::fill(info, info + 20, 0); }

void Ma27Defaults(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

void Ma27Analyse(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint*, ipfint*, ipfint* ikeep, ipfint*,
                 ipfint* nsteps, ipfint*, ipfint*, double*, ipfint* info, double* ops) {
  ClearInfo(info);
  *ops = 0.0;
  for (ipfint e = 0; e < *nz; ++e) {
    if (irn[e] < 1 || irn[e] > *n || icn[e] < 1 || icn[e] > *n) {
      info[0] = kIndexOutOfRange;
      return;
    }
  }
  *nsteps = AnalyseBlockOrder(*n, *nz, irn, icn, 1, kMinBlockRows, ikeep, ikeep + *n);
  const BlockOrder order{*n, *nsteps, ikeep, ikeep + *n};
  info[4] = *nz + static_cast<ipfint>(BlockLdltStorageSize(order));  // NRLNEC
  info[5] = IwSize(*n);                                              // NIRNEC
}

void Ma27Factor(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, double* a, ipfint* la, ipfint* iw,
                ipfint* liw, ipfint* ikeep, ipfint* nsteps, ipfint* maxfrt, ipfint*, ipfint*, double*, ipfint* info) {
  ClearInfo(info);
  if (*liw < IwSize(*n)) {
    info[0] = kIwTooSmall;
    info[1] = IwSize(*n);
    return;
  }
  const BlockOrder order{*n, *nsteps, ikeep, ikeep + *n};
  iw[kIwValuesCount] = *nz;
  std::copy(ikeep, ikeep + *n, IwOrder(iw));
  BlockLdltArrays out;
  out.block_starts = IwOrder(iw) + *n;
  out.coupled_rows = out.block_starts + *n + 1;
  out.pivots = out.coupled_rows + *n;
  out.storage = a + *nz;
  out.storage_capacity = static_cast<std::size_t>(std::max(0, *la - *nz));
  const BlockLdltFactorisation f = FactorBlockLdlt(order, *nz, irn, icn, a, 1, out);
  iw[kIwBlocks] = f.num_blocks;
  switch (f.status) {
    case BlockLdltStatus::kNeedsStorage:
      info[0] = kATooSmall;
      info[1] = *nz + static_cast<ipfint>(f.storage_needed);
      return;
    case BlockLdltStatus::kSingular:
      info[0] = kSingular;
      return;
    case BlockLdltStatus::kOk:
      break;
  }
  *maxfrt = std::max(1, LargestBlock(FactorsInIw(*n, iw, a)));
  info[14] = f.negative_eigenvalues;
}

void Ma27Solve(ipfint* n, double* a, ipfint*, ipfint* iw, ipfint*, double*, ipfint*, double* rhs, ipfint*, ipfint*,
               ipfint*, double*) {
  SolveBlockLdlt(FactorsInIw(*n, iw, a), rhs);
}

}  // namespace

void RegisterBlockLdltAsMa27() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(Ma27Analyse, Ma27Factor, Ma27Solve, Ma27Defaults); });
}

}  // namespace pccbf::pipeline::internal
