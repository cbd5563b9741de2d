// core/osc_reader against liblo's encoder (and, for random packets, its decoder): every
// type, bundles nested, each kind of malformation, and thousands of random and mutated
// packets that must never be read out of bounds.
#include "core/osc_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tests/drivers/vmc_input/liblo_encode.hpp"

namespace sparsebody {
namespace {

using testing::Bytes;
using testing::serialise;

std::span<const std::byte> view(const Bytes& b) { return {b.data(), b.size()}; }

std::vector<std::string> addresses(const Bytes& packet, OscStatus* status = nullptr) {
  std::vector<std::string> out;
  const OscStatus s = read_osc_packet(view(packet), [&](const OscMessage& m) { out.emplace_back(m.address()); });
  if (status != nullptr) *status = s;
  return out;
}

OscError error_of(const Bytes& packet) { return check_osc_packet(view(packet)).error; }

void put_be32(Bytes& b, std::size_t at, std::uint32_t v) {
  b[at] = static_cast<std::byte>(v >> 24);
  b[at + 1] = static_cast<std::byte>(v >> 16);
  b[at + 2] = static_cast<std::byte>(v >> 8);
  b[at + 3] = static_cast<std::byte>(v);
}

TEST(OscReader, ReadsEveryTypeLibloWrites) {
  lo_message m = lo_message_new();
  lo_message_add_int32(m, -123456);
  lo_message_add_float(m, 1.5f);
  lo_message_add_string(m, "hello");
  const std::uint8_t blob_bytes[5] = {1, 2, 3, 4, 5};
  lo_blob blob = lo_blob_new(5, blob_bytes);
  lo_message_add_blob(m, blob);
  lo_message_add_int64(m, -0x123456789LL);
  lo_message_add_double(m, -2.25);
  lo_message_add_true(m);
  lo_message_add_false(m);
  lo_message_add_nil(m);
  lo_message_add_symbol(m, "sym");
  lo_message_add_char(m, 'x');
  lo_timetag tt{0x01020304u, 0x05060708u};
  lo_message_add_timetag(m, tt);
  lo_message_add_infinitum(m);
  lo_message_add_string(m, "");
  const Bytes packet = serialise(m, "/a/b");
  lo_blob_free(blob);

  int seen = 0;
  const OscStatus s = read_osc_packet(view(packet), [&](const OscMessage& msg) {
    ++seen;
    EXPECT_EQ(msg.address(), "/a/b");
    EXPECT_EQ(msg.tags(), "ifsbhdTFNSctIs");
    EXPECT_EQ(msg.size(), 14u);
    EXPECT_EQ(msg.timetag(), 1u);
    EXPECT_EQ(msg.arg(0)->int32(), -123456);
    EXPECT_EQ(msg.arg(1)->float32(), 1.5f);
    EXPECT_EQ(msg.arg(2)->string(), "hello");
    const auto b = msg.arg(3)->blob();
    ASSERT_TRUE(b);
    ASSERT_EQ(b->size(), 5u);
    EXPECT_EQ(std::to_integer<int>((*b)[4]), 5);
    EXPECT_EQ(msg.arg(4)->int64(), -0x123456789LL);
    EXPECT_EQ(msg.arg(5)->float64(), -2.25);
    EXPECT_EQ(msg.arg(6)->boolean(), true);
    EXPECT_EQ(msg.arg(7)->boolean(), false);
    EXPECT_TRUE(msg.arg(8)->nil());
    EXPECT_EQ(msg.arg(9)->string(), "sym");
    EXPECT_EQ(msg.arg(10)->character(), 'x');
    EXPECT_EQ(msg.arg(11)->timetag(), 0x0102030405060708u);
    EXPECT_TRUE(msg.arg(12)->infinitum());
    EXPECT_EQ(msg.arg(13)->string(), "");
    EXPECT_FALSE(msg.arg(14));
    // The wrong type is nothing, never a reinterpretation.
    EXPECT_FALSE(msg.arg(0)->float32());
    EXPECT_FALSE(msg.arg(1)->int32());
    EXPECT_FALSE(msg.arg(2)->blob());
    EXPECT_FALSE(msg.arg(4)->float64());
    EXPECT_FALSE(msg.arg(0)->boolean());
    EXPECT_FALSE(msg.arg(8)->string());
    std::string walked;
    for (const OscArg a : msg) walked += a.tag();
    EXPECT_EQ(walked, msg.tags());
  });
  EXPECT_TRUE(s.ok()) << to_string(s.error) << " at " << s.offset;
  EXPECT_EQ(seen, 1);
}

TEST(OscReader, ReadsAMessageWithoutArguments) {
  const Bytes packet = serialise(lo_message_new(), "/VMC/Ext/Blend/Apply");
  EXPECT_EQ(packet.size(), 28u);  // the address and its NUL padded to 24, "," padded to 4
  int seen = 0;
  EXPECT_TRUE(read_osc_packet(view(packet), [&](const OscMessage& m) {
                ++seen;
                EXPECT_EQ(m.size(), 0u);
                EXPECT_TRUE(m.begin() == m.end());
              }).ok());
  EXPECT_EQ(seen, 1);
}

lo_message with_int(int v) {
  lo_message m = lo_message_new();
  lo_message_add_int32(m, v);
  return m;
}

TEST(OscReader, ReadsNestedBundlesDepthFirstWithTheirTimetags) {
  lo_bundle inner = lo_bundle_new(lo_timetag{7, 8});
  lo_bundle_add_message(inner, "/inner/1", with_int(1));
  lo_bundle_add_message(inner, "/inner/2", with_int(2));
  lo_bundle innermost = lo_bundle_new(lo_timetag{9, 10});
  lo_bundle_add_message(innermost, "/innermost", with_int(3));
  lo_bundle_add_bundle(inner, innermost);
  lo_bundle outer = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(outer, "/first", with_int(0));
  lo_bundle_add_bundle(outer, inner);
  lo_bundle_add_message(outer, "/last", with_int(4));
  const Bytes packet = serialise(outer);

  std::vector<std::string> seen;
  std::vector<std::uint64_t> timetags;
  std::vector<int> values;
  const OscStatus s = read_osc_packet(view(packet), [&](const OscMessage& m) {
    seen.emplace_back(m.address());
    timetags.push_back(m.timetag());
    values.push_back(m.arg(0)->int32().value_or(-1));
  });
  ASSERT_TRUE(s.ok()) << to_string(s.error) << " at " << s.offset;
  EXPECT_EQ(seen, (std::vector<std::string>{"/first", "/inner/1", "/inner/2", "/innermost", "/last"}));
  EXPECT_EQ(values, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(timetags, (std::vector<std::uint64_t>{1, (7ull << 32) | 8, (7ull << 32) | 8, (9ull << 32) | 10, 1}));
}

// A bundle holding a bundle ... `depth` deep, with one message in the innermost.
Bytes nested(int depth) {
  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/deep", with_int(depth));
  for (int k = 1; k < depth; ++k) {
    lo_bundle outer = lo_bundle_new(testing::kLoImmediate);
    lo_bundle_add_bundle(outer, b);
    b = outer;
  }
  return serialise(b);
}

TEST(OscReader, LimitsHowDeepBundlesNest) {
  EXPECT_EQ(addresses(nested(kOscMaxBundleDepth)), std::vector<std::string>{"/deep"});
  OscStatus s;
  EXPECT_TRUE(addresses(nested(kOscMaxBundleDepth + 1), &s).empty());
  EXPECT_EQ(s.error, OscError::too_deep);
  EXPECT_TRUE(check_osc_packet(view(nested(3)), 3).ok());
  EXPECT_EQ(check_osc_packet(view(nested(3)), 2).error, OscError::too_deep);
}

TEST(OscReader, AcceptsAnEmptyBundle) {
  const Bytes packet = serialise(lo_bundle_new(testing::kLoImmediate));
  EXPECT_EQ(packet.size(), 16u);
  OscStatus s;
  EXPECT_TRUE(addresses(packet, &s).empty());
  EXPECT_TRUE(s.ok());
}

Bytes simple_message() {
  lo_message m = lo_message_new();
  lo_message_add_string(m, "LHR-1");
  lo_message_add_float(m, 0.5f);
  lo_message_add_int32(m, 3);
  return serialise(m, "/VMC/Ext/Hmd/Pos");
}

TEST(OscReader, RefusesEveryTruncationOfAMessage) {
  const Bytes full = simple_message();
  ASSERT_TRUE(check_osc_packet(view(full)).ok());
  for (std::size_t n = 0; n < full.size(); ++n) {
    const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_FALSE(check_osc_packet(view(cut)).ok()) << n << " bytes";
  }
}

TEST(OscReader, ABundleCutShortIsRefusedUnlessCutBetweenElements) {
  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/one", with_int(1));
  lo_bundle_add_message(b, "/two", with_int(2));
  const Bytes full = serialise(b);
  std::size_t boundaries = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<std::string> seen;
    const OscStatus s = read_osc_packet(view(cut), [&](const OscMessage& m) { seen.emplace_back(m.address()); });
    if (s.ok()) {
      ++boundaries;
      EXPECT_TRUE(n == 16 || seen == std::vector<std::string>{"/one"}) << n;
    }
  }
  EXPECT_EQ(boundaries, 2u);  // the bare header, and the first element alone
}

TEST(OscReader, NamesEachMalformation) {
  EXPECT_EQ(error_of({}), OscError::empty);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/abc\0\0\0\0,\0\0", 11))), OscError::not_aligned);
  EXPECT_EQ(error_of(testing::bytes_of("xabc\0\0\0\0,\0\0\0")), OscError::bad_start);
  EXPECT_EQ(error_of(testing::bytes_of("/abcdefg")), OscError::unterminated_string);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0i\0\0\0", 8))), OscError::no_type_tags);
  EXPECT_TRUE(check_osc_packet(testing::bytes_of(std::string_view("/ab\0,\0\0\0", 8))).ok());
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0", 4))), OscError::no_type_tags);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/a\0x,\0\0\0", 8))), OscError::bad_padding);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,x\0\0", 8))), OscError::unknown_type_tag);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,[]\0", 8))), OscError::unknown_type_tag);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,ff\0\0\0\0\0", 12))), OscError::truncated_argument);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,h\0\0\0\0\0\0", 12))), OscError::truncated_argument);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,s\0\0abcd", 12))), OscError::unterminated_string);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,s\0\0ab\0x", 12))), OscError::bad_padding);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,b\0\0\xff\xff\xff\xff", 12))), OscError::bad_blob_size);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,b\0\0\0\0\0\x05" "abcd", 16))), OscError::bad_blob_size);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,b\0\0\0\0\0\x03" "abcx", 16))), OscError::bad_padding);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("/ab\0,i\0\0\0\0\0\x01\0\0\0\0", 16))), OscError::trailing_bytes);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("#bundle\0\0\0\0\0", 12))), OscError::truncated_bundle);
  EXPECT_EQ(error_of(testing::bytes_of(std::string_view("#bundlX\0\0\0\0\0\0\0\0\x01", 16))), OscError::bad_start);

  // Bundle elements: a good one, then its size field spoiled.
  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/one", with_int(1));
  const Bytes good = serialise(b);
  ASSERT_TRUE(check_osc_packet(view(good)).ok());
  for (const std::uint32_t size : {0u, 0xffffffffu, 0x80000000u, 0x7fffffffu, 1000u}) {
    Bytes bad = good;
    put_be32(bad, 16, size);
    EXPECT_EQ(error_of(bad), OscError::bad_element_size) << size;
  }
  Bytes odd = good;
  put_be32(odd, 16, 6);
  EXPECT_EQ(error_of(odd), OscError::not_aligned);
  Bytes not_an_element = good;
  not_an_element[20] = std::byte{'x'};
  EXPECT_EQ(error_of(not_an_element), OscError::bad_start);
}

TEST(OscReader, RefusesAPacketWholeWhenALaterElementIsBad) {
  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/one", with_int(1));
  lo_bundle_add_message(b, "/two", with_int(2));
  Bytes packet = serialise(b);
  packet[packet.size() - 7] = std::byte{'q'};  // "/two"'s type tag 'i' -> 'q'
  OscStatus s;
  EXPECT_TRUE(addresses(packet, &s).empty());
  EXPECT_EQ(s.error, OscError::unknown_type_tag);
  EXPECT_GT(s.offset, 16u);
}

// Every view a visitor gets lies inside the packet.
struct BoundsCheck {
  const std::byte* begin;
  const std::byte* end;
  bool inside = true;
  int messages = 0;

  void span(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    if (n == 0) return;
    if (b < begin || b + n > end) inside = false;
  }
  void operator()(const OscMessage& m) {
    ++messages;
    span(m.address().data(), m.address().size());
    span(m.tags().data(), m.tags().size());
    std::size_t k = 0;
    for (const OscArg a : m) {
      ++k;
      span(a.raw().data(), a.raw().size());
      if (auto s = a.string()) span(s->data(), s->size());
      if (auto b = a.blob()) span(b->data(), b->size());
      (void)a.int32(), (void)a.float32(), (void)a.int64(), (void)a.float64(), (void)a.timetag();
      (void)a.character();
    }
    if (k != m.size()) inside = false;
  }
};

// Ours accepts a bare message only if liblo does too, with the same address and tags.
void expect_liblo_agrees(const Bytes& packet) {
  if (packet.empty() || packet[0] != std::byte{'/'}) return;
  std::string address, tags;
  if (!read_osc_packet(view(packet), [&](const OscMessage& m) {
         address = m.address();
         tags = m.tags();
       }).ok())
    return;
  if (tags.find_first_of("r") != std::string::npos) return;  // RGBA: OSC 1.0, not liblo
  Bytes copy = packet;
  int result = 0;
  lo_message m = lo_message_deserialise(copy.data(), copy.size(), &result);
  ASSERT_NE(m, nullptr) << "liblo refuses (" << result << ") what we accept: " << address << " ," << tags;
  EXPECT_EQ(std::string(lo_message_get_types(m)), tags);
  lo_message_free(m);
}

std::vector<Bytes> seeds() {
  std::vector<Bytes> out;
  out.push_back(simple_message());
  out.push_back(testing::vmc_pose_packet("/VMC/Ext/Con/Pos", "LHR-2", {0.1f, 1.f, 0.2f, 0.f, 0.f, 0.f, 1.f}));
  lo_message m = lo_message_new();
  const std::uint8_t bytes[3] = {9, 8, 7};
  lo_blob blob = lo_blob_new(3, bytes);
  lo_message_add_blob(m, blob);
  lo_message_add_int64(m, 5);
  lo_message_add_double(m, 1.0);
  lo_message_add_symbol(m, "s");
  lo_message_add_true(m);
  out.push_back(serialise(m, "/x"));
  lo_blob_free(blob);
  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Hmd/Pos", testing::vmc_pose("H", {0, 1.6f, 0, 0, 0, 0, 1}));
  lo_bundle inner = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(inner, "/VMC/Ext/OK", with_int(1));
  lo_bundle_add_bundle(b, inner);
  out.push_back(serialise(b));
  out.push_back(nested(5));
  return out;
}

TEST(OscReader, NeverReadsOutOfBoundsOnRandomOrMutatedPackets) {
  std::mt19937 rng(20240611);
  const std::vector<Bytes> valid = seeds();
  std::uniform_int_distribution<int> byte(0, 255);
  const std::array<std::uint32_t, 8> interesting = {0, 1, 4, 8, 0x7fffffff, 0x80000000, 0xffffffff, 0xfffffffc};
  int accepted = 0;
  int refused = 0;
  for (int iteration = 0; iteration < 20000; ++iteration) {
    Bytes p;
    const int how = iteration % 5;
    if (how == 0) {  // random bytes, sometimes behind a plausible start
      p.resize(std::uniform_int_distribution<std::size_t>(0, 96)(rng));
      for (auto& b : p) b = static_cast<std::byte>(byte(rng));
      if (!p.empty() && rng() % 2 == 0) p[0] = std::byte{'/'};
      if (p.size() >= 8 && rng() % 4 == 0) std::memcpy(p.data(), "#bundle", 8);
    } else {
      p = valid[rng() % valid.size()];
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !p.empty(); ++e) {
        const std::size_t at = rng() % p.size();
        switch (rng() % 6) {
          case 0: p[at] = static_cast<std::byte>(byte(rng)); break;  // any byte
          case 1: p[at] = std::byte{0}; break;
          case 2:
            if (p.size() >= 4) put_be32(p, (at / 4) * 4 > p.size() - 4 ? p.size() - 4 : (at / 4) * 4,
                                        interesting[rng() % interesting.size()]);
            break;
          case 3: p.resize(at); break;  // truncated
          case 4: p.resize(p.size() + 4 * (1 + rng() % 3), static_cast<std::byte>(byte(rng))); break;
          case 5: p[at] = static_cast<std::byte>("ifsbhdtcrmTFNIS[x,"[rng() % 18]); break;  // a tag
        }
      }
    }
    const Bytes exact(p);  // exactly sized, so that the sanitizers see any overread
    BoundsCheck check{exact.data(), exact.data() + exact.size()};
    const OscStatus s = read_osc_packet(view(exact), check);
    ASSERT_TRUE(check.inside) << "iteration " << iteration;
    if (s.ok()) {
      ++accepted;
      expect_liblo_agrees(exact);
    } else {
      ++refused;
      ASSERT_EQ(check.messages, 0) << "a refused packet reached the visitor, iteration " << iteration;
      ASSERT_LE(s.offset, exact.size());
    }
  }
  // Both paths were exercised.
  EXPECT_GT(accepted, 500);
  EXPECT_GT(refused, 5000);
}

}  // namespace
}  // namespace sparsebody
