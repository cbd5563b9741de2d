#include "mocap/length_units.hpp"

#include <gtest/gtest.h>

#include "mocap/bvh_reader.hpp"
#include "mocap/demo_motion.hpp"
#include "source_bvh_fixture.hpp"

namespace sparsebody {
namespace {

TEST(LengthUnits, DetectedFromSkeletonSizeForEveryFixtureStyle) {
  const Motion truth = make_demo_motion(2.0, 30.0);
  const std::pair<const char*, LengthUnit> expected[] = {{"bandai_namco", LengthUnit::centimetres},
                                                         {"cmu", LengthUnit::cmu},
                                                         {"cmu_motionbuilder", LengthUnit::inches},
                                                         {"mixamo", LengthUnit::metres},
                                                         {"lafan1", LengthUnit::centimetres}};
  for (const auto& spec : testing::all_source_specs()) {
    auto doc = parse_bvh(testing::make_source_bvh(truth, spec), spec.scheme);
    ASSERT_TRUE(doc.ok()) << doc.error().message;
    LengthUnit want{};
    for (const auto& [name, unit] : expected)
      if (spec.scheme == name) want = unit;
    EXPECT_EQ(detect_units(doc.value()), want) << spec.scheme;
  }
}

TEST(LengthUnits, MillimetresAndNames) {
  auto spec = testing::mixamo_spec();
  spec.units_per_metre = 1000.0;
  auto doc = parse_bvh(testing::make_source_bvh(make_demo_motion(1.0, 30.0), spec), "mm");
  ASSERT_TRUE(doc.ok());
  EXPECT_EQ(detect_units(doc.value()), LengthUnit::millimetres);
  EXPECT_EQ(unit_from_name("in"), LengthUnit::inches);
  EXPECT_FALSE(unit_from_name("furlong").has_value());
  EXPECT_DOUBLE_EQ(metres_per_unit(LengthUnit::centimetres), 0.01);
}

}  // namespace
}  // namespace sparsebody
