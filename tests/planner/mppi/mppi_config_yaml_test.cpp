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

}  // namespace
}  // namespace cosmik::mppi
