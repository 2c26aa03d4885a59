#include "drivers/can/loopback_datagram.hpp"

#include <gtest/gtest.h>

#include <array>
#include <span>
#include <vector>

namespace cosmik::can {
namespace {

CanFrame fdFrame() {
  CanFrame f;
  f.id = 0x1ABCDE;
  f.extended = true;
  f.fd = true;
  f.brs = true;
  f.len = 12;
  for (std::uint8_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  return f;
}

std::vector<std::uint8_t> encoded(std::span<const CanFrame> frames, std::uint8_t sender) {
  LoopbackDatagram buf{};
  const std::size_t n = encodeLoopbackDatagram(frames, sender, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::vector<std::uint8_t> encoded(const CanFrame& f, std::uint8_t sender) { return encoded({&f, 1}, sender); }

using Frames = std::array<CanFrame, kLoopbackMaxFramesPerDatagram>;

/// Parses `d` expecting exactly one frame.
bool parseOne(std::span<const std::uint8_t> d, CanFrame& out, std::uint8_t& sender) {
  Frames frames;
  frames[0] = out;
  const std::size_t n = parseLoopbackDatagram(d, frames, sender);
  out = frames[0];
  return n == 1;
}

TEST(LoopbackDatagram, EncodesTheDocumentedLayout) {
  CanFrame f;
  f.id = 0x123;
  f.len = 2;
  f.data[0] = 0x55;
  f.data[1] = 0x66;
  const std::vector<std::uint8_t> expected = {'C', 'K', 1, 0x00, 3, 2, 0x23, 0x01, 0, 0, 0x55, 0x66};
  EXPECT_EQ(encoded(f, 3), expected);
  EXPECT_EQ(encoded(fdFrame(), 0)[3], 0x07);  // extended | FD | BRS
}

TEST(LoopbackDatagram, ParseInvertsEncode) {
  const CanFrame in = fdFrame();
  const std::vector<std::uint8_t> d = encoded(in, 9);
  CanFrame out;
  std::uint8_t sender = 0;
  ASSERT_TRUE(parseOne(d, out, sender));
  EXPECT_EQ(sender, 9);
  EXPECT_EQ(out.id, in.id);
  EXPECT_TRUE(out.extended && out.fd && out.brs);
  EXPECT_FALSE(out.esi);
  EXPECT_EQ(out.len, in.len);
  EXPECT_EQ(out.data, in.data);
  EXPECT_EQ(out.rx_timestamp.count(), 0);
}

TEST(LoopbackDatagram, RejectsMalformedDatagramsAndLeavesTheFrameAlone) {
  const std::vector<std::uint8_t> good = encoded(fdFrame(), 1);
  auto mutated = [&](std::size_t i, std::uint8_t v) {
    std::vector<std::uint8_t> d = good;
    d[i] = v;
    return d;
  };
  const std::vector<std::vector<std::uint8_t>> bad = {
      {},                                   // empty
      {good.begin(), good.begin() + 9},     // shorter than the header
      {good.begin(), good.end() - 1},       // one data byte missing
      mutated(0, 'X'), mutated(1, 'X'),     // magic
      mutated(2, 2),                        // version
      mutated(5, 13),                       // length byte disagrees with the size
      mutated(9, 0x20),                     // id above 29 bits
      mutated(3, 0x04),                     // BRS on a classic frame (and 12 bytes)
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    CanFrame out;
    out.id = 0x77;
    std::uint8_t sender = 42;
    EXPECT_FALSE(parseOne(bad[k], out, sender)) << "case " << k;
    EXPECT_EQ(out.id, 0x77u) << "case " << k;
    EXPECT_EQ(sender, 42) << "case " << k;
  }
}

TEST(LoopbackDatagram, IgnoresUnassignedFlagBitsAndRejectsInvalidFdLength) {
  std::vector<std::uint8_t> d = encoded(fdFrame(), 1);
  d[3] |= 0xF8;
  CanFrame out;
  std::uint8_t sender = 0;
  EXPECT_TRUE(parseOne(d, out, sender));

  std::vector<std::uint8_t> odd = encoded(fdFrame(), 1);
  odd[5] = 13;  // not an FD length, size adjusted to match
  odd.push_back(0);
  EXPECT_FALSE(parseOne(odd, out, sender));
}

TEST(LoopbackDatagram, ABurstIsItsRecordsBackToBackAndParsesInOrder) {
  std::vector<CanFrame> burst;
  for (std::uint32_t k = 0; k < 7; ++k) {
    CanFrame f = k % 2 == 0 ? fdFrame() : CanFrame{};
    f.id = k % 2 == 0 ? 0x1000 + k : 0x10 + k;
    f.len = k % 2 == 0 ? 12 : static_cast<std::uint8_t>(k);
    f.data[0] = static_cast<std::uint8_t>(k);
    burst.push_back(f);
  }
  const std::vector<std::uint8_t> d = encoded(burst, 4);
  std::vector<std::uint8_t> concatenated;
  for (const CanFrame& f : burst) {
    const std::vector<std::uint8_t> one = encoded(f, 4);
    concatenated.insert(concatenated.end(), one.begin(), one.end());
  }
  EXPECT_EQ(d, concatenated);

  Frames out;
  std::uint8_t sender = 0;
  ASSERT_EQ(parseLoopbackDatagram(d, out, sender), burst.size());
  EXPECT_EQ(sender, 4);
  for (std::size_t k = 0; k < burst.size(); ++k) {
    EXPECT_EQ(out[k].id, burst[k].id) << k;
    EXPECT_EQ(out[k].fd, burst[k].fd) << k;
    EXPECT_EQ(out[k].len, burst[k].len) << k;
    EXPECT_EQ(out[k].data, burst[k].data) << k;
  }
}

TEST(LoopbackDatagram, ABurstWithOneBadRecordIsRejectedWhole) {
  const std::vector<CanFrame> burst(3, fdFrame());
  const std::vector<std::uint8_t> good = encoded(burst, 2);
  const std::size_t second = kLoopbackHeaderBytes + 12;
  auto mutated = [&](std::size_t i, std::uint8_t v) {
    std::vector<std::uint8_t> d = good;
    d[i] = v;
    return d;
  };
  std::vector<std::uint8_t> trailing = good;
  trailing.push_back('C');  // a partial record after the last
  std::vector<std::uint8_t> too_many;
  for (std::size_t k = 0; k <= kLoopbackMaxFramesPerDatagram; ++k) {
    const std::vector<std::uint8_t> one = encoded(fdFrame(), 2);
    too_many.insert(too_many.end(), one.begin(), one.end());
  }
  const std::vector<std::vector<std::uint8_t>> bad = {
      mutated(second, 'X'),      // the second record's magic
      mutated(second + 4, 3),    // the second record names another sender
      mutated(second + 5, 64),   // the second record's length overruns the datagram
      {good.begin(), good.end() - 1},
      trailing,
      too_many,
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    Frames out;
    out[0].id = 0x77;
    std::uint8_t sender = 42;
    EXPECT_EQ(parseLoopbackDatagram(bad[k], out, sender), 0u) << "case " << k;
    EXPECT_EQ(out[0].id, 0x77u) << "case " << k;
    EXPECT_EQ(sender, 42) << "case " << k;
  }
}

}  // namespace
}  // namespace cosmik::can
