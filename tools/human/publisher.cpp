#include "tools/human/publisher.hpp"

#include <chrono>
#include <cinttypes>
#include <deque>
#include <thread>

#include "daemon/human_input/body_part.hpp"

namespace cosmik::human {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Sleeps until t, waking every 50 ms to notice `stop`. False when stopped.
bool sleepUntil(Clock::time_point t, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    const auto now = Clock::now();
    if (now >= t) return true;
    std::this_thread::sleep_until(std::min(t, now + std::chrono::milliseconds(50)));
  }
  return false;
}

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

}  // namespace

double PublishSummary::rateHz() const {
  const double span_s = last_publish_s - first_publish_s;
  return published >= 2 && span_s > 0.0 ? static_cast<double>(published - 1) / span_s : 0.0;
}

std::string PublishSummary::text() const {
  const std::int64_t frames = published + dropped;
  return format("cosmik-human: published %" PRId64 " frames, dropped %" PRId64 " (%.1f %%), %" PRId64
                " publish errors, rate %.2f Hz over %.2f s",
                published, dropped, frames > 0 ? 100.0 * static_cast<double>(dropped) / static_cast<double>(frames) : 0.0,
                failed, rateHz(), last_publish_s - first_publish_s);
}

std::string frameLine(const HumanFrame& f) {
  if (f.kind == OutputKind::kKeypoints) {
    const human_keypoints_t& m = f.keypoints;
    std::string line = format("seq=%" PRId64 " utime=%" PRId64 " keypoints=%d", m.sequence, m.utime, m.n_keypoints);
    for (std::size_t i = 0; i < m.name.size(); ++i)
      line += format(" %s/%d(%.3f,%.3f,%.3f)c%.2f", m.name[i].c_str(), m.person_id[i], m.p_m[i][0], m.p_m[i][1],
                     m.p_m[i][2], static_cast<double>(m.confidence[i]));
    return line;
  }
  const human_capsules_t& m = f.capsules;
  std::string line = format("seq=%" PRId64 " utime=%" PRId64 " capsules=%d held=%d dropped=%d", m.sequence, m.utime,
                            m.n_capsules, f.build.held, f.build.dropped());
  for (std::size_t i = 0; i < m.radius_m.size(); ++i)
    line += format(" %s(%.3f,%.3f,%.3f)-(%.3f,%.3f,%.3f)r%.3f", std::string(human_input::bodyPartName(m.body_part[i])).c_str(),
                   m.p_a_m[i][0], m.p_a_m[i][1], m.p_a_m[i][2], m.p_b_m[i][0], m.p_b_m[i][1], m.p_b_m[i][2], m.radius_m[i]);
  return line;
}

PublishSummary runPublisher(FrameSource& source, lcm::LCM& lcm, const PublishOptions& options,
                            const std::atomic<bool>& stop) {
  PublishSummary summary;
  const Clock::time_point t0 = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(options.start_delay_s));
  const auto at = [&](double s) { return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  // The estimator's latency can exceed the capture period: frames captured but not yet
  // published wait here, in capture order (their publish times increase by construction).
  std::deque<HumanFrame> pending;
  const auto publishEstimate = [&](const HumanFrame& frame) {
    if (!sleepUntil(at(frame.publish_s), stop)) return false;
    const int rc = frame.kind == OutputKind::kCapsules ? lcm.publish(options.capsules_channel, &frame.capsules)
                                                       : lcm.publish(options.keypoints_channel, &frame.keypoints);
    if (rc != 0) {
      ++summary.failed;
      return true;
    }
    const double now_s = secondsSince(t0);
    if (summary.published++ == 0) summary.first_publish_s = now_s;
    summary.last_publish_s = now_s;
    if (options.print != nullptr) {
      std::fprintf(options.print, "%s\n", frameLine(frame).c_str());
      std::fflush(options.print);
    }
    return true;
  };
  HumanFrame frame;
  bool running = true;
  while (running && !stop.load() && source.next(frame)) {
    while (running && !pending.empty() && pending.front().publish_s <= frame.capture_s) {
      running = publishEstimate(pending.front());
      pending.pop_front();
    }
    if (!running || !sleepUntil(at(frame.capture_s), stop)) break;
    if (!options.truth_channel.empty()) lcm.publish(options.truth_channel, &frame.truth);
    if (frame.dropped) {
      ++summary.dropped;
      continue;
    }
    pending.push_back(frame);
  }
  while (running && !pending.empty()) {
    running = publishEstimate(pending.front());
    pending.pop_front();
  }
  return summary;
}

}  // namespace cosmik::human
