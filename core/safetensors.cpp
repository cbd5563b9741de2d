#include "core/safetensors.hpp"

#include "core/text_file.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

namespace sparsebody {
namespace {

std::size_t dtype_size(TensorDtype d) {
  return d == TensorDtype::i64 ? 8 : 4;
}
const char* dtype_name(TensorDtype d) {
  switch (d) {
    case TensorDtype::f32:
      return "F32";
    case TensorDtype::i32:
      return "I32";
    case TensorDtype::i64:
      return "I64";
  }
  return "F32";
}

std::string shape_text(const std::vector<std::int64_t>& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

}  // namespace

std::int64_t TensorView::element_count() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::span<const float> TensorView::as_f32() const {
  return {reinterpret_cast<const float*>(bytes.data()), bytes.size() / sizeof(float)};
}

std::span<const std::int32_t> TensorView::as_i32() const {
  return {reinterpret_cast<const std::int32_t*>(bytes.data()), bytes.size() / sizeof(std::int32_t)};
}

void SafetensorsWriter::add(const std::string& name, std::vector<std::int64_t> shape,
                            std::span<const float> data) {
  Entry e{name, TensorDtype::f32, std::move(shape), {}};
  e.bytes.resize(data.size_bytes());
  std::memcpy(e.bytes.data(), data.data(), data.size_bytes());
  entries_.push_back(std::move(e));
}

void SafetensorsWriter::add(const std::string& name, std::vector<std::int64_t> shape,
                            std::span<const std::int32_t> data) {
  Entry e{name, TensorDtype::i32, std::move(shape), {}};
  e.bytes.resize(data.size_bytes());
  std::memcpy(e.bytes.data(), data.data(), data.size_bytes());
  entries_.push_back(std::move(e));
}

Status SafetensorsWriter::write(const std::string& path) const {
  nlohmann::json header = nlohmann::json::object();
  if (!metadata_.empty()) header["__metadata__"] = metadata_;
  std::size_t offset = 0;
  for (const Entry& e : entries_) {
    header[e.name] = {{"dtype", dtype_name(e.dtype)},
                      {"shape", e.shape},
                      {"data_offsets", {offset, offset + e.bytes.size()}}};
    offset += e.bytes.size();
  }
  std::string text = header.dump();
  while (text.size() % 8 != 0) text += ' ';  // keeps the data 8-byte aligned
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path + ": cannot open for writing"};
  const std::uint64_t n = text.size();
  for (int i = 0; i < 8; ++i) out.put(static_cast<char>((n >> (8 * i)) & 0xff));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  for (const Entry& e : entries_)
    out.write(reinterpret_cast<const char*>(e.bytes.data()),
              static_cast<std::streamsize>(e.bytes.size()));
  out.close();  // not the destructor's: its failure (a full disk) must be seen
  if (!out) return Error{path + ": write failed (disk full?)"};
  return Ok{};
}

Result<SafetensorsFile> SafetensorsFile::read(const std::string& path) {
  auto bytes = read_binary_file(path);
  if (!bytes) return bytes.error();
  return parse(std::move(bytes.value()), path);
}

Result<SafetensorsFile> SafetensorsFile::parse(std::vector<std::uint8_t> bytes,
                                               const std::string& source) {
  const auto fail = [&](const std::string& what) {
    return Error{source + ": not a valid safetensors file: " + what};
  };
  if (bytes.size() < 8) return fail("shorter than its 8-byte header length (truncated?)");
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  if (n > bytes.size() - 8 || n > 100'000'000)
    return fail("header length " + std::to_string(n) + " exceeds the file size " +
                std::to_string(bytes.size()) + " (truncated?)");
  if (n % 4 != 0)
    return fail(
        "header length " + std::to_string(n) +
        " is not a multiple of 4, so the tensors would be misaligned; pad the header with spaces");
  nlohmann::json header =
      nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(n),
                            nullptr, /*allow_exceptions=*/false);
  if (header.is_discarded() || !header.is_object()) return fail("the header is not a JSON object");
  SafetensorsFile f;
  f.source_ = source;
  const std::size_t data_start = 8 + n;
  const std::size_t data_size = bytes.size() - data_start;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> offsets;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& name = it.key();
    const nlohmann::json& v = it.value();
    if (name == "__metadata__") {
      if (!v.is_object()) return fail("__metadata__ is not an object");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (!m.value().is_string())
          return fail("__metadata__ value '" + m.key() + "' is not a string");
        f.metadata_[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    if (!v.is_object() || !v.contains("dtype") || !v.contains("shape") ||
        !v.contains("data_offsets"))
      return fail("tensor '" + name + "' lacks dtype, shape or data_offsets");
    TensorView t;
    const auto& dt = v["dtype"];
    if (!dt.is_string()) return fail("tensor '" + name + "' dtype is not a string");
    const std::string d = dt.get<std::string>();
    if (d == "F32")
      t.dtype = TensorDtype::f32;
    else if (d == "I32")
      t.dtype = TensorDtype::i32;
    else if (d == "I64")
      t.dtype = TensorDtype::i64;
    else
      return fail("tensor '" + name + "' has unsupported dtype " + d + " (F32, I32, I64 are read)");
    const auto& shape = v["shape"];
    if (!shape.is_array()) return fail("tensor '" + name + "' shape is not an array");
    std::uint64_t count = 1;
    for (const auto& s : shape) {
      if (!s.is_number_integer() || s.get<std::int64_t>() < 0 ||
          s.get<std::int64_t>() > (1LL << 40))
        return fail("tensor '" + name + "' has a bad dimension");
      t.shape.push_back(s.get<std::int64_t>());
      count *= static_cast<std::uint64_t>(t.shape.back());
      if (count > (1ULL << 40)) return fail("tensor '" + name + "' is implausibly large");
    }
    const auto& off = v["data_offsets"];
    if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() ||
        !off[1].is_number_unsigned())
      return fail("tensor '" + name + "' data_offsets must be two non-negative integers");
    const auto begin = off[0].get<std::uint64_t>();
    const auto end = off[1].get<std::uint64_t>();
    if (begin > end || end > data_size)
      return fail("tensor '" + name + "' data_offsets [" + std::to_string(begin) + ", " +
                  std::to_string(end) + ") lie outside the " + std::to_string(data_size) +
                  "-byte data section (truncated?)");
    if (end - begin != count * dtype_size(t.dtype))
      return fail("tensor '" + name + "' shape " + shape_text(t.shape) + " needs " +
                  std::to_string(count * dtype_size(t.dtype)) + " bytes but its offsets span " +
                  std::to_string(end - begin));
    if (begin % 4 != 0) return fail("tensor '" + name + "' is not 4-byte aligned");
    ranges.emplace_back(begin, end);
    offsets[name] = {begin, end};
    f.tensors_[name] = t;
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i)
    if (ranges[i].first < ranges[i - 1].second)
      return fail("two tensors overlap in the data section");
  f.bytes_ = std::move(bytes);
  const std::uint8_t* base = f.bytes_.data() + data_start;
  for (auto& [name, t] : f.tensors_) {
    const auto [begin, end] = offsets[name];
    t.bytes = std::span<const std::uint8_t>(base + begin, end - begin);
  }
  return f;
}

const TensorView* SafetensorsFile::find(const std::string& name) const {
  const auto it = tensors_.find(name);
  return it == tensors_.end() ? nullptr : &it->second;
}

const TensorView* SafetensorsFile::checked(const std::string& name, TensorDtype dtype,
                                           const std::vector<std::int64_t>& shape,
                                           Error& error) const {
  const TensorView* t = find(name);
  if (!t)
    error = Error{source_ + ": tensor '" + name + "' is missing"};
  else if (t->dtype != dtype)
    error = Error{source_ + ": tensor '" + name + "' is not " + dtype_name(dtype)};
  else if (t->shape != shape)
    error = Error{source_ + ": tensor '" + name + "' has shape " + shape_text(t->shape) +
                  ", expected " + shape_text(shape)};
  else
    return t;
  return nullptr;
}

Result<std::span<const float>> SafetensorsFile::f32(const std::string& name,
                                                    const std::vector<std::int64_t>& shape) const {
  Error error;
  const TensorView* t = checked(name, TensorDtype::f32, shape, error);
  if (!t) return error;
  return t->as_f32();
}

Result<std::span<const std::int32_t>> SafetensorsFile::i32(const std::string& name,
                                                           const std::vector<std::int64_t>& shape) const {
  Error error;
  const TensorView* t = checked(name, TensorDtype::i32, shape, error);
  if (!t) return error;
  return t->as_i32();
}

}  // namespace sparsebody
