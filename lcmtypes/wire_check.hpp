#pragma once
// Bounds check of an encoded cosmik message before it is decoded. LCM 1.3.1's generated
// decode() resizes each array to the count read from the wire before it knows whether the
// bytes exist (an empty inner dimension consumes none), and a string length of 0 makes it read
// out of bounds; one hostile datagram could allocate gigabytes or crash the receiver. This walks
// the wire format without allocating and refuses negative counts, counts above the documented
// MAX_*, strings longer than MAX_STRING_LENGTH or with a NUL inside, truncation and trailing bytes.
#include <cstdint>
#include <cstring>

#include "cosmik/black_box_cycle_t.hpp"
#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "cosmik/operator_auth_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/rollouts_t.hpp"
#include "cosmik/scene_t.hpp"
#include "cosmik/status_t.hpp"

namespace cosmik::lcmtypes {

struct WireCheck {
  bool ok = false;
  const char* reason = "";  ///< static string, "" when ok
};

/// Sequential reader of LCM's big-endian wire format; remembers the first failure.
class WireReader {
 public:
  WireReader(const void* buf, int len) : p_(static_cast<const std::uint8_t*>(buf)), len_(len < 0 ? 0 : len) {}

  bool fingerprint(std::int64_t expected) {
    std::int64_t v = 0;
    if (!readBigEndian(8, &v)) return false;
    return v == expected || fail("fingerprint of another type");
  }
  /// `count` elements of `elem_bytes` each.
  bool skip(std::int64_t count, std::int64_t elem_bytes = 1) {
    if (!ok_) return false;
    const std::int64_t bytes = count * elem_bytes;
    if (bytes < 0 || bytes > len_ - pos_) return fail("truncated");
    pos_ += bytes;
    return true;
  }
  /// An int32 array count in [0, max].
  bool count(int max, int* n) {
    std::int64_t v = 0;
    if (!readBigEndian(4, &v)) return false;
    const auto c = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    if (c < 0 || c > max) return fail("array count negative or above its MAX");
    *n = c;
    return true;
  }
  /// A string of at most max_chars characters (wire: int32 length incl. NUL, bytes, NUL).
  bool string(int max_chars) {
    std::int64_t v = 0;
    if (!readBigEndian(4, &v)) return false;
    const auto n = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    if (n < 1 || n - 1 > max_chars) return fail("string length zero or above MAX_STRING_LENGTH");
    if (n > len_ - pos_) return fail("truncated");
    if (p_[pos_ + n - 1] != 0) return fail("string not NUL-terminated");
    // LCM's encode() writes strlen() characters but getEncodedSize() counts size(): a decoded
    // NUL inside a string would re-encode short, leaving bytes of the buffer unwritten.
    if (std::memchr(p_ + pos_, 0, static_cast<std::size_t>(n - 1)) != nullptr)
      return fail("string holds a NUL before its end");
    pos_ += n;
    return true;
  }
  bool strings(int count, int max_chars) {
    for (int i = 0; i < count; ++i) {
      if (!string(max_chars)) return false;
    }
    return ok_;
  }
  /// An embedded operator_auth_t (no fingerprint of its own): client, counter, mac.
  bool auth() { return string(operator_auth_t::MAX_STRING_LENGTH) && skip(1, 8) && skip(32, 1); }
  [[nodiscard]] WireCheck finish() {
    if (ok_ && pos_ != len_) fail("trailing bytes");
    return {ok_, ok_ ? "" : reason_};
  }

 private:
  bool fail(const char* reason) {
    if (ok_) reason_ = reason;
    ok_ = false;
    return false;
  }
  bool readBigEndian(int bytes, std::int64_t* out) {
    if (!ok_) return false;
    if (bytes > len_ - pos_) return fail("truncated");
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p_[pos_ + i];
    pos_ += bytes;
    *out = static_cast<std::int64_t>(v);
    return true;
  }

  const std::uint8_t* p_;
  std::int64_t len_;
  std::int64_t pos_ = 0;
  bool ok_ = true;
  const char* reason_ = "";
};

// Field order and sizes follow the .lcm files; wire_check_test.cpp checks each against
// getEncodedSize() of the generated code.

inline WireCheck checkWire(const void* buf, int len, const human_keypoints_t*) {
  using M = human_keypoints_t;
  WireReader r(buf, len);
  int n = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(1, 8) && r.string(M::MAX_STRING_LENGTH) && r.skip(1, 8) &&
         r.string(M::MAX_STRING_LENGTH) && r.count(M::MAX_KEYPOINTS, &n) && r.strings(n, M::MAX_STRING_LENGTH) &&
         r.skip(n, 2 + 3 * 8 + 4));
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const human_capsules_t*) {
  using M = human_capsules_t;
  WireReader r(buf, len);
  int n = 0, n_std = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(1, 8) && r.string(M::MAX_STRING_LENGTH) && r.skip(1, 8) &&
         r.string(M::MAX_STRING_LENGTH) && r.count(M::MAX_CAPSULES, &n) && r.skip(n, 3 * 8 + 3 * 8 + 8 + 1) &&
         r.count(M::MAX_CAPSULES, &n_std) && r.skip(n_std, 8));
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const scene_t*) {
  using M = scene_t;
  WireReader r(buf, len);
  int nc = 0, ns = 0, nb = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(2, 8) && r.string(M::MAX_STRING_LENGTH) &&
         r.count(M::MAX_CAPSULES, &nc) && r.skip(nc, 3 * 8 + 3 * 8 + 8) && r.count(M::MAX_SPHERES, &ns) &&
         r.skip(ns, 3 * 8 + 8) && r.count(M::MAX_BOXES, &nb) && r.skip(nb, 3 * 8 + 4 * 8 + 3 * 8) && r.auth());
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const goal_t*) {
  using M = goal_t;
  WireReader r(buf, len);
  int n = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(2, 8) && r.skip(1, 1) && r.string(M::MAX_STRING_LENGTH) &&
         r.skip(3 + 4 + 2, 8) && r.count(M::MAX_JOINTS, &n) && r.skip(n, 8) && r.skip(1, 8) && r.auth());
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const command_t*) {
  using M = command_t;
  WireReader r(buf, len);
  (void)(r.fingerprint(M::getHash()) && r.skip(1, 8) && r.skip(1, 1) && r.auth());
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const robot_state_t*) {
  using M = robot_state_t;
  WireReader r(buf, len);
  int n = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(2, 8) && r.skip(1, 1) && r.count(M::MAX_JOINTS, &n) &&
         r.skip(4 * n, 8) && r.skip(3, 8));  // joint arrays, safety layer
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const plan_t*) {
  using M = plan_t;
  WireReader r(buf, len);
  int stages = 0, joints = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(3, 8) && r.skip(1, 1) && r.skip(1, 4) && r.skip(1, 8) &&
         r.count(M::MAX_STAGES, &stages) && r.count(M::MAX_JOINTS, &joints) &&
         r.skip(3 * std::int64_t{stages} * joints, 8) && r.skip(5 + 4 + 2, 8));
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const rollouts_t*) {
  using M = rollouts_t;
  WireReader r(buf, len);
  int rollouts = 0, stages = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(3, 8) && r.count(M::MAX_ROLLOUTS, &rollouts) &&
         r.count(M::MAX_STAGES, &stages) && r.skip(std::int64_t{rollouts} * stages * 3, 8) &&
         r.skip(2 * std::int64_t{rollouts}, 8));
  return r.finish();
}

inline WireCheck checkWire(const void* buf, int len, const status_t*) {
  using M = status_t;
  WireReader r(buf, len);
  (void)(r.fingerprint(M::getHash()) && r.skip(2, 8) && r.skip(1, 1) && r.skip(1, 4) && r.skip(1, 1) &&
         r.string(M::MAX_STRING_LENGTH) &&
         r.skip(1 + 1 + 4 + 1 + 3, 8) &&  // period, cycles, 4 latencies, missed, 3 plan times
         r.skip(2 + 5, 8) &&              // CAN counters, rejection counters
         r.string(M::MAX_STRING_LENGTH) && r.skip(5, 8) &&  // ages
         r.skip(1, 8) && r.skip(1, 1) && r.skip(1 + 2 + 1, 8) && r.skip(1, 1) &&  // goal, keypoints, phase
         r.skip(3, 8) && r.skip(1, 4) &&  // contact guard counters, predicted capsules
         r.skip(1, 8) && r.string(M::MAX_STRING_LENGTH) && r.skip(1, 8) &&  // trust boundary
         r.skip(2, 8) &&  // unexpected CAN frames
         r.skip(3 + 2, 8) && r.skip(1, 1) && r.skip(1, 8) &&  // safety layer
         r.string(M::MAX_STRING_LENGTH));  // black box
  return r.finish();
}

/// n_joints at most robot_state_t.MAX_JOINTS, like every joint array the daemon publishes.
inline WireCheck checkWire(const void* buf, int len, const black_box_cycle_t*) {
  using M = black_box_cycle_t;
  WireReader r(buf, len);
  int n = 0;
  (void)(r.fingerprint(M::getHash()) && r.skip(2, 8) && r.skip(1, 1) && r.skip(1, 4) && r.skip(1, 1) && r.skip(1, 4) &&
         r.count(robot_state_t::MAX_JOINTS, &n) && r.skip(8 * n, 8) &&
         r.skip(1 + 5, 8) && r.skip(1, 1));  // plan, safety layer
  return r.finish();
}

/// checkWire, then decode into `out` (left untouched when the check fails).
template <class Msg>
[[nodiscard]] WireCheck decodeChecked(const void* buf, int len, Msg& out) {
  const WireCheck check = checkWire(buf, len, static_cast<const Msg*>(nullptr));
  if (!check.ok) return check;
  if (out.decode(buf, 0, len) != len) return {false, "decode failed"};
  return check;
}

}  // namespace cosmik::lcmtypes
