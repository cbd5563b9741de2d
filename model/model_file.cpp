#include "model/model_file.hpp"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "pipeline/features.hpp"

namespace sparsebody {

std::string_view to_string(ModelKind k) {
  switch (k) {
    case ModelKind::sparsebody:
      return "sparsebody";
    case ModelKind::lstm:
      return "lstm";
    case ModelKind::avatarposer:
      return "avatarposer";
    case ModelKind::ik:
      return "ik";
  }
  return "unknown";
}

Result<ModelFile> load_model_file(const std::string& path) {
  auto file = SafetensorsFile::read(path);
  if (!file) return file.error();
  return parse_model_file(std::move(file.value()));
}

Result<ModelFile> parse_model_file(SafetensorsFile file) {
  const std::string& src = file.source();
  const auto& meta = file.metadata();
  const auto get = [&](const std::string& key) -> const std::string* {
    const auto it = meta.find(key);
    return it == meta.end() ? nullptr : &it->second;
  };
  const auto bad = [&](const std::string& key, const std::string& what) {
    return Error{src + ": metadata '" + key + "' " + what};
  };
  const std::string* format = get("format");
  if (!format || *format != "sparsebody-model")
    return bad("format", "must be 'sparsebody-model'; is this a sparsebody weight file?");
  const std::string* version = get("format_version");
  if (!version || *version != "1") return bad("format_version", "must be 1; re-export the model");
  const std::string* fv = get("feature_version");
  if (!fv || *fv != std::to_string(kFeatureVersion))
    return bad("feature_version", "must be " + std::to_string(kFeatureVersion) +
                                      " (this build's features); retrain or use a matching build");
  ModelFile m;
  m.source = src;
  const std::string* kind = get("model");
  if (!kind) return bad("model", "is missing");
  if (*kind == "sparsebody")
    m.kind = ModelKind::sparsebody;
  else if (*kind == "lstm")
    m.kind = ModelKind::lstm;
  else if (*kind == "avatarposer")
    m.kind = ModelKind::avatarposer;
  else
    return bad("model", "'" + *kind + "' is not sparsebody, lstm or avatarposer");
  const std::string* rate = get("rate_hz");
  // The whole text is the number ("30abc" is not 30), and a tick rate the tracker can run.
  m.rate_hz = 0.0;
  if (rate) {
    const auto [end, ec] = std::from_chars(rate->data(), rate->data() + rate->size(), m.rate_hz);
    if (ec != std::errc() || end != rate->data() + rate->size()) m.rate_hz = 0.0;
  }
  if (!(m.rate_hz >= 1.0 && m.rate_hz <= 1000.0))
    return bad("rate_hz", "'" + (rate ? *rate : std::string()) + "' is not a tick rate of 1 to 1000 Hz");
  if (const std::string* h = get("data_hash")) m.data_hash = *h;
  if (const std::string* w = get("sparsebody_version")) m.written_by = *w;
  if (const std::string* v = get("velocity_source")) {
    const auto source = parse_velocity_source(*v);
    if (!source) return bad("velocity_source", "'" + *v + "' is not world or normalised");
    m.velocity_source = *source;
  }

  const std::string* arch = get("architecture");
  if (!arch) return bad("architecture", "is missing");
  const nlohmann::json j = nlohmann::json::parse(*arch, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return bad("architecture", "is not a JSON object");
  struct Field {
    const char* key;
    int* value;
    int lo, hi;
    bool required = true;  // an optional key left out keeps the Architecture's default
  };
  Architecture& a = m.arch;
  const Field fields[] = {{"window", &a.window, 2, 512},
                          {"d_model", &a.d_model, 2, 4096},
                          {"heads", &a.heads, 1, 64},
                          {"ff", &a.ff, 1, 16384},
                          {"encoder_layers", &a.encoder_layers, 1, 64},
                          {"me_mapped", &a.me_mapped, 1, 4096},
                          {"lstm_hidden", &a.lstm_hidden, 1, 4096},
                          {"lstm_layers", &a.lstm_layers, 1, 16},
                          {"me_cadence", &a.me_cadence, 1, 1000},
                          {"lstm_warm_up", &a.lstm_warm_up, 0, 240, false},
                          {"ap_window", &a.ap_window, 1, 512},
                          {"ap_d_model", &a.ap_d_model, 2, 4096},
                          {"ap_heads", &a.ap_heads, 1, 64},
                          {"ap_ff", &a.ap_ff, 1, 16384},
                          {"ap_layers", &a.ap_layers, 1, 64}};
  for (const Field& f : fields) {
    if (!j.contains(f.key) && !f.required) continue;
    if (!j.contains(f.key) || !j[f.key].is_number_integer())
      return bad("architecture", std::string("lacks the integer '") + f.key + "'");
    const auto v = j[f.key].get<std::int64_t>();
    if (v < f.lo || v > f.hi)
      return bad("architecture",
                 std::string("'") + f.key + "' = " + std::to_string(v) + " is out of range");
    *f.value = static_cast<int>(v);
  }
  if (a.d_model % a.heads != 0) return bad("architecture", "d_model must be a multiple of heads");
  // The per-head products are not tiled (model/layers.cpp): a head of at most 512 values
  // over at most 61 tokens keeps Eigen's packing blocks on the stack.
  if (a.d_model / a.heads > 512 || a.ap_d_model / a.ap_heads > 512)
    return bad("architecture", "a head of more than 512 values is not supported");
  if (a.ap_d_model % a.ap_heads != 0)
    return bad("architecture", "ap_d_model must be a multiple of ap_heads");
  const auto window = static_cast<int>(kWindowTicks);
  if (a.ap_window > window)
    return bad("architecture", "ap_window must be at most " + std::to_string(window));
  if (a.window != window)
    return bad("architecture",
               "window must be " + std::to_string(window) + " (the pipeline's window)");
  // A weight that is not finite would make every body NaN: refused here, by name.
  for (const auto& [name, t] : file.tensors()) {
    if (t.dtype != TensorDtype::f32) continue;
    const auto values = t.as_f32();
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        return Error{src + ": tensor '" + name + "' holds " + std::to_string(values[i]) + " at element " +
                     std::to_string(i) + "; the file is corrupt: re-export or re-download it"};
  }
  m.weights = std::move(file);
  return m;
}

}  // namespace sparsebody
