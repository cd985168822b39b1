#include "common/params/nearest_key.hpp"

#include <algorithm>

namespace pccbf::params {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time: row[j] is the distance between the
  // first i characters of a and the first j characters of b.
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string NearestKey(const std::string& key, const std::vector<std::string>& candidates) {
  const auto common_prefix = [&key](const std::string& candidate) {
    std::size_t n = 0;
    while (n < key.size() && n < candidate.size() && key[n] == candidate[n]) ++n;
    return n;
  };
  std::string best;
  std::size_t best_distance = 0;
  std::size_t best_prefix = 0;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = EditDistance(key, candidate);
    const std::size_t prefix = common_prefix(candidate);
    if (best.empty() || distance < best_distance || (distance == best_distance && prefix > best_prefix)) {
      best = candidate;
      best_distance = distance;
      best_prefix = prefix;
    }
  }
  return best;
}

}  // namespace pccbf::params
