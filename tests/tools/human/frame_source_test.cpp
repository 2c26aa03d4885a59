// ScriptedFrameSource on a virtual clock: jitter statistics, latency, drops and sequence gaps,
// capture rate, messages that pass the wire check, reproducible seeds.
#include "tools/human/frame_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcmtypes/wire_check.hpp"
#include "tests/tools/human/script_geometry.hpp"

namespace cosmik::human {
namespace {

struct Stats {
  double n = 0, sum = 0, sum_sq = 0;
  void add(double x) {
    n += 1;
    sum += x;
    sum_sq += x * x;
  }
  [[nodiscard]] double mean() const { return sum / n; }
  [[nodiscard]] double stddev() const { return std::sqrt(sum_sq / n - mean() * mean()); }
};

ScriptedFrameSource source(OutputKind output, const NoiseOptions& noise, double seconds = 0.0, double rate_hz = 25.0) {
  ScriptedSourceOptions o;
  o.rate_hz = rate_hz;
  o.seconds = seconds;
  o.output = output;
  o.utime_origin_us = 1'000'000;
  return ScriptedFrameSource(makeMotionScript("block-rest", {12.0}), o, noise);
}

TEST(EstimatorNoise, JitterStdDevMatchesTheSettingWithin20Percent) {
  for (const double std_m : {0.01, 0.025}) {
    NoiseOptions noise;
    noise.position_std_m = std_m;
    noise.drop_probability = 0.0;
    auto src = source(OutputKind::kKeypoints, noise);
    const auto truth_script = makeMotionScript("block-rest", {12.0});
    Stats axis[3];
    HumanFrame f;
    for (int i = 0; i < 2000; ++i) {
      ASSERT_TRUE(src.next(f));
      const Skeleton truth = testing::skeletonAt(*truth_script, f.capture_s);
      ASSERT_EQ(f.keypoints.n_keypoints, human_input::kKeypointCount);
      for (std::size_t k = 0; k < truth.size(); ++k) {
        for (int a = 0; a < 3; ++a) axis[a].add(f.keypoints.p_m[k][static_cast<std::size_t>(a)] - truth[k][a]);
      }
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(axis[a].stddev(), std_m, 0.2 * std_m) << "axis " << a << " std " << std_m;
      EXPECT_NEAR(axis[a].mean(), 0.0, 0.05 * std_m) << "axis " << a;
    }
  }
}

TEST(EstimatorNoise, LatencyDropsAndConfidencesFollowTheSettings) {
  NoiseOptions noise;  // 30-50 ms latency, 3 % drops, 2 % low-confidence keypoints
  auto src = source(OutputKind::kKeypoints, noise);
  Stats latency_s;
  int frames = 0, dropped = 0, keypoints = 0, low = 0;
  HumanFrame f;
  for (; frames < 5000; ++frames) {
    ASSERT_TRUE(src.next(f));
    const double l = f.publish_s - f.capture_s;
    ASSERT_GE(l, 0.030);
    ASSERT_LE(l, 0.050);
    latency_s.add(l);
    dropped += f.dropped ? 1 : 0;
    for (float c : f.keypoints.confidence) {
      ASSERT_GE(c, 0.0F);
      ASSERT_LE(c, 1.0F);
      ++keypoints;
      low += c < 0.5F ? 1 : 0;
    }
  }
  EXPECT_NEAR(latency_s.mean(), 0.040, 0.001);
  EXPECT_NEAR(dropped / 5000.0, 0.03, 0.01);
  EXPECT_NEAR(static_cast<double>(low) / keypoints, 0.02, 0.004);
}

TEST(ScriptedFrameSource, CapturesAtTheRateWithSequenceGapsExactlyWhereFramesDropped) {
  NoiseOptions noise;
  noise.drop_probability = 0.1;
  auto src = source(OutputKind::kCapsules, noise, 60.0, 25.0);
  HumanFrame f;
  std::int64_t first_seq = -1, last_seq = -1, last_utime = 0, gaps = 0, dropped = 0, published = 0, expected_seq = 0;
  double last_publish_s = -1.0;
  while (src.next(f)) {
    EXPECT_EQ(f.sequence, expected_seq++);
    EXPECT_NEAR(f.capture_s, static_cast<double>(f.sequence) / 25.0, 1e-12);
    if (f.dropped) {
      ++dropped;
      continue;
    }
    ++published;
    const human_capsules_t& m = f.capsules;
    EXPECT_EQ(m.sequence, f.sequence);
    EXPECT_EQ(m.utime, 1'000'000 + f.sequence * 40'000);  // capture time, 25 Hz
    EXPECT_GT(f.publish_s, last_publish_s) << "publication order must follow capture order";
    if (first_seq < 0) first_seq = m.sequence;
    if (last_seq >= 0) {
      gaps += m.sequence - last_seq - 1;
      EXPECT_EQ(m.utime - last_utime, (m.sequence - last_seq) * 40'000);
    }
    last_seq = m.sequence;
    last_utime = m.utime;
    last_publish_s = f.publish_s;
  }
  EXPECT_EQ(published + dropped, 60 * 25);
  // Lost frames before the first and after the last published one leave no gap between two.
  ASSERT_GE(first_seq, 0);
  EXPECT_EQ(first_seq + gaps + (60 * 25 - 1 - last_seq), dropped) << "every lost frame and only those leave a gap";
  EXPECT_NEAR(static_cast<double>(dropped) / (60 * 25), 0.1, 0.03);
}

TEST(ScriptedFrameSource, CapsuleMessagesAreValidOnTheWire) {
  auto src = source(OutputKind::kCapsules, NoiseOptions{}, 20.0);
  HumanFrame f;
  int held = 0, frames = 0;
  while (src.next(f)) {
    const human_capsules_t& m = f.capsules;
    ASSERT_GE(m.n_capsules, 1);
    EXPECT_EQ(m.n_capsules + f.build.dropped(), 15);
    EXPECT_EQ(m.n_position_std, m.n_capsules);
    EXPECT_EQ(m.source, "cosmik-human");
    EXPECT_EQ(m.frame_id, "world");
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
    ASSERT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    human_capsules_t back;
    const auto check = lcmtypes::decodeChecked(buf.data(), static_cast<int>(buf.size()), back);
    ASSERT_TRUE(check.ok) << check.reason;
    for (double r : back.radius_m) EXPECT_GT(r, 0.0);
    held += f.build.held;
    ++frames;
  }
  EXPECT_EQ(frames, 500);
  EXPECT_GT(held, 0) << "low-confidence keypoints should sometimes make the body model hold a segment";
}

TEST(ScriptedFrameSource, SameSeedSameFramesOtherSeedOtherFrames) {
  NoiseOptions a, b;
  b.seed = 2;
  auto s1 = source(OutputKind::kKeypoints, a), s2 = source(OutputKind::kKeypoints, a), s3 = source(OutputKind::kKeypoints, b);
  HumanFrame f1, f2, f3;
  ASSERT_TRUE(s1.next(f1) && s2.next(f2) && s3.next(f3));
  EXPECT_EQ(f1.keypoints.p_m, f2.keypoints.p_m);
  EXPECT_EQ(f1.publish_s, f2.publish_s);
  EXPECT_NE(f1.keypoints.p_m, f3.keypoints.p_m);
}

TEST(ScriptedFrameSource, RejectsBadOptions) {
  NoiseOptions bad;
  bad.drop_probability = 1.5;
  EXPECT_THROW(source(OutputKind::kCapsules, bad), std::invalid_argument);
  EXPECT_THROW(source(OutputKind::kCapsules, NoiseOptions{}, 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::human
