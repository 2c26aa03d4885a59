// One master per bus: a second lock of the same medium is refused naming the holder, in this
// process and from another; the kernel releases it when the holder closes or dies.
#include "drivers/can/bus_master_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>

namespace cosmik::can {
namespace {

using namespace std::chrono_literals;

/// A medium name no other test process uses (abstract names are shared by the network namespace).
std::string uniqueMedium(const std::string& what) { return "test-" + std::to_string(::getpid()) + "-" + what; }

TEST(BusMasterLock, ASecondLockIsRefusedNamingTheMediumAndTheHolder) {
  const std::string medium = uniqueMedium("same-process");
  const BusMasterLock first(medium);
  EXPECT_EQ(first.medium(), medium);
  try {
    const BusMasterLock second(medium);
    FAIL() << "a second lock of " << medium << " was granted";
  } catch (const BusLockedError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.holderPid(), ::getpid());
    EXPECT_NE(what.find("CAN bus " + medium + " already has a master"), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(::getpid()) + " ("), std::string::npos) << what;
    EXPECT_NE(what.find("bus_master_lock_test"), std::string::npos) << "the holder's command line: " << what;
  }
}

TEST(BusMasterLock, OtherMediaAreIndependent) {
  const BusMasterLock a(uniqueMedium("a"));
  EXPECT_NO_THROW(BusMasterLock{uniqueMedium("b")});
}

TEST(BusMasterLock, ReleasedWhenTheHolderClosesIt) {
  const std::string medium = uniqueMedium("release");
  std::optional<BusMasterLock> first(std::in_place, medium);
  EXPECT_THROW(BusMasterLock{medium}, BusLockedError);
  first.reset();
  EXPECT_NO_THROW(BusMasterLock{medium});
  // A moved-from lock holds nothing; the moved-to one holds it until it goes.
  BusMasterLock a(medium);
  BusMasterLock b(std::move(a));
  EXPECT_THROW(BusMasterLock{medium}, BusLockedError);
}

TEST(BusMasterLock, AnotherProcessIsRefusedNamingThisOneUntilItDies) {
  const std::string medium = uniqueMedium("two-processes");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the holder: takes the lock, says so, waits to be killed
    ::close(ready[0]);
    try {
      const BusMasterLock held(medium);
      const char ok = 'k';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(2);
      ::pause();
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1) << "the child did not take the lock";
  ::close(ready[0]);
  try {
    const BusMasterLock second(medium);
    ADD_FAILURE() << "the lock was granted while another process held it";
  } catch (const BusLockedError& e) {
    EXPECT_EQ(e.holderPid(), child) << e.what();
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(child)), std::string::npos) << e.what();
  }
  // SIGKILL: nothing in the holder runs, the kernel releases the name with the process.
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_NO_THROW(BusMasterLock{medium});
}

TEST(BusMasterLock, RefusesNamesAnAbstractSocketCannotCarry) {
  EXPECT_THROW(BusMasterLock{""}, std::invalid_argument);
  EXPECT_THROW(BusMasterLock{std::string(200, 'x')}, std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::can
