// The per-path GEMM kernels behind nets::Gemm. Declarations only, with built-in types: the
// AVX2 translation unit must share no inline code with the others (one definition of an inline
// function is kept by the linker, whatever -m flags compiled it).
#pragma once

#include <cstdint>

namespace posebench::nets::internal {

// C[m, 0:n] (columns of panels [panel_begin, panel_end)) = A·B + bias over B's packed panels
// (k rows of 16 floats each, panel p at packed + p·k·16) and the padded bias.
using GemmPanelsFn = void (*)(const float* a, int64_t m, int64_t lda, const float* packed,
                              const float* bias, int64_t k, int64_t n, int64_t panel_begin,
                              int64_t panel_end, float* c, int64_t ldc);

void GemmPanelsPortable(const float* a, int64_t m, int64_t lda, const float* packed,
                        const float* bias, int64_t k, int64_t n, int64_t panel_begin,
                        int64_t panel_end, float* c, int64_t ldc);
void GemmPanelsAvx2Fma(const float* a, int64_t m, int64_t lda, const float* packed,
                       const float* bias, int64_t k, int64_t n, int64_t panel_begin,
                       int64_t panel_end, float* c, int64_t ldc);

// The FMA throughput of one core: `iterations` rounds of 10 independent 8-wide FMAs
// (160 FLOP each); returns a value derived from the sums so the loop is not optimised away.
float Avx2FmaPeakLoop(int64_t iterations);

}  // namespace posebench::nets::internal
