#include "synth/random.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/splitmix64.h"

namespace posebench::synth {

uint64_t DeriveSeed(uint64_t seed, std::initializer_list<uint64_t> tags) {
  uint64_t h = SplitMix64(seed);
  for (uint64_t tag : tags) h = SplitMix64(h ^ SplitMix64(tag + 0x632BE59BD9B4E019ull));
  return h;
}

int Rng::UniformInt(int lo, int hi) {
  const uint64_t range = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1;
  // Rejection sampling: no modulo bias, exact on every platform.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return static_cast<int>(static_cast<int64_t>(lo) + static_cast<int64_t>(x % range));
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = Uniform();
  while (u1 <= 0.0) u1 = Uniform();
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

Eigen::Vector3d Rng::UnitVector() {
  while (true) {
    const Eigen::Vector3d v(Normal(), Normal(), Normal());
    const double n = v.norm();
    if (n > 1e-9) return v / n;
  }
}

Eigen::Matrix3d Rng::Rotation() {
  while (true) {
    Eigen::Quaterniond q(Normal(), Normal(), Normal(), Normal());
    if (q.norm() > 1e-9) return q.normalized().toRotationMatrix();
  }
}

Eigen::Matrix3d Rng::SmallRotation(double sigma_rad) {
  const Eigen::Vector3d axis = UnitVector();
  const double angle = std::abs(Normal()) * sigma_rad;
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace posebench::synth
