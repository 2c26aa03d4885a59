// The black box records on the LCM thread without touching the heap: every sample, the trigger
// and the hand-over to the writer (which allocates on its own thread). The counting operator new
// (cosmik_test_allocation_counter) affects the whole executable: own binary.
#include <gtest/gtest.h>

#include <optional>

#include "tests/daemon/lcm_io/black_box_samples.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cosmik::test::black_box {
namespace {

TEST(BlackBoxAllocation, RecordingThroughAFaultAllocatesNothingOnTheRecordingThread) {
  ScratchDir scratch(kScratchPrefix);
  BlackBox box(configIn(scratch.path()), kPeriod);
  std::optional<AllocationCounter> counter;
  counter.emplace(AllocationCounter::Scope::kThisThread);
  feed(box, 1, 6000, Script{3000, 0});
  const std::uint64_t allocations = counter->count();
  counter.reset();
  box.waitIdle();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(box.counters().files_written, 1u) << "the capture was handed over and written";
}

}  // namespace
}  // namespace cosmik::test::black_box
