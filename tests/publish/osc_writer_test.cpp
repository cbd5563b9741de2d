#include "publish/osc_writer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "tests/support/osc_decode.hpp"

namespace sparsebody {
namespace {

using testing::OscMessage;

TEST(OscWriter, EveryTypeDecodesWithLiblo) {
  std::array<std::byte, 256> buffer{};
  OscMessageWriter m(buffer, "/a/b", "ihfs");
  m.i(-7).h(1234567890123LL).f(1.5f).s("HipsX");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m.bytes().size() % 4, 0u);
  OscMessage d;
  ASSERT_TRUE(testing::decode_osc_message(m.bytes().data(), m.bytes().size(), d));
  EXPECT_EQ(d.address, "/a/b");
  EXPECT_EQ(d.types, "ihfs");
  EXPECT_EQ(d.args[0].i, -7);
  EXPECT_EQ(d.args[1].i, 1234567890123LL);
  EXPECT_EQ(d.args[2].f, 1.5);
  EXPECT_EQ(d.args[3].s, "HipsX");
}

TEST(OscWriter, StringsOfEveryLengthArePaddedToFour) {
  std::array<std::byte, 256> buffer{};
  for (std::size_t n = 0; n < 9; ++n) {
    const std::string s(n, 'x');
    OscMessageWriter m(buffer, "/s", "s");
    m.s(s);
    ASSERT_TRUE(m.ok());
    // address "/s\0\0" (4), ",s\0\0" (4), the string with at least one NUL, to a multiple of 4
    EXPECT_EQ(m.bytes().size(), 8 + (n / 4 + 1) * 4) << n;
    OscMessage d;
    ASSERT_TRUE(testing::decode_osc_message(m.bytes().data(), m.bytes().size(), d));
    EXPECT_EQ(d.args[0].s, s);
  }
}

TEST(OscWriter, MismatchesAndOverflowsMakeABadMessage) {
  std::array<std::byte, 256> buffer{};
  EXPECT_FALSE(OscMessageWriter(buffer, "/x", "if").i(1).ok());        // an argument short
  EXPECT_FALSE(OscMessageWriter(buffer, "/x", "i").f(1.0f).ok());      // the wrong type
  EXPECT_FALSE(OscMessageWriter(buffer, "/x", "i").i(1).i(2).ok());    // one too many
  EXPECT_FALSE(OscMessageWriter(buffer, "no-slash", "i").i(1).ok());   // not an OSC address
  std::array<std::byte, 16> small{};
  OscMessageWriter m(small, "/long/address", "fff");
  m.f(1).f(2).f(3);
  EXPECT_FALSE(m.ok());
  EXPECT_TRUE(m.bytes().empty());
}

TEST(OscBundler, SplitsAtTheLimitAndKeepsEveryMessageInOrder) {
  std::vector<std::byte> bundle(512);
  OscBundler bundler(bundle);
  std::vector<std::vector<std::byte>> datagrams;
  const auto emit = [&](std::span<const std::byte> d) { datagrams.emplace_back(d.begin(), d.end()); };
  std::array<std::byte, 128> scratch{};
  for (int k = 0; k < 30; ++k) {
    OscMessageWriter m(scratch, "/VMC/Ext/Bone/Pos", "sfffffff");
    m.s("RightUpperLeg").f(static_cast<float>(k)).f(0).f(0).f(0).f(0).f(0).f(1);
    ASSERT_TRUE(bundler.add(m.bytes(), emit));
  }
  bundler.flush(emit);
  ASSERT_GE(datagrams.size(), 5u);  // 80 bytes each: at most 6 in 512
  std::vector<OscMessage> all;
  for (const auto& d : datagrams) {
    EXPECT_LE(d.size(), 512u);
    ASSERT_TRUE(testing::decode_osc_packet(d, all));
  }
  ASSERT_EQ(all.size(), 30u);
  for (int k = 0; k < 30; ++k) EXPECT_EQ(all[static_cast<std::size_t>(k)].args[1].f, k);
}

TEST(OscBundler, RefusesAMessageLargerThanABundle) {
  std::vector<std::byte> bundle(64);
  OscBundler bundler(bundle);
  std::vector<std::byte> big(60);
  int emitted = 0;
  EXPECT_FALSE(bundler.add(big, [&](auto) { ++emitted; }));
  bundler.flush([&](auto) { ++emitted; });
  EXPECT_EQ(emitted, 0);  // an empty bundle is not sent
}

}  // namespace
}  // namespace sparsebody
