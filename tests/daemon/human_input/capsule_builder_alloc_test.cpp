// Once a first frame has sized the buffers, reading a keypoint message and building its capsules
// allocates nothing (both policies, low-confidence segments included). The counting operator new
// affects the whole executable, so this test has its own binary.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "daemon/human_input/capsule_builder.hpp"
#include "tests/daemon/human_input/keypoint_messages.hpp"
#include "tests/support/allocation_counter.hpp"

namespace {
// Kept observable so the compiler cannot elide the positive control's allocation.
std::unique_ptr<std::vector<int>> g_sink;
}  // namespace

namespace cosmik::human_input {
namespace {

using cosmik::test::AllocationCounter;

TEST(CapsuleBuilderAllocations, CounterSeesAllocations) {
  std::uint64_t seen = 0;
  {
    AllocationCounter counter;
    g_sink = std::make_unique<std::vector<int>>(100);
    seen = counter.count();
  }
  g_sink.reset();
  EXPECT_GE(seen, 2U);
}

TEST(CapsuleBuilderAllocations, FramesAfterTheFirstAllocateNothing) {
  for (const LowConfidencePolicy policy : {LowConfidencePolicy::kDrop, LowConfidencePolicy::kHoldLast}) {
    BodyModel model = defaultBodyModel();
    model.low_confidence_policy = policy;
    CapsuleBuilder builder(model);
    std::vector<human_keypoints_t> frames;
    for (int i = 0; i < 20; ++i) {
      human_keypoints_t msg = testing::keypointsMessage(i * 40'000);
      testing::addPerson(msg, 0, 1.0, 0.0);
      testing::addPerson(msg, 1, 1.5, 0.4);
      if (i % 3 == 1) testing::setConfidence(msg, "left_wrist", 0.1F);
      frames.push_back(std::move(msg));
    }
    KeypointFrame frame;
    std::vector<BodyCapsule> capsules;
    ASSERT_EQ(readKeypointFrame(frames[0], frame), "");
    (void)builder.build(frame, capsules);
    int held = 0;
    std::uint64_t allocations = 0;
    {
      AllocationCounter counter(AllocationCounter::Scope::kThisThread);
      for (std::size_t i = 1; i < frames.size(); ++i) {
        if (!readKeypointFrame(frames[i], frame).empty()) break;
        held += builder.build(frame, capsules).held;
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0U) << "policy " << policyName(policy);
    EXPECT_EQ(held > 0, policy == LowConfidencePolicy::kHoldLast) << "the low-confidence path must have run";
  }
}

}  // namespace
}  // namespace cosmik::human_input
