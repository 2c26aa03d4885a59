#include "tests/support/private_netns.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "tests/support/child_process.hpp"

namespace cosmik::test {
namespace {

/// Set in the re-executed child; holds the parent's network-namespace inode.
constexpr const char* kParentNetnsEnv = "COSMIK_TEST_PARENT_NETNS";

std::string netnsInode() {
  struct stat st {};
  if (stat("/proc/self/ns/net", &st) != 0) return "";
  return std::to_string(static_cast<unsigned long long>(st.st_ino));
}

bool shellSucceeds(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

constexpr const char* kLoopbackMulticast = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo";

}  // namespace

NetnsOutcome enterPrivateNetns() {
  if (const char* parent = std::getenv(kParentNetnsEnv); parent != nullptr) {
    // Refuse to send multicast from the namespace we were started in.
    if (netnsInode().empty() || netnsInode() == parent) {
      ADD_FAILURE() << "refusing to use multicast outside a private network namespace";
      return NetnsOutcome::kChildFailed;
    }
    if (!shellSucceeds(kLoopbackMulticast)) {
      ADD_FAILURE() << "could not set up multicast on the namespace's loopback: " << kLoopbackMulticast;
      return NetnsOutcome::kChildFailed;
    }
    return NetnsOutcome::kInside;
  }
  if (!shellSucceeds(std::string("unshare -n sh -c '") + kLoopbackMulticast + "' >/dev/null 2>&1"))
    return NetnsOutcome::kUnavailable;
  char self[4096] = {};
  const ssize_t len = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (len <= 0) return NetnsOutcome::kChildFailed;
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string filter = std::string("--gtest_filter=") + info->test_suite_name() + "." + info->name();
  std::string exe(self, static_cast<std::size_t>(len));
  std::string unshare = "unshare", net = "-n";
  const std::string inode = netnsInode();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return NetnsOutcome::kChildFailed;
  if (pid == 0) {
    // The test inside dies with this one (a ctest timeout kills only this one); unshare -n
    // execs the test without forking, so the setting stays with it.
    dieWithParent(parent);
    setenv(kParentNetnsEnv, inode.c_str(), 1);
    std::vector<char*> args{unshare.data(), net.data(), exe.data(), filter.data(), nullptr};
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return NetnsOutcome::kChildFailed;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? NetnsOutcome::kChildPassed : NetnsOutcome::kChildFailed;
}

}  // namespace cosmik::test
