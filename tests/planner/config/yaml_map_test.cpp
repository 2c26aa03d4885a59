// The config reader every YAML file goes through: one error form, "<file>: <full.key>: <reason>".
#include "planner/config/yaml_map.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace cosmik::config {
namespace {

template <class Read>
std::string errorOf(Read read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlMap, ErrorsNameTheFileTheFullKeyAndTheReason) {
  const YamlMap m = YamlMap::parse("loop: {priority: high, cpus: [1, x]}\nradius_m: -1\n", "c.yaml");
  EXPECT_EQ(errorOf([&] { (void)m.map("loop").integer("priority", 0); }),
            "c.yaml: loop.priority: expected a whole number, got 'high'");
  EXPECT_EQ(errorOf([&] { (void)m.map("loop").integers("cpus", {}); }), "c.yaml: loop.cpus[1]: expected a whole number, got 'x'");
  EXPECT_EQ(errorOf([&] { (void)m.positive("radius_m"); }), "c.yaml: radius_m: must be > 0, got -1");
  EXPECT_EQ(errorOf([&] { (void)m.number("missing_m"); }), "c.yaml: missing_m: required");
  EXPECT_EQ(errorOf([&] { m.rejectUnknown({"loop"}); }), "c.yaml: radius_m: unknown key (known: loop)");
  EXPECT_EQ(errorOf([&] { (void)m.map("radius_m"); }), "c.yaml: radius_m: expected a map, got '-1'");
  EXPECT_EQ(errorOf([] { (void)YamlMap::parse("a: [", "c.yaml"); }).rfind("c.yaml: not valid YAML", 0), 0u);
  EXPECT_EQ(errorOf([] { (void)YamlMap::loadFile("/nonexistent/c.yaml"); }), "/nonexistent/c.yaml: cannot read the file");
}

TEST(YamlMap, AKeyGivenTwiceIsRefusedAtAnyDepth) {
  EXPECT_EQ(errorOf([] { (void)YamlMap::parse("a: 1\na: 2\n", "c.yaml"); }), "c.yaml: a: given twice");
  const YamlMap m = YamlMap::parse("a: {b: {c: 1, c: 2}}\nlist: [{x: 1, x: 2}]\n", "c.yaml");
  EXPECT_EQ(errorOf([&] { (void)m.map("a").map("b"); }), "c.yaml: a.b.c: given twice");
  EXPECT_EQ(errorOf([&] { (void)m.maps("list"); }), "c.yaml: list[0].x: given twice");
}

TEST(YamlMap, ListsVectorsAndQuaternions) {
  const YamlMap m = YamlMap::parse("sources: [cam0, {name: cam1, offset: 2}]\np_m: [1, 2, 3]\n"
                                   "q: [0, 1, 0, 0]\nbad_q: [2, 0, 0, 0]\npairs: [[a, b], [c]]\n",
                                   "c.yaml");
  const std::vector<YamlMap> sources = m.maps("sources", "name");
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[0].text("name"), "cam0");
  EXPECT_EQ(sources[1].path(), "c.yaml: sources[1]");
  EXPECT_EQ(sources[1].number("offset"), 2.0);
  EXPECT_EQ(m.vec3("p_m"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(errorOf([&] { (void)m.vector("p_m", 4); }), "c.yaml: p_m: expected a list of 4 numbers, got 3");
  EXPECT_TRUE(m.quatWxyz("q").isApprox(Eigen::Quaterniond(0, 1, 0, 0)));
  EXPECT_EQ(errorOf([&] { (void)m.quatWxyz("bad_q"); }), "c.yaml: bad_q: expected a unit quaternion [w, x, y, z], its norm is 2");
  EXPECT_TRUE(m.quatWxyz("absent", Eigen::Quaterniond::Identity()).isApprox(Eigen::Quaterniond::Identity()));
  const auto pairs = m.textRows("pairs");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1], std::vector<std::string>{"c"});
  EXPECT_EQ(m.keys(), (std::vector<std::string>{"sources", "p_m", "q", "bad_q", "pairs"}));
}

TEST(YamlMap, AnOverrideIsAOneEntryMapWithDotsAsNesting) {
  const YamlMap m = YamlMap::parseOverride("weights.collision=[1, 2]", "--set");
  EXPECT_EQ(m.keys(), std::vector<std::string>{"weights"});
  EXPECT_EQ(m.map("weights").numbers("collision", {}), (std::vector<double>{1, 2}));
  EXPECT_EQ(errorOf([] { (void)YamlMap::parseOverride("samples", "--set"); }), "--set: 'samples': expected KEY=VALUE");
  EXPECT_EQ(errorOf([] { (void)YamlMap::parseOverride("samples=x", "--set").integer("samples", 0); }),
            "--set: samples: expected a whole number, got 'x'");
}

}  // namespace
}  // namespace cosmik::config
