#pragma once

/// @file
/// Where the data that ships with pccbf lies (the FastestDet model and its licence).
///
/// The data folder is `share/pccbf/` beside the running binary's folder:
/// - installed: `<prefix>/bin/pccbf` reads `<prefix>/share/pccbf/`;
/// - build tree: `build/pccbf` (and the test and benchmark programs one folder below it) read
///   `build/share/pccbf/`, which the build fills from the source tree's `models/`.
/// The binary is found through /proc/self/exe, so the working directory does not matter.

#include <filesystem>

namespace pccbf {

/// The first of `<exe dir>/../share/pccbf` and `<exe dir>/share/pccbf` that exists; if neither
/// does, the first (so an error names where an installed pccbf looks).
std::filesystem::path ShippedDataDir();

/// The FastestDet ONNX model that ships with pccbf: ShippedDataDir()/models/fastestdet/FastestDet.onnx.
/// The file may be missing (a broken install); FastestDet's loader then names this path.
std::filesystem::path ShippedFastestDetModel();

}  // namespace pccbf
