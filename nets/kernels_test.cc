#include "nets/kernels.h"

#include <cmath>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

namespace posebench::nets {
namespace {

std::vector<float> Random(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> dist(0.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

std::vector<SimdPath> SupportedPaths() {
  std::vector<SimdPath> paths = {SimdPath::kPortable};
  if (SimdPathSupported(SimdPath::kAvx2Fma)) paths.push_back(SimdPath::kAvx2Fma);
  return paths;
}

class RestorePath {
 public:
  RestorePath() : path_(ActiveSimdPath()) {}
  ~RestorePath() { SetSimdPath(path_); }

 private:
  SimdPath path_;
};

TEST(Gemm, MatchesReferenceOnEveryPathAndEdgeSize) {
  RestorePath restore;
  for (SimdPath path : SupportedPaths()) {
    ASSERT_TRUE(SetSimdPath(path));
    for (int64_t m : {1, 3, 6, 7, 13}) {
      for (int64_t n : {1, 15, 16, 17, 40}) {
        for (int64_t k : {0, 1, 5, 255, 256, 300}) {
          const auto a = Random(static_cast<size_t>(m * k), 1);
          const auto b = Random(static_cast<size_t>(k * n), 2);
          const auto bias = Random(static_cast<size_t>(n), 3);
          std::vector<float> want(static_cast<size_t>(m * n));
          GemmReference(a.data(), m, k, b.data(), n, bias.data(), want.data());
          const PackedMatrix packed = PackKN(b.data(), k, n, bias.data());
          std::vector<float> got(static_cast<size_t>(m * n), NAN);
          Gemm(a.data(), m, k, packed, got.data(), n, 1);
          for (size_t i = 0; i < got.size(); ++i) {
            ASSERT_NEAR(got[i], want[i], 1e-4 * (1.0 + std::sqrt(static_cast<double>(k))))
                << SimdPathName(path) << " m=" << m << " n=" << n << " k=" << k << " i=" << i;
          }
        }
      }
    }
  }
}

TEST(Gemm, TransposedPackingAndStrides) {
  const int64_t m = 5, n = 20, k = 33, lda = 40, ldc = 24;
  const auto a = Random(static_cast<size_t>(m * lda), 4);
  const auto w = Random(static_cast<size_t>(n * k), 5);  // [n, k] like nn.Linear
  std::vector<float> b(static_cast<size_t>(k * n));
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = 0; j < k; ++j) b[j * n + i] = w[i * k + j];
  }
  std::vector<float> a_dense(static_cast<size_t>(m * k));
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < k; ++j) a_dense[i * k + j] = a[i * lda + j];
  }
  std::vector<float> want(static_cast<size_t>(m * n));
  GemmReference(a_dense.data(), m, k, b.data(), n, nullptr, want.data());
  std::vector<float> got(static_cast<size_t>(m * ldc), -7.0f);
  Gemm(a.data(), m, lda, PackNK(w.data(), n, k, nullptr), got.data(), ldc, 1);
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < n; ++j) EXPECT_NEAR(got[i * ldc + j], want[i * n + j], 1e-4);
    for (int64_t j = n; j < ldc; ++j) EXPECT_EQ(got[i * ldc + j], -7.0f);  // untouched
  }
}

TEST(Gemm, SameBitsForOneAndTwoThreads) {
  RestorePath restore;
  for (SimdPath path : SupportedPaths()) {
    ASSERT_TRUE(SetSimdPath(path));
    const int64_t m = 25, n = 2304, k = 768;
    const auto a = Random(static_cast<size_t>(m * k), 6);
    const auto b = Random(static_cast<size_t>(k * n), 7);
    const PackedMatrix packed = PackKN(b.data(), k, n, nullptr);
    std::vector<float> one(static_cast<size_t>(m * n)), two(static_cast<size_t>(m * n));
    Gemm(a.data(), m, k, packed, one.data(), n, 1);
    Gemm(a.data(), m, k, packed, two.data(), n, 2);
    EXPECT_EQ(one, two) << SimdPathName(path);
  }
}

TEST(SimdEnv, EnvironmentForcesThePortablePath) {
  const char* expect = std::getenv("POSEBENCH_EXPECT_SIMD");
  if (expect == nullptr) GTEST_SKIP() << "runs under ctest nets_fixtures_env_sse2 only";
  EXPECT_STREQ(SimdPathName(ActiveSimdPath()), expect);
}

}  // namespace
}  // namespace posebench::nets
