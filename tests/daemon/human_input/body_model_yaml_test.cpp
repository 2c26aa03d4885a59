// The body_model: section: values, defaults and error messages that name key and reason.
#include "daemon/human_input/body_model_yaml.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "cosmik/human_capsules_t.hpp"

namespace cosmik::human_input {
namespace {

BodyModel parse(const std::string& yaml) { return parseBodyModel(config::YamlMap::parse(yaml, "b.yaml").map("body_model")); }

std::string errorOf(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BodyModelYaml, ReadsEveryKey) {
  const BodyModel m = parse(R"(
body_model:
  min_confidence: 0.3
  low_confidence_policy: drop
  speed_bound_m_s: 1.6
  hold_max_s: 0.25
  segments:
    - {a: nose, b: nose, radius_m: 0.2, part: head}
    - {a: left_elbow, b: left_wrist, radius_m: 0.05, part: 6}
)");
  EXPECT_DOUBLE_EQ(m.min_confidence, 0.3);
  EXPECT_EQ(m.low_confidence_policy, LowConfidencePolicy::kDrop);
  EXPECT_DOUBLE_EQ(m.speed_bound_m_s, 1.6);
  EXPECT_EQ(m.hold_max.count(), 250'000);
  ASSERT_EQ(m.segments.size(), 2U);
  EXPECT_EQ(m.segments[0].a, Keypoint::kNose);
  EXPECT_EQ(m.segments[0].part, +human_capsules_t::PART_HEAD);
  EXPECT_EQ(m.segments[1].a, Keypoint::kLeftElbow);
  EXPECT_EQ(m.segments[1].b, Keypoint::kLeftWrist);
  EXPECT_DOUBLE_EQ(m.segments[1].radius_m, 0.05);
  EXPECT_EQ(m.segments[1].part, +human_capsules_t::PART_FOREARM_LEFT);
}

TEST(BodyModelYaml, MissingKeysKeepTheDefaults) {
  const BodyModel d = defaultBodyModel();
  const BodyModel m = parse("body_model: {low_confidence_policy: hold_last}");
  EXPECT_EQ(m.segments.size(), d.segments.size());
  EXPECT_EQ(m.min_confidence, d.min_confidence);
  EXPECT_EQ(m.hold_max, d.hold_max);
  EXPECT_EQ(parse("other: 1").segments.size(), d.segments.size());
}

TEST(BodyModelYaml, ErrorsNameTheKeyAndTheReason) {
  const std::string segs = "  segments:\n"
                           "    - {a: nose, b: nose, radius_m: 0.2, part: head}\n"
                           "    - {a: nose, b: nose, radius_m: 0.2, part: head}\n"
                           "    - {a: nose, b: nose, radius_m: 0.2, part: head}\n";
  EXPECT_EQ(errorOf("body_model:\n" + segs + "    - {a: nose, b: left_eye, radius_m: -0.1, part: head}\n"),
            "b.yaml: body_model.segments[3].radius_m: must be > 0, got -0.100000");
  EXPECT_EQ(errorOf("body_model:\n" + segs + "    - {a: nose, b: left_toe, radius_m: 0.1, part: head}\n"),
            "b.yaml: body_model.segments[3].b: unknown keypoint 'left_toe' (COCO-17 names: nose, left_eye, ..., right_ankle)");
  EXPECT_EQ(errorOf("body_model: {segments: [{a: nose, b: nose, radius_m: 0.1, part: tail}]}"),
            "b.yaml: body_model.segments[0].part: unknown body part 'tail' (a PART_* name such as forearm_left, or its id)");
  EXPECT_EQ(errorOf("body_model: {segments: [{a: nose, b: nose, radius_m: 0.1, part: 42}]}"),
            "b.yaml: body_model.segments[0].part: unknown body part id 42");
  EXPECT_EQ(errorOf("body_model: {segments: [{a: nose, b: nose, part: head}]}"),
            "b.yaml: body_model.segments[0].radius_m: required");
  EXPECT_EQ(errorOf("body_model: {segments: [{a: nose, b: nose, radius_m: 0.1, part: head, colour: red}]}"),
            "b.yaml: body_model.segments[0].colour: unknown key (known: a, b, radius_m, part)");
  EXPECT_EQ(errorOf("body_model: {segments: []}"), "b.yaml: body_model.segments: must not be empty");
  EXPECT_EQ(errorOf("body_model: {segments: 3}"), "b.yaml: body_model.segments: expected a list, got '3'");
  EXPECT_EQ(errorOf("body_model: {min_confidence: 1.5}"), "b.yaml: body_model.min_confidence: must be in [0, 1], got 1.500000");
  EXPECT_EQ(errorOf("body_model: {min_confidence: high}"), "b.yaml: body_model.min_confidence: expected a number, got 'high'");
  EXPECT_EQ(errorOf("body_model: {low_confidence_policy: ignore}"),
            "b.yaml: body_model.low_confidence_policy: expected one of drop, hold_last, got 'ignore'");
  EXPECT_EQ(errorOf("body_model: {speed_bound_m_s: -1}"),
            "b.yaml: body_model.speed_bound_m_s: must be finite and >= 0, got -1.000000");
  EXPECT_EQ(errorOf("body_model: {hold_max_s: -0.1}"), "b.yaml: body_model.hold_max_s: must be in [0, 60] s, got -0.100000");
  EXPECT_EQ(errorOf("body_model: {hold_last_s: 0.1}"),
            "b.yaml: body_model.hold_last_s: unknown key (known: min_confidence, low_confidence_policy, speed_bound_m_s, "
            "hold_max_s, segments)");
  EXPECT_EQ(errorOf("body_model: [1, 2]"), "b.yaml: body_model: expected a map, got a list");
}

TEST(BodyModelYaml, AKeyGivenTwiceIsRefusedWithItsFullPath) {
  EXPECT_EQ(errorOf("body_model: {hold_max_s: 0.1, hold_max_s: 0.2}"), "b.yaml: body_model.hold_max_s: given twice");
  EXPECT_EQ(errorOf("body_model: {segments: [{a: nose, b: nose, radius_m: 0.1, radius_m: 0.2, part: head}]}"),
            "b.yaml: body_model.segments[0].radius_m: given twice");
}

TEST(BodyModelYaml, FileErrorsNameTheFile) {
  const std::string path = ::testing::TempDir() + "body_model_yaml_test.yaml";
  std::ofstream(path) << "body_model:\n  hold_max_s: .nan\n";
  try {
    (void)loadBodyModelFile(path);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ": body_model.hold_max_s: must be finite, got '.nan'");
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cosmik::human_input
