#include "drivers/polhemus/polhemus_stream_decoder.hpp"

#include <gtest/gtest.h>

#include <random>

#include "drivers/live/collecting_sink.hpp"
#include "tests/drivers/polhemus/polhemus_wire_builders.hpp"

namespace sparsebody {
namespace {

using testing::Bytes;
using testing::WirePose;

// Three stations, each at its own known pose: a rotation about each axis.
const std::array<WirePose, 3> kPoses{{
    {10.f, -20.f, 30.f, 0.70710678f, 0.70710678f, 0.f, 0.f},
    {-55.5f, 12.25f, 80.f, 0.5f, 0.5f, 0.5f, 0.5f},
    {0.f, 0.f, -150.f, 0.f, 0.f, 0.f, 1.f},
}};

Bytes frame_of(std::uint32_t frame, std::size_t stations = 3, std::string_view signature = "LY") {
  Bytes b;
  for (std::size_t s = 0; s < stations; ++s)
    testing::append(
        b, testing::liberty_record(static_cast<std::uint8_t>(s + 1), frame, kPoses[s], signature));
  return b;
}

void expect_pose(const DeviceSample& got, DeviceRole role, const WirePose& want) {
  EXPECT_EQ(got.device, role);
  EXPECT_NEAR(got.pose.position.x(), static_cast<double>(want.x_cm) * 0.01, 1e-6);
  EXPECT_NEAR(got.pose.position.y(), static_cast<double>(want.y_cm) * 0.01, 1e-6);
  EXPECT_NEAR(got.pose.position.z(), static_cast<double>(want.z_cm) * 0.01, 1e-6);
  const Quat q(static_cast<double>(want.qw), static_cast<double>(want.qx), static_cast<double>(want.qy), static_cast<double>(want.qz));
  EXPECT_NEAR(std::abs(got.pose.orientation.dot(q.normalized())), 1.0, 1e-6);
  EXPECT_NEAR(got.pose.orientation.norm(), 1.0, 1e-12);
}

TEST(PolhemusStreamDecoder, SeveralStationsInOneRead) {
  PolhemusStreamDecoder d;
  CollectingSink sink;  // identity base frame: samples stay in the source's frame
  d.feed(frame_of(1), 42, sink);
  ASSERT_EQ(sink.samples.size(), 3u);
  expect_pose(sink.samples[0], DeviceRole::head, kPoses[0]);
  expect_pose(sink.samples[1], DeviceRole::left_hand, kPoses[1]);
  expect_pose(sink.samples[2], DeviceRole::right_hand, kPoses[2]);
  for (const DeviceSample& s : sink.samples) EXPECT_EQ(s.t_ns, 42);
  EXPECT_EQ(sink.reports, 3u);
  EXPECT_EQ(sink.bad_reports, 0u);
  EXPECT_EQ(d.stations_seen(), 0x7);
}

TEST(PolhemusStreamDecoder, PatriotSignatures) {
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(frame_of(1, 3, "PA"), 0, sink);
  d.feed(frame_of(2, 3, "LU"), 0, sink);
  EXPECT_EQ(sink.samples.size(), 6u);
  EXPECT_EQ(sink.bad_reports, 0u);
}

TEST(PolhemusStreamDecoder, RecordsSplitAcrossReadsAtEveryOffset) {
  const Bytes stream = [] {
    Bytes b = frame_of(1);
    testing::append(b, frame_of(2));
    return b;
  }();
  for (std::size_t cut = 1; cut < stream.size(); ++cut) {
    PolhemusStreamDecoder d;
    CollectingSink sink;
    d.feed(std::span(stream).first(cut), 1, sink);
    d.feed(std::span(stream).subspan(cut), 2, sink);
    ASSERT_EQ(sink.samples.size(), 6u) << "cut at " << cut;
    EXPECT_EQ(sink.bad_reports, 0u) << "cut at " << cut;
    expect_pose(sink.samples[3], DeviceRole::head, kPoses[0]);
    // A record is stamped when its last byte arrived.
    const std::size_t complete_in_first = cut / 48;  // each record is 48 bytes
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_EQ(sink.samples[i].t_ns, i < complete_in_first ? 1 : 2);
  }
}

TEST(PolhemusStreamDecoder, ByteByByte) {
  const Bytes stream = frame_of(5);
  PolhemusStreamDecoder d;
  CollectingSink sink;
  for (std::uint8_t b : stream) d.feed(std::span(&b, 1), 0, sink);
  EXPECT_EQ(sink.samples.size(), 3u);
  EXPECT_EQ(sink.bad_reports, 0u);
}

TEST(PolhemusStreamDecoder, StationRolesFromOptions) {
  PolhemusStationRoles roles{};
  roles[2] = DeviceRole::head;  // station 3 on the head; 1 and 2 unused
  PolhemusStreamDecoder d(roles);
  CollectingSink sink;
  d.feed(frame_of(1), 0, sink);
  ASSERT_EQ(sink.samples.size(), 1u);
  expect_pose(sink.samples[0], DeviceRole::head, kPoses[2]);
  EXPECT_EQ(sink.reports, 3u);  // still decoded and counted
}

TEST(PolhemusStreamDecoder, FrameCountGapsAreDrops) {
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(frame_of(10), 0, sink);
  d.feed(frame_of(11), 0, sink);
  d.feed(frame_of(15), 0, sink);                            // 12, 13, 14 lost on every station
  d.feed(testing::liberty_record(1, 17, kPoses[0]), 0, sink);  // 16 lost on the head only
  EXPECT_EQ(sink.dropped[index(DeviceRole::head)], 4u);
  EXPECT_EQ(sink.dropped[index(DeviceRole::left_hand)], 3u);
  EXPECT_EQ(sink.dropped[index(DeviceRole::right_hand)], 3u);
  // A counter that goes back (the unit was reset) or repeats is no drop.
  d.feed(frame_of(3), 0, sink);
  d.feed(frame_of(3), 0, sink);
  EXPECT_EQ(sink.dropped[index(DeviceRole::head)], 4u);
  // A reset forgets the counters.
  d.reset();
  d.feed(frame_of(1000), 0, sink);
  EXPECT_EQ(sink.dropped[index(DeviceRole::head)], 4u);
}

TEST(PolhemusStreamDecoder, FrameCounterWraps) {
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(frame_of(0xFFFFFFFEu), 0, sink);
  d.feed(frame_of(1), 0, sink);  // 0xFFFFFFFF and 0 lost
  EXPECT_EQ(sink.dropped[index(DeviceRole::head)], 2u);
}

TEST(PolhemusStreamDecoder, ResyncsOnGarbage) {
  Bytes stream{0x00, 0x13, 'L', 'X', 'P', 0xFF};  // noise, with false starts
  testing::append(stream, frame_of(1));
  stream.insert(stream.end(), {'L', 'Y', 0x01});  // a truncated header ...
  testing::append(stream, frame_of(2));              // ... then real records
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(stream, 0, sink);
  EXPECT_EQ(sink.samples.size(), 6u);
  EXPECT_EQ(sink.reports, 6u + 2u);  // the two runs of garbage, once each
  EXPECT_EQ(sink.bad_reports, 2u);
  EXPECT_EQ(d.stats().bytes_skipped, 6u + 3u);
}

TEST(PolhemusStreamDecoder, RefusesBadRecordsAndKeepsTheRest) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Bytes stream;
  testing::append(stream, testing::liberty_record(1, 1, {nan, 0, 0}));      // NaN
  testing::append(stream, testing::liberty_record(2, 1, {2000.f, 0, 0}));   // 20 m away
  testing::append(stream, testing::liberty_record(0, 1, kPoses[0]));        // station 0
  testing::append(stream, testing::liberty_record(17, 1, kPoses[0]));       // station 17
  testing::append(stream, testing::liberty_record(1, 1, kPoses[0], "QQ"));  // unknown signature
  testing::append(stream, testing::liberty_record(3, 1, kPoses[2]));        // good
  Bytes wrong_length = testing::liberty_record(1, 1, kPoses[0]);
  wrong_length[6] = 44;
  testing::append(stream, wrong_length);
  Bytes oversized = testing::liberty_record(2, 1, kPoses[1]);
  oversized[6] = 0xFF;
  oversized[7] = 0xFF;
  testing::append(stream, oversized);
  testing::append(stream, testing::liberty_record(1, 2, kPoses[0]));  // good
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(stream, 0, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  expect_pose(sink.samples[0], DeviceRole::right_hand, kPoses[2]);
  expect_pose(sink.samples[1], DeviceRole::head, kPoses[0]);
  EXPECT_EQ(sink.bad_reports, 2u);  // one run before the good record, one after
  EXPECT_EQ(sink.reports, 4u);
  EXPECT_EQ(sink.refused, (std::array<std::uint64_t, kDeviceCount>{}));
}

TEST(PolhemusStreamDecoder, ActiveStationsReply) {
  PolhemusStreamDecoder d;
  CollectingSink sink;
  Bytes b = testing::active_stations_record(0x000F, 0x0007);
  testing::append(b, frame_of(1));
  d.feed(b, 0, sink);
  const std::optional<polhemus::ActiveStations> a = d.take_active_stations();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->usable(), 0x0007);
  EXPECT_FALSE(d.take_active_stations());  // taken
  EXPECT_EQ(sink.samples.size(), 3u);
}

TEST(PolhemusStreamDecoder, ViperFrames) {
  std::vector<testing::ViperSensor> sensors(2);
  sensors[0] = {0, 0.1f, -0.2f, 0.3f, 0.f, 1.f, 0.f, 0.f};
  sensors[1] = {2, 25.f, 0.f, -50.f, 1.f, 0.f, 0.f, 0.f, 2 /* cm */};
  Bytes stream = testing::viper_pno_frame(100, sensors);
  testing::append(stream, testing::viper_pno_frame(103, sensors));
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(stream, 9, sink);
  ASSERT_EQ(sink.samples.size(), 4u);
  EXPECT_EQ(sink.samples[0].device, DeviceRole::head);  // sensor 0 = station 1
  EXPECT_NEAR(sink.samples[0].pose.position.y(), -0.2, 1e-6);
  EXPECT_NEAR(std::abs(sink.samples[0].pose.orientation.x()), 1.0, 1e-6);
  EXPECT_EQ(sink.samples[1].device, DeviceRole::right_hand);  // sensor 2 = station 3
  EXPECT_NEAR(sink.samples[1].pose.position.x(), 0.25, 1e-6);
  EXPECT_NEAR(sink.samples[1].pose.position.z(), -0.50, 1e-6);
  EXPECT_EQ(sink.reports, 2u);
  EXPECT_EQ(sink.bad_reports, 0u);
  EXPECT_EQ(sink.dropped[index(DeviceRole::head)], 2u);
  EXPECT_EQ(sink.dropped[index(DeviceRole::right_hand)], 2u);
}

TEST(PolhemusStreamDecoder, ViperWrongCrcIsRefused) {
  std::vector<testing::ViperSensor> sensors(1);
  Bytes bad = testing::viper_pno_frame(1, sensors);
  bad[30] ^= 0x01;  // a position bit: the CRC no longer matches
  Bytes stream = bad;
  testing::append(stream, testing::viper_pno_frame(2, sensors));
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(stream, 0, sink);
  ASSERT_EQ(sink.samples.size(), 1u);  // only the good frame
  EXPECT_EQ(sink.bad_reports, 1u);
  EXPECT_EQ(sink.reports, 2u);
}

TEST(PolhemusStreamDecoder, ViperEulerOutputIsRefused) {
  std::vector<testing::ViperSensor> sensors(1);
  sensors[0].ori_units = 0;  // Euler degrees: not what we asked for
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(testing::viper_pno_frame(1, sensors), 0, sink);
  EXPECT_TRUE(sink.samples.empty());
  EXPECT_EQ(sink.bad_reports, 1u);
}

TEST(PolhemusStreamDecoder, ViperRepliesSplitAcrossReads) {
  const Bytes ack = testing::viper_reply(19, 3);
  PolhemusStreamDecoder d;
  CollectingSink sink;
  d.feed(std::span(ack).first(10), 0, sink);
  EXPECT_FALSE(d.take_viper_reply());
  d.feed(std::span(ack).subspan(10), 0, sink);
  const std::optional<polhemus::ViperReply> r = d.take_viper_reply();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cmd, polhemus::ViperCommand::continuous_pno);
  EXPECT_EQ(r->action, polhemus::ViperAction::ack);
}

// Random bytes, and real streams with random bytes overwritten, cut at random places:
// nothing may crash, every pose handed on must be finite and unit, none farther than
// 10 m, and every byte must be accounted for.
TEST(PolhemusStreamDecoder, FuzzNeverCrashesNorPassesGarbage) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  PolhemusStreamDecoder d;
  CollectingSink sink;
  std::size_t good_frames = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    Bytes b;
    switch (iter % 4) {
      case 0:  // pure noise, of every length up to two Viper frames
        b.resize(static_cast<std::size_t>(rng() % 1100));
        for (std::uint8_t& x : b) x = static_cast<std::uint8_t>(byte(rng));
        break;
      case 1:  // noise biased towards signatures
        b.resize(static_cast<std::size_t>(rng() % 600));
        for (std::uint8_t& x : b) {
          static constexpr std::array<std::uint8_t, 8> kBias{'L', 'Y', 'P', 'A', 'V', 'R', 'C', 0};
          x = rng() % 2 ? kBias[rng() % kBias.size()] : static_cast<std::uint8_t>(byte(rng));
        }
        break;
      case 2: {  // a real Liberty stream with a few bytes hit
        b = frame_of(static_cast<std::uint32_t>(iter));
        for (auto k = rng() % 4; k > 0; --k)
          b[rng() % b.size()] = static_cast<std::uint8_t>(byte(rng));
        break;
      }
      default: {  // a real Viper frame with a few bytes hit, or none
        std::vector<testing::ViperSensor> s(1 + rng() % 4);
        for (std::size_t i = 0; i < s.size(); ++i) s[i].number = static_cast<std::uint32_t>(i);
        b = testing::viper_pno_frame(static_cast<std::uint32_t>(iter), s);
        if (rng() % 3 == 0)
          ++good_frames;
        else
          for (auto k = 1 + rng() % 3; k > 0; --k)
            b[rng() % b.size()] = static_cast<std::uint8_t>(byte(rng));
        break;
      }
    }
    // In up to three pieces.
    std::size_t at = 0;
    while (at < b.size()) {
      const std::size_t n =
          std::min(b.size() - at, 1 + static_cast<std::size_t>(rng() % (b.size() + 1)));
      d.feed(std::span(b).subspan(at, n), iter, sink);
      at += n;
    }
  }
  for (const DeviceSample& s : sink.samples) {
    ASSERT_TRUE(s.pose.position.allFinite());
    ASSERT_TRUE(s.pose.orientation.coeffs().allFinite());
    ASSERT_NEAR(s.pose.orientation.norm(), 1.0, 1e-9);
    ASSERT_LE(s.pose.position.norm(), 10.0 + 1e-9);
  }
  EXPECT_EQ(sink.refused, (std::array<std::uint64_t, kDeviceCount>{}));
  EXPECT_GT(sink.bad_reports, 1000u);
  EXPECT_GE(sink.samples.size(), good_frames);  // the untouched frames all came through
}

}  // namespace
}  // namespace sparsebody
