#include "model/body_model.hpp"

#include "model/ik_baseline.hpp"

namespace sparsebody {

Result<std::shared_ptr<const BodyModel>> BodyModel::load(const std::string& path) {
  auto file = load_model_file(path);
  if (!file) return file.error();
  return from_file(file.value());  // the file, and its bytes, end here
}

Result<std::shared_ptr<const BodyModel>> BodyModel::from_file(const ModelFile& file) {
  auto net = make_network(file);
  if (!net) return net.error();
  const ModelInfo& info = file;
  return std::shared_ptr<const BodyModel>(new BodyModel(info, std::move(net.value())));
}

std::shared_ptr<const BodyModel> BodyModel::ik_baseline() {
  ModelInfo info;
  info.kind = ModelKind::ik;
  return std::shared_ptr<const BodyModel>(new BodyModel(info, make_ik_baseline()));
}

}  // namespace sparsebody
