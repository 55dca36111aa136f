// Deterministic random numbers for the synthetic dataset. std::mt19937_64 is specified exactly by
// the standard, but std::uniform_real_distribution / std::normal_distribution are not (their
// output differs between standard libraries), so the distributions are written out here.
//
// Every independent part of the dataset (a scene's layout, a method's errors on one frame) gets
// its own stream, seeded by DeriveSeed(seed, tags...): the files do not depend on the order in
// which frames are generated, hence not on the thread count.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>

#include <Eigen/Core>

namespace posebench::synth {

// A 64-bit seed mixed from `seed` and the tags (splitmix64 finaliser, one round per tag).
uint64_t DeriveSeed(uint64_t seed, std::initializer_list<uint64_t> tags);

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  uint64_t Next() { return engine_(); }
  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi] (inclusive); lo <= hi.
  int UniformInt(int lo, int hi);
  bool Bernoulli(double p) { return Uniform() < p; }
  // Standard normal, Box-Muller (both values of a pair are used).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  // Uniform on the unit sphere.
  Eigen::Vector3d UnitVector();
  // Uniformly distributed rotation (normalised 4D Gaussian quaternion).
  Eigen::Matrix3d Rotation();
  // A rotation about a uniformly random axis by an angle whose magnitude is |N(0, sigma_rad)|.
  Eigen::Matrix3d SmallRotation(double sigma_rad);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace posebench::synth
