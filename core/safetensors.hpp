// safetensors files (https://github.com/huggingface/safetensors): an 8-byte little-endian
// header length, a JSON header mapping tensor names to dtype, shape and byte offsets
// (plus a "__metadata__" map of strings), then the raw little-endian tensor bytes.
// Used for training data (written by `sparsebody dataset`) and model weights.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace sparsebody {

enum class TensorDtype { f32, i32, i64 };

struct TensorView {
  TensorDtype dtype = TensorDtype::f32;
  std::vector<std::int64_t> shape;
  std::span<const std::uint8_t> bytes;

  std::int64_t element_count() const;
  // Valid only for the matching dtype (checked by the reader against the shape).
  std::span<const float> as_f32() const;
  std::span<const std::int32_t> as_i32() const;
};

class SafetensorsWriter {
 public:
  void add(const std::string& name, std::vector<std::int64_t> shape, std::span<const float> data);
  void add(const std::string& name, std::vector<std::int64_t> shape,
           std::span<const std::int32_t> data);
  void set_metadata(const std::string& key, const std::string& value) { metadata_[key] = value; }
  Status write(const std::string& path) const;

 private:
  struct Entry {
    std::string name;
    TensorDtype dtype;
    std::vector<std::int64_t> shape;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Entry> entries_;
  std::map<std::string, std::string> metadata_;
};

// Owns the file's bytes; views point into them. Every structural property is checked:
// header length within the file, valid JSON, known dtypes, shapes whose byte size
// matches the offsets, offsets within the data section, no overlaps, metadata strings.
class SafetensorsFile {
 public:
  static Result<SafetensorsFile> read(const std::string& path);
  static Result<SafetensorsFile> parse(std::vector<std::uint8_t> bytes, const std::string& source);

  bool has(const std::string& name) const { return tensors_.count(name) > 0; }
  const TensorView* find(const std::string& name) const;
  const std::map<std::string, TensorView>& tensors() const { return tensors_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  const std::string& source() const { return source_; }

  // The named float tensor with exactly this shape, or an Error naming file, tensor and
  // both shapes.
  Result<std::span<const float>> f32(const std::string& name,
                                     const std::vector<std::int64_t>& shape) const;
  Result<std::span<const std::int32_t>> i32(const std::string& name,
                                            const std::vector<std::int64_t>& shape) const;

 private:
  const TensorView* checked(const std::string& name, TensorDtype dtype,
                            const std::vector<std::int64_t>& shape, Error& error) const;

  std::string source_;
  std::vector<std::uint8_t> bytes_;
  std::map<std::string, TensorView> tensors_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace sparsebody
