// The VideoPose temporal head (official models/convgru.py `Transformer` + models/model.py
// `Linear` regressor and future predictor, eval mode): encoder Linear, learned positions 0..L-1
// of each window, n GPT-2 blocks (pre-LayerNorm eps 1e-5, causal multi-head attention scaled by
// 1/sqrt(head_dim), Conv1D weights [in, out], MLP 4·D with gelu_new), ln_f, then the regressor at
// the last position. Every size comes from the tensors' shapes; n_head from the metadata.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "nets/kernels.h"
#include "nets/regressor.h"
#include "nets/safetensors.h"

namespace posebench::nets {

struct TransformerOptions {
  int n_head = 0;  // 0: the weights' metadata "n_head"
};

class VideoPoseTransformer {
 public:
  // InputError naming the key and the file for a missing tensor, a wrong shape or dtype.
  static VideoPoseTransformer Load(const SafetensorsFile& file, const TransformerOptions& options);

  int64_t d_in() const { return encoder_.k; }
  int64_t d_model() const { return encoder_.n; }
  int64_t n_layer() const { return static_cast<int64_t>(blocks_.size()); }
  int64_t n_head() const { return n_head_; }
  int64_t positions() const { return positions_; }
  bool has_future() const { return future0_.has_value(); }
  const PoseRegressor& regressor() const { return regressor_; }

  // e = x W^T + b for `rows` feature rows [rows, d_in] -> [rows, d_model]. A frame's encoding
  // does not depend on its window, so callers encode each frame once.
  void Encode(const float* x, int64_t rows, float* e, int threads) const;

  // Residual stream after the embedding and after each block (tests compare them).
  struct Trace {
    std::vector<float> embed;                   // [windows, length, D]
    std::vector<std::vector<float>> block_out;  // per block [windows, length, D]
  };
  // `encoded`: windows × length rows of Encode() output, window-major, oldest first.
  // last: [windows, D] ln_f output at each window's last position. all_positions (optional):
  // [windows, length, D] at every position (then every block runs on every row; without it the
  // last block runs only the last positions, which is all the regressor needs).
  // InputError when length exceeds the position table.
  void Decode(const float* encoded, int64_t windows, int64_t length, int threads, float* last,
              float* all_positions, Trace* trace) const;

  // future_predictor: ReLU(h F0^T + b0) F2^T + b2 for `rows` hidden rows (requires has_future()).
  void Future(const float* hidden, int64_t rows, float* out, int threads) const;

  // Multiply-adds of Decode for one window of `length` (last positions only), for GFLOP/s.
  int64_t DecodeMacs(int64_t length) const;

 private:
  struct Block {
    std::vector<float> ln1_g, ln1_b, ln2_g, ln2_b;
    PackedMatrix c_attn, c_proj, c_fc, mlp_proj;
  };
  void Attention(const float* qkv, int64_t windows, int64_t length, bool last_only,
                 float* out) const;

  PackedMatrix encoder_;
  std::vector<float> wpe_;
  int64_t positions_ = 0;
  int64_t n_head_ = 0;
  std::vector<Block> blocks_;
  std::vector<float> lnf_g_, lnf_b_;
  std::optional<PackedMatrix> future0_, future2_;
  PoseRegressor regressor_;
  std::string path_;
};

}  // namespace posebench::nets
