// The weight-file loader: safetensors (core/safetensors.hpp: header JSON, offsets, dtypes,
// shapes whose product overflows) and the model file on it (model/model_file.hpp:
// metadata, architecture, tensor shapes), as `--model FILE` and the daemon load one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/safetensors.hpp"
#include "model/model_file.hpp"
#include "model/networks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  auto file = SafetensorsFile::parse(std::vector<std::uint8_t>(data, data + size), "fuzz.safetensors");
  if (!file) return 0;
  // parse_model_file reads every value of every F32 tensor (the finite check): under ASan a
  // view that strayed outside the file's bytes is caught there.
  auto model = parse_model_file(std::move(file.value()));
  if (!model) return 0;
  (void)make_network(model.value());
  return 0;
}
