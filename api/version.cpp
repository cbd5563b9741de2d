#include "sparsebody/version.hpp"

namespace sparsebody::api {

const char* version() noexcept {
  return SPARSEBODY_VERSION_STRING;
}

}  // namespace sparsebody::api
