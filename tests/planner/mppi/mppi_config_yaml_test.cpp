#include "planner/mppi/mppi_config_yaml.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cosmik::mppi {
namespace {

TEST(MppiConfigYaml, SetsEveryWeightByItsKey) {
  std::string text = "weights:\n";
  for (std::size_t i = 0; i < kCostWeightKeys.size(); ++i)
    text += std::string("  ") + kCostWeightKeys[i].key + ": " + std::to_string(i + 1) + ".5\n";
  MppiConfig c;
  applyConfigYaml(config::YamlMap::parse(text, "test.yaml"), c);
  for (std::size_t i = 0; i < kCostWeightKeys.size(); ++i)
    EXPECT_EQ(c.weights.*kCostWeightKeys[i].member, static_cast<double>(i + 1) + 0.5) << kCostWeightKeys[i].key;
  EXPECT_EQ(c.weights.goal_position, 1.5);
  EXPECT_EQ(c.weights.joint_limit, 10.5);
}

TEST(MppiConfigYaml, RejectsAnUnknownWeight) {
  MppiConfig c;
  EXPECT_THROW(applyConfigYaml(config::YamlMap::parse("weights:\n  goal_positon: 1\n", "test.yaml"), c),
               std::invalid_argument);
}

TEST(MppiConfigYaml, SetsTheScoringAndSmoothingVariants) {
  MppiConfig c;
  applyConfigYaml(config::YamlMap::parse("final_state_once: true\nsavgol_half_window: 3\nsavgol_order: 3\n"
                                         "cat:\n  c_max: ema_or_batch_max\n  combination: max\n",
                                         "test.yaml"),
                  c);
  EXPECT_TRUE(c.final_state_once);
  EXPECT_EQ(c.savgol_half_window, 3);
  EXPECT_EQ(c.savgol_order, 3);
  EXPECT_EQ(c.cat.scale, CatScale::kEmaOrBatchMax);
  EXPECT_EQ(c.cat.combination, HazardCombination::kMax);
  EXPECT_EQ(c.validate(7), "");
}

TEST(MppiConfigYaml, NamesTheFieldOfABadVariant) {
  const auto error = [](const std::string& text) {
    MppiConfig c;
    try {
      applyConfigYaml(config::YamlMap::parse(text, "test.yaml"), c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return c.validate(7);
  };
  EXPECT_NE(error("cat:\n  c_max: batch\n").find("cat.c_max"), std::string::npos);
  EXPECT_NE(error("cat:\n  combination: sum\n").find("cat.combination"), std::string::npos);
  EXPECT_NE(error("final_state_once: 2\n").find("final_state_once"), std::string::npos);
  EXPECT_NE(error("savgol_half_window: -1\n").find("savgol_half_window"), std::string::npos);
  // A degree-4 polynomial through 3 stages is no smoothing at all.
  EXPECT_NE(error("savgol_half_window: 1\nsavgol_order: 3\n").find("savgol_order"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::mppi
