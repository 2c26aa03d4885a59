// cosmik-human: scripted human motion over LCM, as a markerless pose estimator would publish it.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "tools/human/frame_source.hpp"
#include "tools/common/stop_signal.hpp"
#include "tools/common/wall_clock.hpp"
#include "tools/human/publisher.hpp"
#include "tools/human/start_on_signal.hpp"

namespace {
std::atomic<bool> g_script_started{false};
extern "C" void onStartSignal(int) { g_script_started.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace cosmik::human;
  CLI::App app{"Scripted human motion published over LCM like a pose estimator (jitter, latency, drops)"};
  std::vector<std::string> script{"block-rest"};
  std::string output = "capsules";
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  ScriptedSourceOptions source_options;
  ScriptOptions script_options;
  NoiseOptions noise;
  PublishOptions publish;
  std::vector<double> latency_ms{30.0, 50.0};
  bool print = false;
  bool start_on_sigusr1 = false;
  app.add_option("--script", script, "stand | block-rest | bins | ring | ring-gap | replay FILE (.csv or .json)")->expected(1, 2);
  app.add_option("--output", output, "capsules (default body model) or keypoints")
      ->check(CLI::IsMember({"capsules", "keypoints"}));
  app.add_option("--seconds", source_options.seconds, "capture this long, 0 = until SIGINT/SIGTERM (replay: to its end)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rate-hz", source_options.rate_hz, "capture rate [Hz]")->check(CLI::Range(1.0, 200.0));
  app.add_option("--period-s", script_options.period_s, "cycle of block-rest and bins [s]");
  std::vector<double> shift_m{0.0, 0.0, 0.0};
  app.add_option("--shift-m", shift_m,
                 "DX,DY,DZ: moves the scripted person (a robot cell's person_shift_m, tools/pick_place/cells) [m]")
      ->expected(3)
      ->delimiter(',');
  app.add_option("--start-delay-s", publish.start_delay_s, "wait before the first frame [s]")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", noise.seed, "seed of the estimator noise");
  app.add_option("--noise-std-m", noise.position_std_m, "keypoint jitter, 1 sigma per axis [m]")->check(CLI::NonNegativeNumber);
  app.add_option("--latency-ms", latency_ms, "capture-to-publish latency range MIN MAX [ms]")->expected(2)->capture_default_str();
  app.add_option("--drop-rate", noise.drop_probability, "probability a frame is lost")->check(CLI::Range(0.0, 1.0));
  app.add_option("--low-confidence-rate", noise.low_confidence_probability,
                 "probability a keypoint is detected with low confidence")->check(CLI::Range(0.0, 1.0));
  app.add_option("--lcm-url", lcm_url, "LCM provider URL");
  app.add_option("--capsules-channel", publish.capsules_channel, "channel of human_capsules_t");
  app.add_option("--keypoints-channel", publish.keypoints_channel, "channel of human_keypoints_t");
  app.add_option("--truth-channel", publish.truth_channel,
                 "channel of the noise-free capsules at capture time, for observers (\"\": none)")
      ->capture_default_str();
  app.add_flag("--start-on-sigusr1", start_on_sigusr1,
               "keep the script's first pose until SIGUSR1, then play it from its beginning (frames go out throughout)");
  app.add_flag("--print", print, "write every published frame to stdout, one line each");
  CLI11_PARSE(app, argc, argv);
  script_options.shift_m = Eigen::Vector3d(shift_m[0], shift_m[1], shift_m[2]);
  noise.latency_min_s = latency_ms[0] / 1000.0;
  noise.latency_max_s = latency_ms[1] / 1000.0;
  source_options.output = output == "keypoints" ? OutputKind::kKeypoints : OutputKind::kCapsules;
  publish.print = print ? stdout : nullptr;

  try {
    // utime is the capture time on the wall clock, as an estimator stamps its images.
    const std::int64_t origin_us = cosmik::tools::wallClockUs() + std::llround(publish.start_delay_s * 1e6);
    std::unique_ptr<FrameSource> source;
    if (script[0] == "replay") {
      if (script.size() != 2) throw std::invalid_argument("--script replay needs a FILE");
      if (start_on_sigusr1) throw std::invalid_argument("--start-on-sigusr1: a replay keeps its recorded times");
      if (source_options.output != OutputKind::kCapsules)
        throw std::invalid_argument("--script replay publishes the recorded capsules; --output keypoints does not apply");
      source = std::make_unique<ReplayFrameSource>(loadRecording(script[1]), origin_us, source_options.seconds);
    } else {
      if (script.size() != 1) throw std::invalid_argument("--script " + script[0] + " takes no FILE");
      source_options.utime_origin_us = origin_us;
      std::unique_ptr<MotionScript> motion = makeMotionScript(script[0], script_options);
      if (start_on_sigusr1) {
        motion = std::make_unique<StartOnSignal>(std::move(motion), g_script_started);
        struct sigaction sa {};
        sa.sa_handler = onStartSignal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGUSR1, &sa, nullptr);
      }
      source = std::make_unique<ScriptedFrameSource>(std::move(motion), source_options, noise);
    }
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) throw std::runtime_error("LCM could not open " + lcm_url);

    cosmik::tools::installStopSignalHandlers();
    const PublishSummary summary = runPublisher(*source, lcm, publish, cosmik::tools::stopFlag());
    std::fprintf(stderr, "%s\n", summary.text().c_str());
    return summary.failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-human: %s\n", e.what());
    return 1;
  }
}
