#include "core/skeleton.hpp"

#include <algorithm>

namespace sparsebody {

std::optional<Joint> joint_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (kJointNames[i] == name) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

Skeleton Skeleton::standard() {
  // SMPL neutral rest joint locations (metres, T-pose), rounded to 0.1 mm.
  static constexpr double kRest[kJointCount][3] = {
      {-0.0018, -0.2233, 0.0282}, {0.0695, -0.3146, 0.0149},  {-0.0677, -0.3144, 0.0198},
      {-0.0043, -0.1144, 0.0015}, {0.1026, -0.6899, 0.0167},  {-0.1055, -0.6906, 0.0209},
      {0.0026, 0.0190, 0.0029},   {0.0883, -1.0879, -0.0267}, {-0.0872, -1.0844, -0.0200},
      {0.0023, 0.0716, 0.0284},   {0.1196, -1.1434, 0.0929},  {-0.1186, -1.1436, 0.0970},
      {-0.0016, 0.2874, -0.0152}, {0.0781, 0.1913, -0.0092},  {-0.0815, 0.1909, -0.0095},
      {0.0041, 0.3557, 0.0347},   {0.1721, 0.2262, -0.0174},  {-0.1678, 0.2257, -0.0153},
      {0.4356, 0.2129, -0.0402},  {-0.4321, 0.2130, -0.0330}, {0.6831, 0.2225, -0.0415},
      {-0.6869, 0.2218, -0.0430}};
  Skeleton s;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const Vec3 here(kRest[i][0], kRest[i][1], kRest[i][2]);
    const int p = kJointParents[i];
    s.offsets[i] = p < 0 ? Vec3::Zero() : Vec3(here - Vec3(kRest[p][0], kRest[p][1], kRest[p][2]));
  }
  return s;
}

std::array<Vec3, kJointCount> Skeleton::rest_positions() const {
  std::array<Vec3, kJointCount> p;
  p[0] = Vec3::Zero();
  for (std::size_t i = 1; i < kJointCount; ++i) p[i] = p[kJointParents[i]] + offsets[i];
  return p;
}

double Skeleton::head_height() const {
  const auto p = rest_positions();
  const double floor = std::min({p[index(Joint::left_ankle)].y(), p[index(Joint::right_ankle)].y(),
                                 p[index(Joint::left_foot)].y(), p[index(Joint::right_foot)].y()});
  return p[index(Joint::head)].y() - floor;
}

Skeleton Skeleton::scaled_to_head_height(double target_head_height) const {
  Skeleton s = *this;
  const double k = target_head_height / head_height();
  for (auto& o : s.offsets) o *= k;
  return s;
}

}  // namespace sparsebody
