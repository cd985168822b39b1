#pragma once

// Helpers for the parameter tests: ConfigErrorOf, and a small config tree with one field of
// every kind, a nested section and two top-level sections, so that common/params is tested
// without the real tree.

#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "common/params/param_spec.hpp"

namespace pccbf::params::testing {

/// Runs `action` and returns the message of the pccbf::Error it throws, expecting kind
/// kConfig, or "<no error>" when it throws nothing.
template <typename Action>
std::string ConfigErrorOf(Action action) {
  try {
    action();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    return e.what();
  }
  return "<no error>";
}

enum class Shape { kRound, kSquare };

struct InnerConfig {
  double offset_m = 0.25;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("offset_m", &offset_m, Unit::kMeters, Range(-1, 1), "Offset");
  }
};

struct PlanConfig {
  int steps = 30;
  double gain = 0.7;
  bool use_brake = true;
  std::string label = "alpha";
  Shape shape = Shape::kRound;
  InnerConfig inner;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("steps", &steps, Unit::kSteps, Range(1, 200), "Number of steps");
    a->Visit("gain", &gain, Unit::kNone, Range::AboveTo(0, 1), "Gain");
    a->Visit("use_brake", &use_brake, "Brake at the end");
    a->Visit("label", &label, "A label");
    a->Visit("shape", &shape, {{"round", Shape::kRound}, {"square", Shape::kSquare}}, "Shape");
    a->Section("inner", &inner);
  }
};

struct RateConfig {
  double period_s = 0.033;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("period_s", &period_s, Unit::kSeconds, Range::AboveTo(0, 10), "Timer period");
  }
};

struct TestTree {
  PlanConfig plan;
  RateConfig rate;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Section("plan", &plan);
    a->Section("rate", &rate);
  }
};

}  // namespace pccbf::params::testing
