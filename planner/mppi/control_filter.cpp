#include "planner/mppi/control_filter.hpp"

#include <algorithm>
#include <cstddef>

#include <Eigen/Dense>

namespace cosmik::mppi {

SavitzkyGolayFilter::SavitzkyGolayFilter(int half_window, int order, int dof, int stages)
    : m_(half_window), dof_(dof), stages_(stages) {
  if (m_ <= 0) return;
  // Least squares of a degree-p polynomial in the offset i on the window i = -m..m: its value at
  // i = 0 is the first row of (A^T A)^-1 A^T applied to the samples, A_ij = i^j.
  const int w = 2 * m_ + 1;
  Eigen::MatrixXd A(w, order + 1);
  for (int i = 0; i < w; ++i) {
    double x = 1.0;
    for (int j = 0; j <= order; ++j, x *= static_cast<double>(i - m_)) A(i, j) = x;
  }
  const Eigen::MatrixXd fit = (A.transpose() * A).ldlt().solve(A.transpose());
  c_.resize(static_cast<std::size_t>(w));
  for (int i = 0; i < w; ++i) c_[static_cast<std::size_t>(i)] = fit(0, i);
  history_.assign(static_cast<std::size_t>(m_) * dof_, 0.f);
  padded_.assign(static_cast<std::size_t>(2 * m_ + stages_) * dof_, 0.f);
}

void SavitzkyGolayFilter::pushHistory(const float* rows, int count) {
  if (m_ <= 0 || count <= 0) return;
  const std::ptrdiff_t keep = std::max(0, m_ - count);  // old rows that stay, at the front
  const int take = std::min(count, m_);                   // newest rows of `rows`
  std::copy(history_.end() - keep * dof_, history_.end(), history_.begin());
  std::copy(rows + static_cast<std::ptrdiff_t>(count - take) * dof_, rows + static_cast<std::ptrdiff_t>(count) * dof_,
            history_.begin() + keep * dof_);
}

void SavitzkyGolayFilter::clearHistory() { std::fill(history_.begin(), history_.end(), 0.f); }

void SavitzkyGolayFilter::apply(float* seq) {
  if (m_ <= 0) return;
  const std::size_t row = static_cast<std::size_t>(dof_);
  std::copy(history_.begin(), history_.end(), padded_.begin());
  std::copy(seq, seq + static_cast<std::size_t>(stages_) * row, padded_.begin() + static_cast<std::ptrdiff_t>(m_ * row));
  for (int i = 0; i < m_; ++i)
    std::copy(seq + (stages_ - 1) * row, seq + stages_ * row, padded_.begin() + static_cast<std::ptrdiff_t>((m_ + stages_ + i) * row));
  const int w = 2 * m_ + 1;
  for (int t = 0; t < stages_; ++t)
    for (int j = 0; j < dof_; ++j) {
      double s = 0.0;
      for (int i = 0; i < w; ++i) s += c_[static_cast<std::size_t>(i)] * padded_[(t + i) * row + j];
      seq[t * row + j] = static_cast<float>(s);
    }
}

}  // namespace cosmik::mppi
