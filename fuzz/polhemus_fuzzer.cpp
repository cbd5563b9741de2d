// A Polhemus unit's bulk IN stream (drivers/polhemus/polhemus_stream_decoder.hpp): ASCII
// replies, Liberty/Patriot binary records and Viper frames with CRC-16, arriving in
// transfers of 1 to 256 bytes, garbage between them. The decoder must resync and never read
// outside what it was given.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/live/collecting_sink.hpp"
#include "drivers/polhemus/polhemus_stream_decoder.hpp"
#include "fuzz/length_prefixed.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  PolhemusStreamDecoder decoder;
  CollectingSink sink;
  TimeNs t = 1'000'000'000;
  fuzz::for_each_length_prefixed(data, size, 1, [&](std::span<const std::uint8_t> transfer) {
    decoder.feed(transfer, t, sink);
    (void)decoder.take_active_stations();
    (void)decoder.take_viper_reply();
    t += 8'000'000;
  });
  return 0;
}
