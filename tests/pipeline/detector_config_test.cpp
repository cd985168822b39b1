#include "pipeline/detector_config.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

TEST(DetectorConfig, DefaultPersonSourceIsAutoAndValidates) {
  const DetectorConfig config;
  EXPECT_EQ(config.person_source, PersonSource::kAuto);
  EXPECT_NO_THROW(config.Validate());  // auto needs no model_path: it falls back to none.
}

TEST(ResolvePersonSource, AutoPrefersTheBagsBoxesThenFastestDet) {
  const PersonSourceChoice recorded = ResolvePersonSource(PersonSource::kAuto, "m.onnx", true, true);
  EXPECT_EQ(recorded.source, PersonSource::kBag);
  EXPECT_EQ(recorded.reason, "detector.person_source auto: the bag's recorded person boxes");
  const PersonSourceChoice detected = ResolvePersonSource(PersonSource::kAuto, "m.onnx", false, true);
  EXPECT_EQ(detected.source, PersonSource::kFastestDet);
  EXPECT_EQ(detected.reason, "detector.person_source auto: no recorded boxes, so FastestDet on the colour images");
  const PersonSourceChoice no_model = ResolvePersonSource(PersonSource::kAuto, "", false, true);
  EXPECT_EQ(no_model.source, PersonSource::kNone);
  EXPECT_EQ(no_model.reason,
            "detector.person_source auto: no recorded boxes, and FastestDet has no detector.model_path, so no "
            "person boxes");
  EXPECT_EQ(ResolvePersonSource(PersonSource::kAuto, "m.onnx", false, false).source, PersonSource::kNone);
}

TEST(ResolvePersonSource, AnExplicitSourceIsKeptAndTheReasonSaysWhatItFinds) {
  const PersonSourceChoice bag = ResolvePersonSource(PersonSource::kBag, "", false, true);
  EXPECT_EQ(bag.source, PersonSource::kBag);
  EXPECT_EQ(bag.reason, "detector.person_source bag: the bag has no recorded boxes, so no person boxes");
  EXPECT_EQ(ResolvePersonSource(PersonSource::kFastestDet, "m.onnx", true, true).source, PersonSource::kFastestDet);
  EXPECT_EQ(ResolvePersonSource(PersonSource::kNone, "m.onnx", true, true).source, PersonSource::kNone);
}

}  // namespace
}  // namespace pccbf::pipeline
