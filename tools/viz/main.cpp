// cosmik-viz: a live 3D view of cosmikd in the browser. Subscribes to the daemon's LCM channels
// (or plays an LCM log), builds each frame with the project's kinematics and pushes it to the page
// over a WebSocket at display rate. It only listens: nothing it does reaches the daemon.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "daemon/config/daemon_config.hpp"
#include "tools/viz/channel_store.hpp"
#include "tools/viz/listen_address.hpp"
#include "tools/viz/log_playback.hpp"
#include "tools/viz/view_frame.hpp"
#include "tools/viz/web_root.hpp"
#include "tools/common/stop_signal.hpp"
#include "tools/common/wall_clock.hpp"
#include "tools/viz/web_server.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cosmik;
using Clock = std::chrono::steady_clock;

/// The live input: subscribed to the channels the store draws, received datagrams into the
/// store on a thread of its own (the lock is held only to append). Subscribes only, never publishes.
class LiveInput {
 public:
  LiveInput(const std::string& url, std::mutex& mutex, viz::ChannelStore& store) : lcm_(url), mutex_(mutex), store_(store) {
    if (!lcm_.good()) throw std::runtime_error("--lcm-url: LCM could not open '" + url + "'");
    for (const std::string& channel : store.channels()) lcm_.subscribe(channel, &LiveInput::onMessage, this);
    thread_ = std::thread([this] {
      while (!stop_.load()) lcm_.handleTimeout(100);
    });
  }
  ~LiveInput() {
    stop_.store(true);
    thread_.join();
  }
  LiveInput(const LiveInput&) = delete;
  LiveInput& operator=(const LiveInput&) = delete;

 private:
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    std::lock_guard lock(mutex_);
    store_.accept(channel, tools::wallClockUs(), rbuf->data, static_cast<int>(rbuf->data_size));
  }

  lcm::LCM lcm_;
  std::mutex& mutex_;
  viz::ChannelStore& store_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cosmik-viz: the arm, the people, the plan and the margins, live in a browser"};
  std::string config_path = "/etc/cosmik/cosmikd.yaml";
  std::string listen_text = "127.0.0.1:8765";
  std::string lcm_url;
  std::string log_path;
  std::string web_root = viz::defaultWebRoot();
  double rate_hz = 20.0;
  double history_s = 60.0;
  app.add_option("--config", config_path, "the daemon's YAML config: its robot, static scene, channels and human settings")
      ->capture_default_str();
  app.add_option("--listen", listen_text, "IPv4 ADDR:PORT to serve the page on (keep it on localhost; tunnel to it)")
      ->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: the config's lcm.url)");
  app.add_option("--log", log_path, "play this LCM log (lcm-logger's, or a black box) instead of live traffic");
  app.add_option("--rate-hz", rate_hz, "frames per second pushed to each page")->capture_default_str();
  app.add_option("--history-s", history_s, "live: seconds of messages kept (the strip chart shows the last 30)")
      ->capture_default_str();
  app.add_option("--web-root", web_root, "directory of the bundled page")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    if (!(rate_hz > 0.0 && rate_hz <= 60.0)) throw std::invalid_argument("--rate-hz: must be in (0, 60], got " + std::to_string(rate_hz));
    if (!(history_s >= 30.0)) throw std::invalid_argument("--history-s: must be >= 30 (the chart's window), got " + std::to_string(history_s));
    if (!fs::is_regular_file(fs::path(web_root) / "index.html"))
      throw std::invalid_argument("--web-root: no index.html in '" + web_root + "' (build the cosmik_viz_web target)");
    const viz::ListenAddress listen = viz::parseListenAddress(listen_text);
    daemon::DaemonConfig config;
    try {
      config = daemon::loadDaemonConfig(config_path);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("--config: ") + e.what());
    }
    if (lcm_url.empty()) lcm_url = config.lcm.url;

    std::mutex mutex;
    viz::ChannelStore store(config.lcm.channels);
    viz::ViewFrameBuilder builder(config, viz::ChartSettings{});
    std::optional<viz::LogPlayback> playback;
    if (!log_path.empty()) {
      const int taken = viz::loadLog(log_path, store);
      const auto [first_us, last_us] = store.timeSpan();
      playback.emplace(first_us, last_us, Clock::now());
      std::fprintf(stderr, "cosmik-viz: %s: %d messages over %.1f s\n", log_path.c_str(), taken,
                   static_cast<double>(last_us - first_us) * 1e-6);
    }
    std::unique_ptr<viz::WebServer> server;
    try {
      server = std::make_unique<viz::WebServer>(listen, web_root, [&](const std::string& text) {
        if (playback) playback->onPageText(text, Clock::now());  // live: a page has nothing to say
      });
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("--listen: ") + e.what());
    }
    std::fprintf(stderr, "cosmik-viz: serving http://%s:%d/ (%s, config %s)\n", listen.address.c_str(), server->port(),
                 playback ? ("log " + log_path).c_str() : ("live, LCM " + lcm_url).c_str(), config_path.c_str());
    if (listen.address.rfind("127.", 0) != 0)
      std::fprintf(stderr, "cosmik-viz: warning: %s is not a loopback address: whoever reaches it sees the cell, "
                           "unauthenticated (an SSH tunnel to 127.0.0.1 keeps it private)\n", listen.address.c_str());
    tools::installStopSignalHandlers();

    std::optional<LiveInput> live;
    if (!playback) live.emplace(lcm_url, mutex, store);

    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    std::int64_t frames = 0;
    for (auto next = Clock::now(); !tools::stopRequested(); next += period) {
      std::this_thread::sleep_until(next);
      const auto now = Clock::now();
      next = std::max(next, now - period);  // after a stall: on at the rate, no burst to catch up
      nlohmann::json frame;
      {
        std::lock_guard lock(mutex);
        const std::int64_t t_us = playback ? playback->position(now) : tools::wallClockUs();
        frame = builder.build(store, t_us);
        if (!playback) store.dropBefore(t_us - static_cast<std::int64_t>(history_s * 1e6));
      }
      frame["source"] = playback ? nlohmann::json{{"kind", "log"}, {"path", log_path}, {"log", playback->state(now)}}
                                 : nlohmann::json{{"kind", "live"}, {"lcm_url", lcm_url}};
      frame["frame"] = frames++;
      server->publish(frame.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    std::fprintf(stderr, "cosmik-viz: %lld frames pushed, %lld skipped for slow pages, %lld datagrams refused\n",
                 static_cast<long long>(frames), static_cast<long long>(server->framesSkipped()),
                 static_cast<long long>(store.rejected()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-viz: %s\n", e.what());
    return 2;
  }
}
