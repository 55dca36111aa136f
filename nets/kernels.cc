#include "nets/kernels.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "nets/kernels_internal.h"

namespace posebench::nets {
namespace internal {
namespace {

constexpr int64_t kNr = PackedMatrix::kPanelWidth;
constexpr int64_t kMr = 4;
constexpr int64_t kKc = 256;

// Plain C++ micro-tile; the compiler vectorises the 16-wide inner loops for the baseline target.
void PortableTile(int64_t rows, const float* a, int64_t lda, const float* b, int64_t kc,
                  const float* bias, bool first, float* c, int64_t ldc, int64_t ncols) {
  float acc[kMr][kNr];
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t j = 0; j < kNr; ++j) {
      acc[r][j] = first ? bias[j] : (j < ncols ? c[r * ldc + j] : 0.0f);
    }
  }
  for (int64_t p = 0; p < kc; ++p) {
    const float* bp = b + p * kNr;
    for (int64_t r = 0; r < rows; ++r) {
      const float av = a[r * lda + p];
      for (int64_t j = 0; j < kNr; ++j) acc[r][j] += av * bp[j];
    }
  }
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t j = 0; j < ncols; ++j) c[r * ldc + j] = acc[r][j];
  }
}

}  // namespace

void GemmPanelsPortable(const float* a, int64_t m, int64_t lda, const float* packed,
                        const float* bias, int64_t k, int64_t n, int64_t panel_begin,
                        int64_t panel_end, float* c, int64_t ldc) {
  for (int64_t k0 = 0; k0 < k || (k0 == 0 && k == 0); k0 += kKc) {
    const int64_t kc = std::min(kKc, k - k0);
    for (int64_t p = panel_begin; p < panel_end; ++p) {
      const float* b = packed + p * k * kNr + k0 * kNr;
      const int64_t col = p * kNr;
      const int64_t ncols = std::min(kNr, n - col);
      for (int64_t i = 0; i < m; i += kMr) {
        PortableTile(std::min(kMr, m - i), a + i * lda + k0, lda, b, kc, bias + col, k0 == 0,
                     c + i * ldc + col, ldc, ncols);
      }
    }
    if (k == 0) break;
  }
}

}  // namespace internal

namespace {

bool CpuHasAvx2Fma() {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

SimdPath ChooseOnce() {
  const char* forced = std::getenv("POSEBENCH_SIMD");
  if (forced != nullptr && std::string(forced) == "sse2") return SimdPath::kPortable;
  return CpuHasAvx2Fma() ? SimdPath::kAvx2Fma : SimdPath::kPortable;
}

std::atomic<SimdPath>& Active() {
  static std::atomic<SimdPath> active{ChooseOnce()};
  return active;
}

internal::GemmPanelsFn KernelFor(SimdPath path) {
  return path == SimdPath::kAvx2Fma ? &internal::GemmPanelsAvx2Fma : &internal::GemmPanelsPortable;
}

// Below this many multiply-adds a product runs on one thread (the fork costs more).
constexpr int64_t kParallelMinMacs = 1 << 18;

}  // namespace

const char* SimdPathName(SimdPath path) { return path == SimdPath::kAvx2Fma ? "avx2+fma" : "sse2"; }

SimdPath ActiveSimdPath() { return Active().load(); }

bool SimdPathSupported(SimdPath path) { return path == SimdPath::kPortable || CpuHasAvx2Fma(); }

bool SetSimdPath(SimdPath path) {
  if (!SimdPathSupported(path)) return false;
  Active().store(path);
  return true;
}

PackedMatrix PackKN(const float* b, int64_t k, int64_t n, const float* bias) {
  PackedMatrix packed;
  packed.k = k;
  packed.n = n;
  const int64_t panels = packed.NumPanels();
  packed.panels.assign(static_cast<size_t>(panels * k * PackedMatrix::kPanelWidth), 0.0f);
  packed.bias.assign(static_cast<size_t>(panels * PackedMatrix::kPanelWidth), 0.0f);
  for (int64_t p = 0; p < panels; ++p) {
    for (int64_t row = 0; row < k; ++row) {
      for (int64_t j = 0; j < PackedMatrix::kPanelWidth; ++j) {
        const int64_t col = p * PackedMatrix::kPanelWidth + j;
        if (col < n) {
          packed.panels[static_cast<size_t>((p * k + row) * PackedMatrix::kPanelWidth + j)] =
              b[row * n + col];
        }
      }
    }
  }
  if (bias != nullptr) std::copy(bias, bias + n, packed.bias.begin());
  return packed;
}

PackedMatrix PackNK(const float* w, int64_t n, int64_t k, const float* bias) {
  std::vector<float> transposed(static_cast<size_t>(k * n));
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = 0; j < k; ++j) transposed[static_cast<size_t>(j * n + i)] = w[i * k + j];
  }
  return PackKN(transposed.data(), k, n, bias);
}

void Gemm(const float* a, int64_t m, int64_t lda, const PackedMatrix& b, float* c, int64_t ldc,
          int threads) {
  if (m == 0 || b.n == 0) return;
  const internal::GemmPanelsFn kernel = KernelFor(ActiveSimdPath());
  const int64_t panels = b.NumPanels();
  const int workers = static_cast<int>(
      std::min<int64_t>(ResolveThreads(threads), m * b.n * b.k >= kParallelMinMacs ? panels : 1));
  if (workers <= 1) {
    kernel(a, m, lda, b.panels.data(), b.bias.data(), b.k, b.n, 0, panels, c, ldc);
    return;
  }
  // Contiguous panel ranges per thread: each output column is computed by one thread in the
  // same order as on one thread.
#pragma omp parallel num_threads(workers)
  {
    const int64_t t = omp_get_thread_num();
    const int64_t nt = omp_get_num_threads();
    const int64_t begin = panels * t / nt;
    const int64_t end = panels * (t + 1) / nt;
    kernel(a, m, lda, b.panels.data(), b.bias.data(), b.k, b.n, begin, end, c, ldc);
  }
}

void GemmReference(const float* a, int64_t m, int64_t k, const float* b, int64_t n,
                   const float* bias, float* c) {
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < n; ++j) {
      double sum = bias != nullptr ? bias[j] : 0.0;
      for (int64_t p = 0; p < k; ++p) sum += static_cast<double>(a[i * k + p]) * b[p * n + j];
      c[i * n + j] = static_cast<float>(sum);
    }
  }
}

}  // namespace posebench::nets
