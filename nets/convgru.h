// The paper's ConvGRU video baseline (official models/convgru.py ConvGRU / ConvGRUCell): stacked
// cells, each six 2-D convolutions with bias, stride 1 and zero padding k//2:
//   z = sigmoid(update_i(x) + update_h(h)), r = sigmoid(reset_i(x) + reset_h(h)),
//   h~ = tanh(out_i(x) + out_h(r * h)), h' = (1 - z) * h + z * h~,
// h = 0 at each window's start, a layer's input is the new state of the layer below; the top
// state after the last frame, flattened (C, S, S) row-major, feeds the regressor.
// Convolutions run as im2col + GEMM over every object-window of a step at once.
#pragma once

#include <cstdint>
#include <vector>

#include "nets/kernels.h"
#include "nets/regressor.h"
#include "nets/safetensors.h"

namespace posebench::nets {

class ConvGru {
 public:
  // Keys gru.cells.{l}.{update,reset,out}_{i,h}.{weight,bias} and regressor.*; the ROI size S
  // from regressor.fcn1.weight's width (C_top·S·S). InputError naming key and file.
  static ConvGru Load(const SafetensorsFile& file);

  int64_t c_in() const { return layers_.front().c_in; }
  int64_t roi_size() const { return roi_; }
  int64_t n_layers() const { return static_cast<int64_t>(layers_.size()); }
  int64_t hidden(int64_t layer) const { return layers_[static_cast<size_t>(layer)].c_out; }
  int64_t top_features() const { return layers_.back().c_out * roi_ * roi_; }
  const PoseRegressor& regressor() const { return regressor_; }

  struct Trace {
    // per layer: [windows, length, C_l, S, S] hidden after every step (channels first)
    std::vector<std::vector<float>> steps;
  };
  // x: [windows, length, C_in, S, S] (oldest frame first); top: [windows, C_top·S·S] (c, y, x).
  void Run(const float* x, int64_t windows, int64_t length, int threads, float* top,
           Trace* trace) const;

  // Multiply-adds of Run for one window of `length` frames.
  int64_t Macs(int64_t length) const;

 private:
  struct Layer {
    int64_t c_in = 0, c_out = 0, kernel = 0;
    PackedMatrix input;      // update_i | reset_i | out_i: [C_in·k·k, 3·C_out]
    PackedMatrix hidden_zr;  // update_h | reset_h: [C_out·k·k, 2·C_out]
    PackedMatrix hidden_o;   // out_h: [C_out·k·k, C_out]
  };
  void Im2Col(const float* x_hwc, int64_t images, int64_t channels, int64_t kernel,
              float* cols) const;

  std::vector<Layer> layers_;
  int64_t roi_ = 0;
  PoseRegressor regressor_;
};

}  // namespace posebench::nets
