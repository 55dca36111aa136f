#include "nets/kernels.h"

#include <omp.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "nets/kernels_internal.h"

namespace posebench::nets {
namespace internal {
namespace {

constexpr int64_t kNr = PackedMatrix::kPanelWidth;
constexpr int64_t kKc = 256;

#if defined(__SSE2__)
// SSE2 (the x86-64 baseline): a 6 x 8 micro-tile, the panel's two 8-column halves in turn
// (12 accumulators + 2 B + 1 A of the 16 xmm registers). Multiply then add (no FMA).
constexpr int64_t kMr = 6;

template <int MR>
void HalfTile(const float* a, int64_t lda, const float* b, int64_t kc, const float* bias,
              bool first, float* c, int64_t ldc, int64_t ncols) {
  __m128 acc0[MR];
  __m128 acc1[MR];
  float tmp[8];
  for (int r = 0; r < MR; ++r) {
    if (first) {
      acc0[r] = _mm_loadu_ps(bias);
      acc1[r] = _mm_loadu_ps(bias + 4);
    } else {
      for (int64_t j = 0; j < 8; ++j) tmp[j] = j < ncols ? c[r * ldc + j] : 0.0f;
      acc0[r] = _mm_loadu_ps(tmp);
      acc1[r] = _mm_loadu_ps(tmp + 4);
    }
  }
  for (int64_t p = 0; p < kc; ++p) {
    const __m128 b0 = _mm_loadu_ps(b + p * kNr);
    const __m128 b1 = _mm_loadu_ps(b + p * kNr + 4);
    for (int r = 0; r < MR; ++r) {
      const __m128 av = _mm_set1_ps(a[r * lda + p]);
      acc0[r] = _mm_add_ps(acc0[r], _mm_mul_ps(av, b0));
      acc1[r] = _mm_add_ps(acc1[r], _mm_mul_ps(av, b1));
    }
  }
  for (int r = 0; r < MR; ++r) {
    _mm_storeu_ps(tmp, acc0[r]);
    _mm_storeu_ps(tmp + 4, acc1[r]);
    for (int64_t j = 0; j < ncols && j < 8; ++j) c[r * ldc + j] = tmp[j];
  }
}

template <int MR>
void Tile(const float* a, int64_t lda, const float* b, int64_t kc, const float* bias, bool first,
          float* c, int64_t ldc, int64_t ncols) {
  HalfTile<MR>(a, lda, b, kc, bias, first, c, ldc, std::min<int64_t>(ncols, 8));
  // A null pointer must not be offset (UB): bias is null after the first k block, and the
  // packed b is null when k is 0.
  if (ncols > 8) {
    HalfTile<MR>(a, lda, b != nullptr ? b + 8 : nullptr, kc, bias != nullptr ? bias + 8 : nullptr,
                 first, c + 8, ldc, ncols - 8);
  }
}

void PortableTile(int64_t rows, const float* a, int64_t lda, const float* b, int64_t kc,
                  const float* bias, bool first, float* c, int64_t ldc, int64_t ncols) {
  switch (rows) {
    case 6:
      return Tile<6>(a, lda, b, kc, bias, first, c, ldc, ncols);
    case 5:
      return Tile<5>(a, lda, b, kc, bias, first, c, ldc, ncols);
    case 4:
      return Tile<4>(a, lda, b, kc, bias, first, c, ldc, ncols);
    case 3:
      return Tile<3>(a, lda, b, kc, bias, first, c, ldc, ncols);
    case 2:
      return Tile<2>(a, lda, b, kc, bias, first, c, ldc, ncols);
    default:
      return Tile<1>(a, lda, b, kc, bias, first, c, ldc, ncols);
  }
}
#else
// Plain C++ elsewhere.
constexpr int64_t kMr = 4;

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
#endif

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
        PortableTile(std::min(kMr, m - i), a + i * lda + k0, lda, b, kc,
                     bias != nullptr ? bias + col : nullptr, k0 == 0, c + i * ldc + col, ldc,
                     ncols);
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

double MeasureAvx2PeakGflops(double seconds) {
  if (!CpuHasAvx2Fma()) return 0.0;
  int64_t iterations = 1 << 20;
  for (;;) {
    // Thread CPU time, so that other processes on a shared machine do not dilute the figure.
    timespec t0{}, t1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    volatile float sink = internal::Avx2FmaPeakLoop(iterations);
    (void)sink;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    const double elapsed = static_cast<double>(t1.tv_sec - t0.tv_sec) +
                           1e-9 * static_cast<double>(t1.tv_nsec - t0.tv_nsec);
    if (elapsed >= seconds || iterations > (int64_t{1} << 40)) {
      return static_cast<double>(iterations) * 160.0 / elapsed * 1e-9;
    }
    iterations *= 2;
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
