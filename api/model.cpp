#include "sparsebody/model.hpp"

#include "api/convert.hpp"
#include "model/model_catalog.hpp"

namespace sparsebody::api {

struct Model::Impl {
  std::shared_ptr<const BodyModel> model;
  ModelInfo info;
};

Result<Model> Model::load(const std::string& name_or_path) {
  return guarded(ErrorCode::model, "Model::load", [&]() -> Result<Model> {
    auto loaded = load_model(name_or_path);
    if (!loaded) return api_error(ErrorCode::model, loaded.error());
    auto impl = std::make_shared<Impl>();
    impl->model = std::move(loaded.value());
    const sparsebody::ModelInfo& m = impl->model->info();
    impl->info.kind = std::string(to_string(m.kind));
    impl->info.path = m.source;
    impl->info.rate_hz = m.rate_hz;
    impl->info.parameters = impl->model->parameters();
    impl->info.written_by = m.written_by;
    impl->info.data_hash = m.data_hash;
    return Model(std::move(impl));
  });
}

const ModelInfo& Model::info() const noexcept {
  return impl_->info;
}

const std::shared_ptr<const BodyModel>& ModelAccess::body_model(const Model& m) noexcept {
  return m.impl_->model;
}

}  // namespace sparsebody::api
