#include "common/params/check.hpp"

#include <gtest/gtest.h>

#include "tests/common/params/test_config.hpp"

namespace pccbf::params {
namespace {

using testing::ConfigErrorOf;

TEST(CheckOrder, NamesBothKeysValuesAndTheRule) {
  EXPECT_NO_THROW(CheckOrder("a.lo", 1, Order::kLess, "a.hi", 2, "why"));
  EXPECT_NO_THROW(CheckOrder("a.lo", 2, Order::kLessOrEqual, "a.hi", 2, "why"));
  EXPECT_EQ(ConfigErrorOf([] { CheckOrder("cbf.delta_s_m", 0.3, Order::kLessOrEqual, "cbf.delta_d_m", 0.2,
                                          "delta_d >= delta_s, eq. (12)"); }),
            "invalid parameters: cbf.delta_d_m = 0.2 must be >= cbf.delta_s_m = 0.3 "
            "(delta_d >= delta_s, eq. (12))");
  EXPECT_EQ(ConfigErrorOf([] { CheckOrder("x.min", 2, Order::kLess, "x.max", 2, "non-empty"); }),
            "invalid parameters: x.max = 2 must be > x.min = 2 (non-empty)");
}

TEST(CheckRule, NamesKeyValueAndRule) {
  EXPECT_NO_THROW(CheckRule(true, "k", "v", "rule"));
  EXPECT_EQ(ConfigErrorOf([] { CheckRule(false, Key("render", "width_px"), "3", "must be even"); }),
            "invalid parameter: render.width_px = 3: must be even");
}

TEST(IsHexColor, AcceptsOnlyHashAndSixHexDigits) {
  EXPECT_TRUE(IsHexColor("#00c0FF"));
  EXPECT_FALSE(IsHexColor("00c0ff"));
  EXPECT_FALSE(IsHexColor("#00c0f"));
  EXPECT_FALSE(IsHexColor("#00c0fg"));
  EXPECT_FALSE(IsHexColor("#00c0ff0"));
}

}  // namespace
}  // namespace pccbf::params
