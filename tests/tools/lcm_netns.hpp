#pragma once
// For tests that run tools over LCM multicast: the test re-executes itself under `unshare -n`
// (a private network namespace where nothing can leave the machine) and starts the tool there.
//
//   TEST(Suite, Name) {
//     COSMIK_RUN_IN_PRIVATE_NETNS("Suite.Name");   // the parent returns here, having run the child
//     ... multicast is safe here ...
//   }
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace cosmik::testing {

inline constexpr const char* kTestLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
/// Set in the re-executed child; holds the parent's network-namespace inode.
inline constexpr const char* kParentNetnsEnv = "COSMIK_TEST_PARENT_NETNS";

inline std::string netnsInode() {
  struct stat st {};
  if (stat("/proc/self/ns/net", &st) != 0) return "";
  return std::to_string(static_cast<unsigned long long>(st.st_ino));
}

inline bool shellSucceeds(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

/// A child process with stdout and stderr redirected to files.
struct Child {
  pid_t pid = -1;
  std::string stdout_path;
  std::string stderr_path;
};

inline Child spawn(const std::vector<std::string>& argv, const std::string& log_stem) {
  Child c;
  c.stdout_path = log_stem + ".stdout";
  c.stderr_path = log_stem + ".stderr";
  c.pid = fork();
  if (c.pid == 0) {
    const int out = open(c.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(c.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return c;
}

/// Exit code of the child, -1 if it did not exit normally within timeout (it is then killed).
inline int waitExit(const Child& c, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(c.pid, SIGKILL);
  waitpid(c.pid, &status, 0);
  return -1;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

enum class NetnsRole {
  kChild,        ///< inside the private namespace, loopback multicast set up: run the test
  kParent,       ///< the child ran (and reported) the test
  kUnavailable,  ///< no `unshare -n` here
};

/// In the parent: re-runs `test_filter` of this executable under `unshare -n` and checks that it
/// passed. In the child: sets up loopback multicast.
inline NetnsRole enterPrivateNetns(const std::string& test_filter) {
  if (const char* parent = std::getenv(kParentNetnsEnv); parent != nullptr) {
    const bool isolated = netnsInode() != parent;
    EXPECT_TRUE(isolated) << "refusing to use multicast outside a private network namespace";
    const bool ok = isolated && shellSucceeds("ip link set lo up && ip link set lo multicast on && "
                                              "ip route add 224.0.0.0/4 dev lo");
    EXPECT_TRUE(ok) << "could not set up multicast on the namespace's loopback";
    return ok ? NetnsRole::kChild : NetnsRole::kParent;
  }
  if (!shellSucceeds("unshare -n sh -c 'ip link set lo up && ip link set lo multicast on && "
                     "ip route add 224.0.0.0/4 dev lo' >/dev/null 2>&1"))
    return NetnsRole::kUnavailable;
  char self[4096] = {};
  const ssize_t len = readlink("/proc/self/exe", self, sizeof(self) - 1);
  EXPECT_GT(len, 0);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv(kParentNetnsEnv, netnsInode().c_str(), 1);
    const std::string filter = "--gtest_filter=" + test_filter;
    execlp("unshare", "unshare", "-n", self, filter.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the test inside the namespace failed (its output is above), wait status " << status;
  return NetnsRole::kParent;
}

}  // namespace cosmik::testing

#define COSMIK_RUN_IN_PRIVATE_NETNS(test_filter)                                                       \
  do {                                                                                                  \
    const ::cosmik::testing::NetnsRole role_ = ::cosmik::testing::enterPrivateNetns(test_filter);      \
    if (role_ == ::cosmik::testing::NetnsRole::kUnavailable)                                           \
      GTEST_SKIP() << "needs `unshare -n` (root or user namespaces) and `ip` to isolate multicast";    \
    if (role_ == ::cosmik::testing::NetnsRole::kParent) return;                                        \
  } while (false)
