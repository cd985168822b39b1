#pragma once

// Ipopt's linear solver "ma27", answered by our block LDL^T (block_ldlt.hpp).
//
// Debian's Ipopt 3.11 is built with its linear solver loader and without HSL: its MA27
// interface calls MA27's four Fortran routines through function pointers that the public
// HSLLoader.h API sets (LSL_setMA27). RegisterBlockLdltAsMa27 sets them to routines with
// MA27's contract (analysis, factorisation with the count of negative eigenvalues, solve;
// state only in the caller's IKEEP, IW and A arrays), so an application with option
// `linear_solver ma27` and `linear_system_scaling none` (MC19 is not there) solves its KKT
// systems with block_ldlt. Nothing of HSL is used or needed.

namespace pccbf::pipeline::internal {

/// Rows per block of the ordering (consecutive breadth-first levels are merged up to this).
inline constexpr int kMinBlockRows = 12;

/// Points libipopt's MA27 at block_ldlt. Idempotent and thread-safe; call before Ipopt builds
/// an algorithm with `linear_solver ma27`.
void RegisterBlockLdltAsMa27();

}  // namespace pccbf::pipeline::internal
