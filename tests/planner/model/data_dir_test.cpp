// Every binary finds the shipped data the same way: $COSMIK_DATA_DIR, an installed share/cosmik
// next to its bin/, or the source tree.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "planner/model/data_dir.hpp"
#include "planner/model/model_error.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::model {
namespace {

class DataDir : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("COSMIK_DATA_DIR"); }
};

TEST_F(DataDir, WithoutTheVariableATestBinaryUsesItsSourceTree) {
  unsetenv("COSMIK_DATA_DIR");
  EXPECT_EQ(std::filesystem::path(dataDir()), std::filesystem::path(COSMIK_SOURCE_DIR));
  EXPECT_TRUE(std::filesystem::exists(defaultRobotYaml()));
}

TEST_F(DataDir, TheVariableWinsAndMustNameADirectory) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  setenv("COSMIK_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(dataDir(), dir.string());
  EXPECT_EQ(dataPath("a/b.yaml"), (dir / "a/b.yaml").string());
  EXPECT_THROW(static_cast<void>(defaultRobotYaml()), ModelError) << "no robot there";
  setenv("COSMIK_DATA_DIR", "/nonexistent/cosmik", 1);
  EXPECT_THROW(static_cast<void>(dataDir()), ModelError);
}

}  // namespace
}  // namespace cosmik::model
