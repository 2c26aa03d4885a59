#pragma once
// Runs the current GoogleTest test inside a private network namespace, so multicast LCM traffic
// (ttl=0) cannot leave it: the test re-executes its own binary under `unshare -n`, filtered to
// itself, and reports the child's verdict.
//
//   TEST(Suite, Name) {
//     COSMIK_RUN_IN_PRIVATE_NETNS();
//     ... the body runs only inside the namespace, with loopback multicast routed ...
//   }
#include <gtest/gtest.h>

namespace cosmik::test {

/// LCM's default group and port; ttl=0 keeps every datagram on this host.
inline constexpr const char* kTestLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

enum class NetnsOutcome {
  kInside,       ///< this process is the child inside the namespace: run the test
  kChildPassed,  ///< the test ran in a child and passed
  kChildFailed,  ///< the test ran in a child and failed (its output is above)
  kUnavailable,  ///< no `unshare -n` here (not root, no user namespaces) or no `ip`
};

/// Inside the child: also brings up lo with a multicast route; a child still in its parent's
/// namespace, or whose route fails, records the reason as a test failure.
NetnsOutcome enterPrivateNetns();

}  // namespace cosmik::test

#define COSMIK_RUN_IN_PRIVATE_NETNS()                                                                     \
  do {                                                                                                    \
    const ::cosmik::test::NetnsOutcome cosmik_netns_outcome = ::cosmik::test::enterPrivateNetns();       \
    if (cosmik_netns_outcome == ::cosmik::test::NetnsOutcome::kUnavailable)                              \
      GTEST_SKIP() << "needs `unshare -n` (root or user namespaces) and `ip` to isolate LCM multicast";  \
    if (cosmik_netns_outcome != ::cosmik::test::NetnsOutcome::kInside) {                                 \
      EXPECT_EQ(cosmik_netns_outcome, ::cosmik::test::NetnsOutcome::kChildPassed)                        \
          << "the test inside the private network namespace failed (its output is above)";              \
      return;                                                                                             \
    }                                                                                                     \
  } while (false)
