// Training data export: for every BVH take, the canonical motion (ground truth) and the
// features the run-time pipeline computes from simulated devices for it, so training
// never recomputes features in Python. Written as one safetensors file (the layout is in
// docs/dataset.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "pipeline/features.hpp"

namespace sparsebody {

struct DatasetOptions {
  double rate_hz = kModelRateHz;
  int augmentations = 2;   // simulated-device runs per take (each its own noise seed)
  bool random_yaw = true;  // turn each run by a random yaw about +Y
  double validation_fraction = 0.1;
  std::uint64_t seed = 1;
  VelocitySource velocity = VelocitySource::world;  // normalised: the model card's ablation
};

struct DatasetSummary {
  std::size_t takes = 0;
  std::size_t train_takes = 0;
  std::size_t validation_takes = 0;
  std::size_t frames = 0;
  std::vector<std::string> skipped;  // "file: reason" for takes that could not be used
};

// Every *.bvh under `path` (a file or a folder, searched recursively, sorted by name).
Result<std::vector<std::string>> find_bvh_files(const std::string& path);

// True when a take (by file stem) belongs to the validation split: a hash of the stem,
// so the split never depends on which other files are present.
bool is_validation_take(const std::string& stem, double validation_fraction);

Result<DatasetSummary> export_dataset(const std::vector<std::string>& bvh_files,
                                      const std::string& out_path, const DatasetOptions& options);

}  // namespace sparsebody
