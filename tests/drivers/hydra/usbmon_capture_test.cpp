// Captures the tests write themselves, every way real ones come: pcap and pcapng, link
// types 189 and 220, 48- and 64-byte headers (old libpcap wrote 64 under 189), with and
// without the enumeration, with other devices' traffic, and cut by a short snap length.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "drivers/hydra/hydra_capture.hpp"
#include "drivers/usbmon/usbmon_writer.hpp"
#include "tests/support/hydra_reports.hpp"
#include "tests/support/pcapng_writer.hpp"
#include "tests/support/temp_dir.hpp"

namespace sparsebody {
namespace {

using testing::hydra_report;
using testing::WandIn;

constexpr UsbStreamKey kHydraStream{3, 7, 0x81, UsbTransferType::interrupt};
constexpr UsbStreamKey kMouseStream{3, 2, 0x81, UsbTransferType::interrupt};
constexpr TimeNs kStart = 1'700'000'000LL * kNsPerSecond;
constexpr TimeNs kPeriod = 4'000'000;  // 250 reports a second

// The right wand lifts 40 cm off the dock and back over 2 s; the left stays docked.
WandIn right_wand(int i) {
  const double lift = 400.0 * std::sin(std::numbers::pi * i / 500.0);
  return WandIn{Vec3(50, -60 - 0.5 * lift, -40 - lift)};
}
const WandIn kLeftDocked{Vec3(-50, -60, -40)};  // 8.8 cm from the base: docked

struct Traffic {
  bool enumeration = true;
  bool mouse = true;
  int reports = 500;
  int lose_every = 0;  // drop every Nth report from the capture (a gap in the counter)
};

// The usbmon events of a capture: the Hydra's reports and a mouse's, interleaved.
template <class Write>
void generate(const Traffic& t, Write&& write) {
  if (t.enumeration) {
    // The descriptor exchange, as UsbmonWriter::write_enumeration writes it.
    write('E', kHydraStream, std::span<const std::uint8_t>{}, kStart - 1);
  }
  for (int i = 0; i < t.reports; ++i) {
    if (t.lose_every > 0 && i % t.lose_every == t.lose_every - 1) continue;
    const auto r = hydra_report(static_cast<std::uint8_t>(i), kLeftDocked, right_wand(i));
    write('C', kHydraStream, std::span<const std::uint8_t>(r), kStart + i * kPeriod);
    if (t.mouse && i % 10 == 0) {
      const std::array<std::uint8_t, 4> m = {0, 1, 0xff, 0};
      write('C', kMouseStream, std::span<const std::uint8_t>(m), kStart + i * kPeriod + 1000);
    }
  }
}

void write_pcap(const std::string& path, const Traffic& t, UsbmonWriterOptions o = {}) {
  auto w = UsbmonWriter::create(path, o);
  ASSERT_TRUE(w) << w.error().message;
  generate(t, [&](char kind, const UsbStreamKey& k, std::span<const std::uint8_t> d, TimeNs at) {
    if (kind == 'E') {
      w.value().write_enumeration(k.bus, k.device, UsbIds{kHydraVendorId, kHydraProductId}, at);
      w.value().write_enumeration(kMouseStream.bus, kMouseStream.device, UsbIds{0x046d, 0xc077}, at);
    } else {
      w.value().write_in(k, d, at);
    }
  });
  ASSERT_TRUE(w.value().close());
}

void write_pcapng(const std::string& path, const Traffic& t, std::size_t header_bytes, int link) {
  testing::PcapngWriter out(path, static_cast<std::uint16_t>(link));
  std::uint64_t id = 1;
  generate(t, [&](char kind, const UsbStreamKey& k, std::span<const std::uint8_t> d, TimeNs at) {
    if (kind == 'E') return;  // pcapng case: no enumeration
    UsbmonHeader h;
    h.id = id++;
    h.event = 'C';
    h.type = k.type;
    h.endpoint = k.endpoint;
    h.device = k.device;
    h.bus = k.bus;
    h.ts_sec = at / kNsPerSecond;
    h.ts_usec = static_cast<std::int32_t>((at % kNsPerSecond) / 1000);
    h.urb_length = h.data_length = static_cast<std::uint32_t>(d.size());
    std::vector<std::uint8_t> record(header_bytes + d.size());
    write_usbmon_header(h, header_bytes, record);
    std::copy(d.begin(), d.end(), record.begin() + static_cast<long>(header_bytes));
    out.write(record, static_cast<std::uint64_t>(at / 1000));
  });
}

// What every decode of the generated traffic must give.
void expect_the_motion(const DecodedCapture& d, int reports, std::size_t header_bytes) {
  EXPECT_EQ(d.survey.header_bytes, header_bytes);
  EXPECT_EQ(d.stream, kHydraStream);
  EXPECT_EQ(d.reports, static_cast<std::uint64_t>(reports));
  EXPECT_EQ(d.refused, 0u);
  std::size_t left = 0, right = 0;
  double right_top = -1.0, left_travel = 0.0;
  const Vec3 left_first = d.samples.front().pose.position;
  for (const DeviceSample& s : d.samples) {
    if (s.device == DeviceRole::left_hand) {
      ++left;
      left_travel = std::max(left_travel, (s.pose.position - left_first).norm());
    } else {
      ++right;
      right_top = std::max(right_top, s.pose.position.y());
    }
  }
  EXPECT_EQ(left, static_cast<std::size_t>(reports));
  EXPECT_EQ(right, static_cast<std::size_t>(reports));
  EXPECT_LT(left_travel, 1e-9);  // the docked wand is still
  // The moved wand rose 40 cm above its dock: base z is down, the base 0.75 m up.
  EXPECT_NEAR(right_top, 0.75 + 0.04 + 0.4, 2e-3);
  // Times from the first transfer, one report period apart.
  EXPECT_EQ(d.samples.front().t_ns, 0);
  EXPECT_EQ(d.samples.back().t_ns, (reports - 1) * kPeriod);
}

TEST(HydraCapture, DecodesPcapWithTheEnumerationAtLinkType220) {
  testing::TempDir dir;
  write_pcap(dir.file("a.pcap"), Traffic{});
  auto d = decode_hydra_capture(dir.file("a.pcap"));
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d.value().survey.link_type, kLinkTypeUsbLinuxMmapped);
  ASSERT_EQ(d.value().survey.enumerated.size(), 2u);
  expect_the_motion(d.value(), 500, 64);
  EXPECT_NE(d.value().detail.find("left wand: hemisphere calibrated"), std::string::npos) << d.value().detail;
}

TEST(HydraCapture, DecodesLinkType189WithEitherHeaderSize) {
  testing::TempDir dir;
  write_pcap(dir.file("48.pcap"), Traffic{}, {kLinkTypeUsbLinux, kUsbmonHeaderBytes});
  write_pcap(dir.file("64.pcap"), Traffic{}, {kLinkTypeUsbLinux, kUsbmonMmappedHeaderBytes});
  for (const auto& [file, header] : {std::pair{"48.pcap", 48u}, std::pair{"64.pcap", 64u}}) {
    auto d = decode_hydra_capture(dir.file(file));
    ASSERT_TRUE(d) << d.error().message;
    EXPECT_EQ(d.value().survey.link_type, kLinkTypeUsbLinux);
    expect_the_motion(d.value(), 500, header);
  }
}

TEST(HydraCapture, FindsTheHydraByItsReportsWhenThereIsNoEnumeration) {
  testing::TempDir dir;
  Traffic t;
  t.enumeration = false;
  write_pcapng(dir.file("a.pcapng"), t, kUsbmonMmappedHeaderBytes, kLinkTypeUsbLinuxMmapped);
  write_pcapng(dir.file("b.pcapng"), t, kUsbmonHeaderBytes, kLinkTypeUsbLinux);
  for (const auto& [file, header] : {std::pair{"a.pcapng", 64u}, std::pair{"b.pcapng", 48u}}) {
    auto d = decode_hydra_capture(dir.file(file));
    ASSERT_TRUE(d) << file << ": " << d.error().message;
    EXPECT_TRUE(d.value().survey.enumerated.empty());
    expect_the_motion(d.value(), 500, header);
  }
}

TEST(HydraCapture, GapsInTheCounterAreCountedAsDropped) {
  testing::TempDir dir;
  Traffic t;
  t.lose_every = 10;
  write_pcap(dir.file("a.pcap"), t);
  auto d = decode_hydra_capture(dir.file("a.pcap"));
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d.value().reports, 450u);
  // 50 lost, the last of them at the very end, where no later report reveals the gap.
  EXPECT_EQ(d.value().dropped[index(DeviceRole::left_hand)], 49u);
  EXPECT_EQ(d.value().dropped[index(DeviceRole::right_hand)], 49u);
}

TEST(HydraCapture, ReportsCutByTheSnapLengthKeepWhatTheyFullyHold) {
  testing::TempDir dir;
  // 64-byte header + 40 bytes: the left wand's block (8..27) is there, the right's is not.
  write_pcap(dir.file("cut.pcap"), Traffic{}, {kLinkTypeUsbLinuxMmapped, 64, 64 + 40});
  auto d = decode_hydra_capture(dir.file("cut.pcap"));
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d.value().survey.header_bytes, 64u);  // found though every record is cut
  EXPECT_EQ(d.value().cut, 500u);
  EXPECT_EQ(d.value().reports, 500u);
  EXPECT_EQ(d.value().dropped[index(DeviceRole::right_hand)], 500u);
  EXPECT_EQ(d.value().dropped[index(DeviceRole::left_hand)], 0u);
  for (const DeviceSample& s : d.value().samples) EXPECT_EQ(s.device, DeviceRole::left_hand);
  EXPECT_EQ(d.value().samples.size(), 500u);
}

TEST(HydraCapture, RefusesWhatIsNotAUsbCaptureAndSaysWhatACaptureHolds) {
  testing::TempDir dir;
  std::ofstream(dir.file("notes.txt")) << "this is not a capture\n";
  auto text = decode_hydra_capture(dir.file("notes.txt"));
  ASSERT_FALSE(text);
  EXPECT_NE(text.error().message.find("not a readable pcap or pcapng capture"), std::string::npos);
  EXPECT_FALSE(decode_hydra_capture(dir.file("missing.pcap")));

  {
    testing::PcapngWriter ethernet(dir.file("eth.pcapng"), 1);
    const std::array<std::uint8_t, 60> frame{};
    ethernet.write(frame, 1);
  }
  auto eth = decode_hydra_capture(dir.file("eth.pcapng"));
  ASSERT_FALSE(eth);
  EXPECT_NE(eth.error().message.find("not of USB"), std::string::npos) << eth.error().message;

  // A USB capture with only a mouse in it.
  auto w = UsbmonWriter::create(dir.file("mouse.pcap"));
  ASSERT_TRUE(w);
  const std::array<std::uint8_t, 4> m = {0, 1, 0xff, 0};
  for (int i = 0; i < 20; ++i) w.value().write_in(kMouseStream, m, kStart + i * kPeriod);
  ASSERT_TRUE(w.value().close());
  auto mouse = decode_hydra_capture(dir.file("mouse.pcap"));
  ASSERT_FALSE(mouse);
  EXPECT_NE(mouse.error().message.find("no Razer Hydra reports"), std::string::npos);
  EXPECT_NE(mouse.error().message.find("bus 3 device 2 endpoint 0x81 interrupt: 20 transfers"),
            std::string::npos)
      << mouse.error().message;
}

TEST(HydraCapture, GarbageRecordsAreCountedAndSkipped) {
  testing::TempDir dir;
  {
    testing::PcapngWriter out(dir.file("g.pcapng"), kLinkTypeUsbLinuxMmapped);
    std::mt19937 rng(7);
    for (int i = 0; i < 300; ++i) {
      std::vector<std::uint8_t> junk(static_cast<std::size_t>(rng() % 120));
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
      out.write(junk, static_cast<std::uint64_t>(i));
    }
  }
  auto d = decode_hydra_capture(dir.file("g.pcapng"));
  ASSERT_FALSE(d);  // nothing in it is a Hydra's
  EXPECT_NE(d.error().message.find("no Razer Hydra reports in this capture (300 records"),
            std::string::npos)
      << d.error().message;
}

}  // namespace
}  // namespace sparsebody
