#include "pipeline/coco_classes.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace pccbf::pipeline {
namespace {

// The table is the label space of the model that ships: one name per line of its coco.names.
TEST(CocoClasses, NamesTheShippedModelsClassesInOrder) {
  std::ifstream names(pccbf::testing::SourcePath("models/fastestdet/coco.names"));
  ASSERT_TRUE(names.good());
  int class_id = 0;
  for (std::string line; std::getline(names, line);) {
    if (line.empty()) continue;
    EXPECT_EQ(CocoClassName(class_id), line) << "class " << class_id;
    ++class_id;
  }
  EXPECT_EQ(class_id, 80);
  EXPECT_EQ(CocoClassName(9), "traffic light");
  EXPECT_EQ(CocoClassName(80), "class 80");
  EXPECT_EQ(CocoClassName(-1), "class -1");
}

}  // namespace
}  // namespace pccbf::pipeline
