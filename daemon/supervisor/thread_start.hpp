#pragma once
// Starting one of the daemon's threads: the thread sets itself up (name, scheduling, affinity,
// its own objects) and reports through a promise; the starter waits for that report.
#include <future>
#include <thread>
#include <utility>

#include "rt/thread_setup.hpp"

namespace cosmik::daemon {

/// Starts `thread` running `body`, which must fulfil `ready` once its setup is done. Returns the
/// setup's warnings, or joins the thread and rethrows the setup's failure.
template <class Body>
rt::SetupWarnings startAndAwaitSetup(std::thread& thread, std::promise<rt::SetupWarnings>& ready, Body&& body) {
  std::future<rt::SetupWarnings> setup = ready.get_future();
  thread = std::thread(std::forward<Body>(body));
  try {
    return setup.get();
  } catch (...) {
    thread.join();
    throw;
  }
}

}  // namespace cosmik::daemon
