#pragma once
// Savitzky-Golay smoothing of a control sequence across its stages: each stage becomes the value
// at its centre of the least-squares polynomial of degree p through the 2 m + 1 stages around it.
// Unlike a moving average it keeps polynomial trends up to degree p (a ramp stays a ramp, a peak
// keeps most of its height) while the stage-to-stage steps that MPPI's weighted average leaves
// shrink. Before stage 0 stand the stages already executed (history), after the last one its own
// value repeats, so the first stage stays continuous with what the arm has been doing.
#include <vector>

namespace cosmik::mppi {

class SavitzkyGolayFilter {
 public:
  SavitzkyGolayFilter() = default;
  /// Window 2 half_window + 1 stages, polynomial degree `order` < 2 half_window + 1, on sequences
  /// of `stages` x `dof`. half_window 0: off. Allocates; nothing after this does.
  SavitzkyGolayFilter(int half_window, int order, int dof, int stages);

  [[nodiscard]] bool enabled() const { return m_ > 0; }
  /// The weights applied to stages t - m .. t + m. [-]
  [[nodiscard]] const std::vector<double>& coefficients() const { return c_; }

  /// Stages that left the front of the sequence (executed), `count` rows of dof, oldest first.
  void pushHistory(const float* rows, int count);
  /// Forgets the history (zeros: an arm at rest).
  void clearHistory();
  /// Smooths seq[stage][joint] in place.
  void apply(float* seq);

 private:
  int m_ = 0;
  int dof_ = 0;
  int stages_ = 0;
  std::vector<double> c_;        ///< 2 m + 1 weights
  std::vector<float> history_;   ///< m rows of dof, oldest first
  std::vector<float> padded_;    ///< (m + stages + m) rows of dof
};

}  // namespace cosmik::mppi
