#pragma once
// Messages of one channel in arrival order, each with its receive time, so a view can be built for
// any instant: the newest message at or before it, or every message in a window. The live view
// keeps a trailing window; a log keeps everything, which is what lets the time slider seek.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <iterator>

namespace cosmik::viz {

template <class Msg>
class TimedHistory {
 public:
  struct Entry {
    std::int64_t t_us = 0;  ///< receive time, wall clock (a log's event timestamp). [us]
    Msg msg;
  };

  /// Appends `msg`; a time before the newest entry's (a wall clock stepped back) is taken as the
  /// newest's, so the history stays ordered.
  void push(std::int64_t t_us, Msg msg) {
    if (!entries_.empty()) t_us = std::max(t_us, entries_.back().t_us);
    entries_.push_back({t_us, std::move(msg)});
    ++received_;
  }

  /// The newest entry received at or before `t_us`; nullptr when none.
  [[nodiscard]] const Entry* newestAt(std::int64_t t_us) const {
    const auto it = firstAfter(t_us);
    return it == entries_.begin() ? nullptr : &*std::prev(it);
  }

  /// Calls f(entry) for every entry received in (from_us, to_us], oldest first.
  template <class F>
  void forEachBetween(std::int64_t from_us, std::int64_t to_us, F&& f) const {
    for (auto it = firstAfter(from_us); it != entries_.end() && it->t_us <= to_us; ++it) f(*it);
  }

  /// Calls f(entry) for the newest `n` entries received at or before `t_us`, oldest first.
  template <class F>
  void forEachNewest(std::int64_t t_us, int n, F&& f) const {
    const auto end = firstAfter(t_us);
    auto it = end;
    for (int i = 0; i < n && it != entries_.begin(); ++i) --it;
    for (; it != end; ++it) f(*it);
  }

  void dropBefore(std::int64_t t_us) {
    while (entries_.size() > 1 && entries_[1].t_us <= t_us) entries_.pop_front();
  }

  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] const Entry& front() const { return entries_.front(); }
  [[nodiscard]] const Entry& back() const { return entries_.back(); }
  /// Messages pushed since construction, dropped ones included.
  [[nodiscard]] std::int64_t received() const { return received_; }

 private:
  [[nodiscard]] typename std::deque<Entry>::const_iterator firstAfter(std::int64_t t_us) const {
    return std::upper_bound(entries_.begin(), entries_.end(), t_us,
                            [](std::int64_t t, const Entry& e) { return t < e.t_us; });
  }

  std::deque<Entry> entries_;
  std::int64_t received_ = 0;
};

}  // namespace cosmik::viz
