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
  for (const auto& [name, t] : file.value().tensors()) {
    // Every view the reader made lies within the file it owns.
    if (t.dtype == TensorDtype::f32 && static_cast<std::int64_t>(t.as_f32().size()) != t.element_count()) __builtin_trap();
  }
  auto model = parse_model_file(std::move(file.value()));
  if (!model) return 0;
  (void)make_network(model.value());
  return 0;
}
