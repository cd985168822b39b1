#include "samples/internal/ray_entry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pccbf::samples::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Narrows [t_min, t_max] to where o + t d lies in [-half, half]; false if that is empty.
bool ClipToSlab(double o, double d, double half, double* t_min, double* t_max) {
  if (std::abs(d) < 1e-15) return std::abs(o) <= half;
  const double t0 = (-half - o) / d;
  const double t1 = (half - o) / d;
  *t_min = std::max(*t_min, std::min(t0, t1));
  *t_max = std::min(*t_max, std::max(t0, t1));
  return *t_min <= *t_max;
}

// Narrows [t_min, t_max] to where (o + t d) has x^2 + y^2 <= r^2; false if that is empty.
bool ClipToDisc(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double* t_min,
                double* t_max) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a < 1e-30) return c <= 0.0;
  const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return false;
  const double root = std::sqrt(discriminant);
  *t_min = std::max(*t_min, (-b - root) / (2.0 * a));
  *t_max = std::min(*t_max, (-b + root) / (2.0 * a));
  return *t_min <= *t_max;
}

}  // namespace

double RayEntry(const SolidPart& part, const Eigen::Vector3d& origin_W,
                const Eigen::Vector3d& direction_W) {
  const Eigen::Matrix3d R_PW = part.X_WP.linear().transpose();
  const Eigen::Vector3d o = R_PW * (origin_W - part.X_WP.translation());
  const Eigen::Vector3d d = R_PW * direction_W;
  const Eigen::Vector3d half = 0.5 * part.size_m;
  double t_min = 0.0;
  double t_max = kInfinity;
  const bool hit = part.shape == SolidPart::Shape::kBox
                       ? ClipToSlab(o.x(), d.x(), half.x(), &t_min, &t_max) &&
                             ClipToSlab(o.y(), d.y(), half.y(), &t_min, &t_max) &&
                             ClipToSlab(o.z(), d.z(), half.z(), &t_min, &t_max)
                       : ClipToSlab(o.z(), d.z(), half.z(), &t_min, &t_max) &&
                             ClipToDisc(o, d, half.x(), &t_min, &t_max);
  return hit ? t_min : kInfinity;
}

}  // namespace pccbf::samples::internal
