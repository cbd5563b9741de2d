// Names, the joint hierarchy and skeleton helpers: the stages' own definitions
// (core/skeleton.hpp, core/device_sample.hpp), behind the API's types.
#include "api/convert.hpp"

namespace sparsebody::api {

static_assert(kJointCount == sparsebody::kJointCount);
static_assert(kDeviceCount == sparsebody::kDeviceCount);
static_assert(index(Joint::right_wrist) == sparsebody::index(sparsebody::Joint::right_wrist));
static_assert(index(Device::right_hand) == sparsebody::index(DeviceRole::right_hand));
static_assert(static_cast<int>(DeviceState::lost) ==
              static_cast<int>(sparsebody::DeviceState::lost));

std::string_view device_name(Device device) noexcept {
  return valid_device(device) ? kDeviceNames[index(device)] : std::string_view{};
}

std::optional<Device> device_from_name(std::string_view name) noexcept {
  const auto d = sparsebody::device_from_name(name);
  if (!d) return std::nullopt;
  return static_cast<Device>(sparsebody::index(*d));
}

std::string_view joint_name(Joint joint) noexcept {
  return index(joint) < kJointCount ? kJointNames[index(joint)] : std::string_view{};
}

std::optional<Joint> joint_from_name(std::string_view name) noexcept {
  const auto j = sparsebody::joint_from_name(name);
  if (!j) return std::nullopt;
  return static_cast<Joint>(sparsebody::index(*j));
}

int joint_parent(Joint joint) noexcept {
  return index(joint) < kJointCount ? kJointParents[index(joint)] : -1;
}

Skeleton Skeleton::standard() noexcept {
  return to_api(sparsebody::Skeleton::standard());
}

double Skeleton::head_height() const noexcept {
  return to_internal(*this).head_height();
}

Skeleton Skeleton::scaled_to_head_height(double metres) const noexcept {
  return to_api(to_internal(*this).scaled_to_head_height(metres));
}

}  // namespace sparsebody::api
