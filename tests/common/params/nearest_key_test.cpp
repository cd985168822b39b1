#include "common/params/nearest_key.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pccbf::params {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);  // k->s, e->i, +g.
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("same", "same"), 0u);
  EXPECT_EQ(EditDistance("mpc.horizn", "mpc.horizon"), 1u);
  EXPECT_EQ(EditDistance("ab", "ba"), 2u);  // No transpositions: two substitutions.
}

TEST(NearestKey, PicksTheClosestCandidate) {
  const std::vector<std::string> keys = {"cbf.gamma", "mpc.horizon", "mpc.dt_s"};
  EXPECT_EQ(NearestKey("mpc.horizn", keys), "mpc.horizon");
  EXPECT_EQ(NearestKey("cbf.gama", keys), "cbf.gamma");
  EXPECT_EQ(NearestKey("mpc.dt", keys), "mpc.dt_s");
  EXPECT_EQ(NearestKey("anything", {}), "");
}

TEST(NearestKey, TiesGoToTheLongestCommonPrefixThenTheFirst) {
  // Both are 4 edits from "cbf.delta"; the one that starts like it wins.
  EXPECT_EQ(NearestKey("cbf.delta", {"cbf.gamma", "cbf.delta_s_m"}), "cbf.delta_s_m");
  EXPECT_EQ(NearestKey("ab", {"xb", "ax"}), "ax");
  EXPECT_EQ(NearestKey("ab", {"xb", "yb"}), "xb");
}

}  // namespace
}  // namespace pccbf::params
