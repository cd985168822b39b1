#pragma once

/// @file
/// "Did you mean" suggestions for unknown parameter keys.

#include <cstddef>
#include <string>
#include <vector>

namespace pccbf::params {

/// Levenshtein distance: the fewest single-character insertions, deletions and substitutions
/// that turn `a` into `b`.
std::size_t EditDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `key` by EditDistance; on a tie the one sharing the longest
/// prefix with `key` ("cbf.delta" suggests "cbf.delta_s_m", not "cbf.gamma"), then the first.
/// Returns "" when `candidates` is empty.
std::string NearestKey(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace pccbf::params
