#include "synth/heads/synthetic_weights.h"

#include <cmath>
#include <random>
#include <string>

#include "core/error.h"

namespace posebench::synth {
namespace {

class Filler {
 public:
  explicit Filler(uint64_t seed) : rng_(seed) {}
  std::vector<float> Normal(int64_t n, float stddev, float mean = 0.0f) {
    std::normal_distribution<float> dist(mean, stddev);
    std::vector<float> v(static_cast<size_t>(n));
    for (float& x : v) x = dist(rng_);
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

void AddRegressor(nets::SafetensorsWriter& w, Filler& f, int64_t in, int64_t hidden) {
  w.AddF32("regressor.fcn1.weight", {hidden, in}, f.Normal(hidden * in, 0.02f));
  w.AddF32("regressor.fcn1.bias", {hidden}, f.Normal(hidden, 0.02f));
  w.AddF32("regressor.fcn_r.weight", {3, hidden}, f.Normal(3 * hidden, 0.02f));
  w.AddF32("regressor.fcn_r.bias", {3}, f.Normal(3, 0.02f));
  w.AddF32("regressor.fcn_xy.weight", {2, hidden}, f.Normal(2 * hidden, 0.02f));
  w.AddF32("regressor.fcn_xy.bias", {2}, f.Normal(2, 0.02f));
  w.AddF32("regressor.fcn_z.weight", {1, hidden}, f.Normal(hidden, 0.02f));
  w.AddF32("regressor.fcn_z.bias", {1}, {0.8f});
}

}  // namespace

nets::SafetensorsWriter RandomTransformerWeights(const TransformerSizes& s, uint64_t seed) {
  Filler f(seed);
  nets::SafetensorsWriter w;
  const int64_t d = s.d_model;
  w.SetMetadata("model", "videopose_transformer");
  w.SetMetadata("n_head", std::to_string(s.heads));
  w.SetMetadata("n_layer", std::to_string(s.layers));
  w.SetMetadata("d_model", std::to_string(d));
  w.SetMetadata("d_in", std::to_string(s.d_in));
  w.SetMetadata("format_version", "1");
  w.AddF32("gru.encoder.weight", {d, s.d_in}, f.Normal(d * s.d_in, 0.02f));
  w.AddF32("gru.encoder.bias", {d}, f.Normal(d, 0.02f));
  w.AddF32("gru.gru.wpe.weight", {s.positions, d}, f.Normal(s.positions * d, 0.02f));
  for (int64_t i = 0; i < s.layers; ++i) {
    const std::string p = "gru.gru.h." + std::to_string(i) + ".";
    w.AddF32(p + "ln_1.weight", {d}, f.Normal(d, 0.1f, 1.0f));
    w.AddF32(p + "ln_1.bias", {d}, f.Normal(d, 0.1f));
    w.AddF32(p + "attn.c_attn.weight", {d, 3 * d}, f.Normal(3 * d * d, 0.02f));
    w.AddF32(p + "attn.c_attn.bias", {3 * d}, f.Normal(3 * d, 0.02f));
    w.AddF32(p + "attn.c_proj.weight", {d, d}, f.Normal(d * d, 0.02f));
    w.AddF32(p + "attn.c_proj.bias", {d}, f.Normal(d, 0.02f));
    w.AddF32(p + "ln_2.weight", {d}, f.Normal(d, 0.1f, 1.0f));
    w.AddF32(p + "ln_2.bias", {d}, f.Normal(d, 0.1f));
    w.AddF32(p + "mlp.c_fc.weight", {d, 4 * d}, f.Normal(4 * d * d, 0.02f));
    w.AddF32(p + "mlp.c_fc.bias", {4 * d}, f.Normal(4 * d, 0.02f));
    w.AddF32(p + "mlp.c_proj.weight", {4 * d, d}, f.Normal(4 * d * d, 0.02f));
    w.AddF32(p + "mlp.c_proj.bias", {d}, f.Normal(d, 0.02f));
  }
  w.AddF32("gru.gru.ln_f.weight", {d}, f.Normal(d, 0.1f, 1.0f));
  w.AddF32("gru.gru.ln_f.bias", {d}, f.Normal(d, 0.1f));
  w.AddF32("future_predictor.0.weight", {d, d}, f.Normal(d * d, 0.02f));
  w.AddF32("future_predictor.0.bias", {d}, f.Normal(d, 0.02f));
  w.AddF32("future_predictor.2.weight", {d, d}, f.Normal(d * d, 0.02f));
  w.AddF32("future_predictor.2.bias", {d}, f.Normal(d, 0.02f));
  AddRegressor(w, f, d, s.regressor_hidden);
  return w;
}

nets::SafetensorsWriter RandomConvGruWeights(const ConvGruSizes& s, uint64_t seed) {
  Filler f(seed);
  nets::SafetensorsWriter w;
  w.SetMetadata("model", "convgru");
  w.SetMetadata("n_layers", std::to_string(s.hidden.size()));
  w.SetMetadata("c_in", std::to_string(s.c_in));
  w.SetMetadata("roi_size", std::to_string(s.roi));
  w.SetMetadata("format_version", "1");
  int64_t in = s.c_in;
  const int64_t k = s.kernel;
  for (size_t l = 0; l < s.hidden.size(); ++l) {
    const int64_t c = s.hidden[l];
    const std::string p = "gru.cells." + std::to_string(l) + ".";
    for (const char* gate : {"update", "reset", "out"}) {
      // kaiming normal, as the official _init_params
      w.AddF32(p + gate + "_i.weight", {c, in, k, k},
               f.Normal(c * in * k * k, std::sqrt(2.0f / static_cast<float>(in * k * k))));
      w.AddF32(p + gate + "_i.bias", {c}, f.Normal(c, 0.1f));
      w.AddF32(p + gate + "_h.weight", {c, c, k, k},
               f.Normal(c * c * k * k, std::sqrt(2.0f / static_cast<float>(c * k * k))));
      w.AddF32(p + gate + "_h.bias", {c}, f.Normal(c, 0.1f));
    }
    in = c;
  }
  AddRegressor(w, f, in * s.roi * s.roi, s.regressor_hidden);
  return w;
}

std::vector<float> EncodePoseFeature(const std::array<double, 4>& q_wxyz,
                                     const std::array<double, 3>& t_m, int64_t d) {
  POSEBENCH_CHECK(d >= 14);
  std::array<double, 4> q = q_wxyz;
  if (q[0] < 0) {
    for (double& v : q) v = -v;
  }
  const double n = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double a = 1.0 / (q[0] + n);  // |q| = 1 and q[0] >= 0: a > 0
  const std::array<double, 6> v = {a * q[1], a * q[2], a * q[3], 0.0, 0.0, t_m[2]};
  std::vector<float> x(static_cast<size_t>(d), 0.0f);
  double sum2 = 0.0;
  for (size_t i = 0; i < 6; ++i) {
    x[i] = static_cast<float>(v[i]);
    x[6 + i] = -x[i];
    sum2 += 2.0 * static_cast<double>(x[i]) * x[i];
  }
  // Mean 0 by construction; the pair (s, -s) brings the mean square to 1.
  const double rest = static_cast<double>(d) - sum2;
  POSEBENCH_CHECK_MSG(rest > 0.0, "pose feature too large for d");
  x[12] = static_cast<float>(std::sqrt(rest / 2.0));
  x[13] = -x[12];
  return x;
}

nets::SafetensorsWriter PoseEncodingTransformerWeights(int64_t d, int64_t layers, int64_t heads,
                                                       int64_t positions) {
  nets::SafetensorsWriter w;
  w.SetMetadata("model", "videopose_transformer");
  w.SetMetadata("n_head", std::to_string(heads));
  w.SetMetadata("note",
                "pose-encoding weights (synth/heads/synthetic_weights.h), not a trained model");
  std::vector<float> eye(static_cast<size_t>(d * d), 0.0f);
  for (int64_t i = 0; i < d; ++i) eye[i * d + i] = 1.0f;
  const std::vector<float> zeros_d(static_cast<size_t>(d), 0.0f);
  const std::vector<float> ones_d(static_cast<size_t>(d), 1.0f);
  w.AddF32("gru.encoder.weight", {d, d}, eye);
  w.AddF32("gru.encoder.bias", {d}, zeros_d);
  w.AddF32("gru.gru.wpe.weight", {positions, d}, std::vector<float>(positions * d, 0.0f));
  for (int64_t i = 0; i < layers; ++i) {
    const std::string p = "gru.gru.h." + std::to_string(i) + ".";
    w.AddF32(p + "ln_1.weight", {d}, ones_d);
    w.AddF32(p + "ln_1.bias", {d}, zeros_d);
    w.AddF32(p + "attn.c_attn.weight", {d, 3 * d}, std::vector<float>(3 * d * d, 0.0f));
    w.AddF32(p + "attn.c_attn.bias", {3 * d}, std::vector<float>(3 * d, 0.0f));
    w.AddF32(p + "attn.c_proj.weight", {d, d}, std::vector<float>(d * d, 0.0f));
    w.AddF32(p + "attn.c_proj.bias", {d}, zeros_d);
    w.AddF32(p + "ln_2.weight", {d}, ones_d);
    w.AddF32(p + "ln_2.bias", {d}, zeros_d);
    w.AddF32(p + "mlp.c_fc.weight", {d, 4 * d}, std::vector<float>(4 * d * d, 0.0f));
    w.AddF32(p + "mlp.c_fc.bias", {4 * d}, std::vector<float>(4 * d, 0.0f));
    w.AddF32(p + "mlp.c_proj.weight", {4 * d, d}, std::vector<float>(4 * d * d, 0.0f));
    w.AddF32(p + "mlp.c_proj.bias", {d}, zeros_d);
  }
  // LayerNorm divides by sqrt(1 + eps): gamma undoes it.
  w.AddF32("gru.gru.ln_f.weight", {d},
           std::vector<float>(static_cast<size_t>(d), static_cast<float>(std::sqrt(1.0 + 1e-5))));
  w.AddF32("gru.gru.ln_f.bias", {d}, zeros_d);
  // fcn1: u = relu(y[0:12]) (the ± pairs); heads: value_i = u_i - u_{6+i}.
  const int64_t hidden = 12;
  std::vector<float> w1(static_cast<size_t>(hidden * d), 0.0f);
  for (int64_t i = 0; i < hidden; ++i) w1[i * d + i] = 1.0f;
  w.AddF32("regressor.fcn1.weight", {hidden, d}, w1);
  w.AddF32("regressor.fcn1.bias", {hidden}, std::vector<float>(hidden, 0.0f));
  auto head = [&](const std::string& name, int64_t first, int64_t outputs) {
    std::vector<float> wh(static_cast<size_t>(outputs * hidden), 0.0f);
    for (int64_t o = 0; o < outputs; ++o) {
      wh[o * hidden + first + o] = 1.0f;
      wh[o * hidden + 6 + first + o] = -1.0f;
    }
    w.AddF32("regressor." + name + ".weight", {outputs, hidden}, wh);
    w.AddF32("regressor." + name + ".bias", {outputs}, std::vector<float>(outputs, 0.0f));
  };
  head("fcn_r", 0, 3);
  head("fcn_xy", 3, 2);
  head("fcn_z", 5, 1);
  return w;
}

}  // namespace posebench::synth
