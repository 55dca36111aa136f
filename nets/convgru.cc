#include "nets/convgru.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "nets/ops.h"

namespace posebench::nets {
namespace {

// Stacks the [C_out, C_in, k, k] weights of `names` (each viewed as [C_out, C_in·k·k]) into one
// packed [C_in·k·k, n·C_out] matrix.
PackedMatrix StackConvs(const SafetensorsFile& file, const std::string& prefix,
                        const std::vector<std::string>& names, int64_t c_out, int64_t c_in,
                        int64_t kernel) {
  const int64_t kk = c_in * kernel * kernel;
  std::vector<float> w;
  std::vector<float> b;
  for (const std::string& name : names) {
    const Tensor wi =
        file.Float32(ResolveKey(file, prefix + name + ".weight"), {c_out, c_in, kernel, kernel});
    const Tensor bi = file.Float32(ResolveKey(file, prefix + name + ".bias"), {c_out});
    w.insert(w.end(), wi.data.begin(), wi.data.end());
    b.insert(b.end(), bi.data.begin(), bi.data.end());
  }
  return PackNK(w.data(), static_cast<int64_t>(names.size()) * c_out, kk, b.data());
}

}  // namespace

ConvGru ConvGru::Load(const SafetensorsFile& file) {
  ConvGru m;
  for (int64_t l = 0;; ++l) {
    const std::string p = "gru.cells." + std::to_string(l) + ".";
    if (!file.Has(ResolveKey(file, p + "update_i.weight"))) break;
    const std::vector<int64_t> s =
        file.Shape(ResolveKey(file, p + "update_i.weight"), DType::kF32, {-1, -1, -1, -1});
    Layer layer;
    layer.c_out = s[0];
    layer.c_in = s[1];
    layer.kernel = s[2];
    if (s[2] != s[3] || s[2] % 2 == 0) {
      throw InputError(file.path(), "tensor '" + p + "update_i.weight'",
                       "expected a square odd kernel, got shape " + ShapeString(s));
    }
    if (l > 0 && layer.c_in != m.layers_.back().c_out) {
      throw InputError(file.path(), "tensor '" + p + "update_i.weight'",
                       "expected " + std::to_string(m.layers_.back().c_out) +
                           " input channels (the layer below's hidden size), got " +
                           std::to_string(layer.c_in));
    }
    layer.input =
        StackConvs(file, p, {"update_i", "reset_i", "out_i"}, layer.c_out, layer.c_in, s[2]);
    layer.hidden_zr = StackConvs(file, p, {"update_h", "reset_h"}, layer.c_out, layer.c_out, s[2]);
    layer.hidden_o = StackConvs(file, p, {"out_h"}, layer.c_out, layer.c_out, s[2]);
    m.layers_.push_back(std::move(layer));
  }
  if (m.layers_.empty()) {
    throw InputError(file.path(), "tensor 'gru.cells.0.update_i.weight'",
                     "missing (no ConvGRU cell)");
  }
  const std::string fcn1 = ResolveKey(file, "regressor.fcn1.weight");
  const int64_t in = file.Shape(fcn1, DType::kF32, {-1, -1})[1];
  const int64_t c_top = m.layers_.back().c_out;
  const auto roi = static_cast<int64_t>(std::llround(std::sqrt(static_cast<double>(in / c_top))));
  if (roi * roi * c_top != in) {
    throw InputError(file.path(), "tensor '" + fcn1 + "'",
                     "expected C_top·S·S inputs with C_top = " + std::to_string(c_top) + ", got " +
                         std::to_string(in));
  }
  m.roi_ = roi;
  m.regressor_ = PoseRegressor::Load(file, in);
  return m;
}

void ConvGru::Im2Col(const float* x_hwc, int64_t images, int64_t channels, int64_t kernel,
                     float* cols) const {
  const int64_t s = roi_;
  const int64_t pad = kernel / 2;
  const int64_t kk = channels * kernel * kernel;
  for (int64_t img = 0; img < images; ++img) {
    for (int64_t y = 0; y < s; ++y) {
      for (int64_t x = 0; x < s; ++x) {
        float* col = cols + ((img * s + y) * s + x) * kk;
        for (int64_t c = 0; c < channels; ++c) {
          for (int64_t ky = 0; ky < kernel; ++ky) {
            const int64_t yy = y + ky - pad;
            for (int64_t kx = 0; kx < kernel; ++kx) {
              const int64_t xx = x + kx - pad;
              const bool inside = yy >= 0 && yy < s && xx >= 0 && xx < s;
              // Cross-correlation, as torch Conv2d: no kernel flip.
              col[(c * kernel + ky) * kernel + kx] =
                  inside ? x_hwc[((img * s + yy) * s + xx) * channels + c] : 0.0f;
            }
          }
        }
      }
    }
  }
}

void ConvGru::Run(const float* x, int64_t windows, int64_t length, int threads, float* top,
                  Trace* trace) const {
  const int64_t s2 = roi_ * roi_;
  const int64_t pixels = windows * s2;  // GEMM rows: every pixel of every window
  const int64_t c0 = c_in();
  if (trace != nullptr) {
    trace->steps.assign(layers_.size(), {});
    for (size_t l = 0; l < layers_.size(); ++l) {
      trace->steps[l].assign(static_cast<size_t>(windows * length * layers_[l].c_out * s2), 0.0f);
    }
  }
  std::vector<std::vector<float>> h(layers_.size());
  for (size_t l = 0; l < layers_.size(); ++l) {
    h[l].assign(static_cast<size_t>(pixels * layers_[l].c_out), 0.0f);  // h = 0 at the start
  }
  std::vector<float> input(static_cast<size_t>(pixels * c0));
  thread_local std::vector<float> cols, gi, gh, go, rh, z;  // scratch reused between calls
  for (int64_t t = 0; t < length; ++t) {
    // Frame t of every window, channels first -> channels last.
    for (int64_t w = 0; w < windows; ++w) {
      const float* src = x + (w * length + t) * c0 * s2;
      for (int64_t c = 0; c < c0; ++c) {
        for (int64_t p = 0; p < s2; ++p) input[(w * s2 + p) * c0 + c] = src[c * s2 + p];
      }
    }
    const float* layer_in = input.data();
    for (size_t l = 0; l < layers_.size(); ++l) {
      const Layer& layer = layers_[l];
      const int64_t c = layer.c_out;
      const int64_t k = layer.kernel;
      cols.resize(static_cast<size_t>(pixels * layer.c_in * k * k));
      Im2Col(layer_in, windows, layer.c_in, k, cols.data());
      gi.resize(static_cast<size_t>(pixels * 3 * c));
      Gemm(cols.data(), pixels, layer.input.k, layer.input, gi.data(), 3 * c, threads);
      cols.resize(static_cast<size_t>(pixels * c * k * k));
      Im2Col(h[l].data(), windows, c, k, cols.data());
      gh.resize(static_cast<size_t>(pixels * 2 * c));
      Gemm(cols.data(), pixels, layer.hidden_zr.k, layer.hidden_zr, gh.data(), 2 * c, threads);
      rh.resize(static_cast<size_t>(pixels * c));
      z.resize(static_cast<size_t>(pixels * c));
      for (int64_t p = 0; p < pixels; ++p) {
        for (int64_t j = 0; j < c; ++j) {
          z[p * c + j] = Sigmoid(gi[p * 3 * c + j] + gh[p * 2 * c + j]);
          const float r = Sigmoid(gi[p * 3 * c + c + j] + gh[p * 2 * c + c + j]);
          rh[p * c + j] = r * h[l][p * c + j];
        }
      }
      Im2Col(rh.data(), windows, c, k, cols.data());
      go.resize(static_cast<size_t>(pixels * c));
      Gemm(cols.data(), pixels, layer.hidden_o.k, layer.hidden_o, go.data(), c, threads);
      for (int64_t p = 0; p < pixels; ++p) {
        for (int64_t j = 0; j < c; ++j) {
          const float candidate = std::tanh(gi[p * 3 * c + 2 * c + j] + go[p * c + j]);
          const float zz = z[p * c + j];
          float& hv = h[l][p * c + j];
          hv = (1.0f - zz) * hv + zz * candidate;
        }
      }
      if (trace != nullptr) {
        for (int64_t w = 0; w < windows; ++w) {
          float* dst = trace->steps[l].data() + (w * length + t) * c * s2;
          for (int64_t j = 0; j < c; ++j) {
            for (int64_t p = 0; p < s2; ++p) dst[j * s2 + p] = h[l][(w * s2 + p) * c + j];
          }
        }
      }
      layer_in = h[l].data();
    }
  }
  const std::vector<float>& h_top = h.back();
  const int64_t c_top = layers_.back().c_out;
  for (int64_t w = 0; w < windows; ++w) {
    for (int64_t j = 0; j < c_top; ++j) {
      for (int64_t p = 0; p < s2; ++p) {
        top[(w * c_top + j) * s2 + p] = h_top[(w * s2 + p) * c_top + j];
      }
    }
  }
}

int64_t ConvGru::Macs(int64_t length) const {
  const int64_t s2 = roi_ * roi_;
  int64_t macs = 0;
  for (const Layer& l : layers_) {
    const int64_t kk = l.kernel * l.kernel;
    macs += s2 * kk * (3 * l.c_out * l.c_in + 3 * l.c_out * l.c_out);
  }
  return macs * length + regressor_.in_features() * regressor_.hidden();
}

}  // namespace posebench::nets
