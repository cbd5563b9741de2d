// A Razer Hydra's reports (drivers/hydra), as hidapi or a usbmon capture hands them over:
// the report decoder and the stream decoder on top of it (hemisphere tracking, sequence
// gaps), fed the input split into reports (a real one is 52 bytes), each whole and cut.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/hydra/hydra_decoder.hpp"
#include "drivers/live/collecting_sink.hpp"
#include "fuzz/length_prefixed.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  HydraDecoder decoder;
  CollectingSink sink;
  TimeNs t = 1'000'000'000;
  fuzz::for_each_length_prefixed(data, size, 0, [&](std::span<const std::uint8_t> report) {
    (void)decode_hydra_report(report);
    (void)decode_hydra_report(report, report.size() / 2);
    decoder.feed(report, t, sink);
    t += 4'000'000;
  });
  return 0;
}
