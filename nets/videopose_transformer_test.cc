// Loading rules of the transformer weights: a `module.` prefix is stripped, the Hugging Face
// buffers attn.bias / attn.masked_bias are ignored whatever their dtype or absence, n_head from
// the metadata or the option, and bad tensors are errors naming the key and the file.
#include "nets/videopose_transformer.h"

#include <gtest/gtest.h>

#include "synth/heads/synthetic_weights.h"
#include "tests/support/input_error_testing.h"

namespace posebench::nets {
namespace {

using testing_support::ExpectInputError;

synth::TransformerSizes Small() {
  synth::TransformerSizes s;
  s.d_in = 12;
  s.d_model = 16;
  s.layers = 2;
  s.heads = 2;
  s.positions = 8;
  s.regressor_hidden = 8;
  return s;
}

std::vector<float> LastHidden(const VideoPoseTransformer& m, int64_t length) {
  std::vector<float> x(static_cast<size_t>(length * m.d_in()));
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(i % 7) * 0.1f - 0.3f;
  std::vector<float> e(static_cast<size_t>(length * m.d_model()));
  m.Encode(x.data(), length, e.data(), 1);
  std::vector<float> last(static_cast<size_t>(m.d_model()));
  m.Decode(e.data(), 1, length, 1, last.data(), nullptr, nullptr);
  return last;
}

// Rewrites `file` with every key passed through `rename` (empty: dropped) plus `extra`.
SafetensorsFile Rewrite(const SafetensorsFile& file,
                        const std::function<std::string(const std::string&)>& rename,
                        const std::function<void(SafetensorsWriter&)>& extra,
                        bool keep_metadata = true) {
  SafetensorsWriter w;
  if (keep_metadata) {
    for (const auto& [k, v] : file.metadata()) w.SetMetadata(k, v);
  }
  for (const std::string& key : file.keys()) {
    const std::string name = rename(key);
    if (name.empty()) continue;
    const Tensor t = file.Float32(key, std::vector<int64_t>(file.Get(key).shape.size(), -1));
    w.AddF32(name, t.shape, t.data);
  }
  extra(w);
  return SafetensorsFile::Parse(w.Serialize(), "rewritten.safetensors");
}

TEST(VideoPoseTransformerLoad, ModulePrefixAndBuffersDoNotMatter) {
  const auto file =
      SafetensorsFile::Parse(synth::RandomTransformerWeights(Small(), 3).Serialize(), "w");
  const auto plain = VideoPoseTransformer::Load(file, {});
  EXPECT_EQ(plain.n_layer(), 2);
  EXPECT_EQ(plain.n_head(), 2);
  EXPECT_EQ(plain.positions(), 8);
  const auto prefixed = VideoPoseTransformer::Load(
      Rewrite(
          file, [](const std::string& k) { return "module." + k; },
          [](SafetensorsWriter& w) {
            // buffers in a dtype the heads never read
            w.AddF64("module.gru.gru.h.0.attn.masked_bias", {}, {-1e4});
            w.AddI64("module.gru.gru.h.1.attn.bias", {1, 1, 2, 2}, {1, 0, 1, 1});
          }),
      {});
  EXPECT_EQ(LastHidden(plain, 5), LastHidden(prefixed, 5));
}

TEST(VideoPoseTransformerLoad, HeadsFromMetadataOrOption) {
  const auto file =
      SafetensorsFile::Parse(synth::RandomTransformerWeights(Small(), 3).Serialize(), "w");
  const auto no_meta = Rewrite(
      file, [](const std::string& k) { return k; }, [](SafetensorsWriter&) {}, false);
  ExpectInputError([&] { VideoPoseTransformer::Load(no_meta, {}); },
                   {"rewritten.safetensors", "n_head"});
  EXPECT_EQ(VideoPoseTransformer::Load(no_meta, {2}).n_head(), 2);
  ExpectInputError([&] { VideoPoseTransformer::Load(no_meta, {3}); }, {"n_head", "16"});
  // A different head count changes the result (the option is used).
  EXPECT_NE(LastHidden(VideoPoseTransformer::Load(no_meta, {2}), 4),
            LastHidden(VideoPoseTransformer::Load(no_meta, {4}), 4));
}

TEST(VideoPoseTransformerLoad, BadTensorsAndLengthsAreErrors) {
  const auto file =
      SafetensorsFile::Parse(synth::RandomTransformerWeights(Small(), 3).Serialize(), "w");
  const auto missing = Rewrite(
      file, [](const std::string& k) { return k == "gru.gru.h.1.mlp.c_proj.bias" ? "" : k; },
      [](SafetensorsWriter&) {});
  ExpectInputError([&] { VideoPoseTransformer::Load(missing, {}); },
                   {"rewritten.safetensors", "gru.gru.h.1.mlp.c_proj.bias", "missing"});
  const auto wrong = Rewrite(
      file, [](const std::string& k) { return k == "gru.gru.h.0.attn.c_proj.weight" ? "" : k; },
      [](SafetensorsWriter& w) {
        w.AddF32("gru.gru.h.0.attn.c_proj.weight", {16, 15}, std::vector<float>(240, 0.0f));
      });
  ExpectInputError([&] { VideoPoseTransformer::Load(wrong, {}); },
                   {"gru.gru.h.0.attn.c_proj.weight", "[16, 16]", "[16, 15]"});
  const auto model = VideoPoseTransformer::Load(file, {});
  std::vector<float> e(9 * 16), last(16);
  ExpectInputError([&] { model.Decode(e.data(), 1, 9, 1, last.data(), nullptr, nullptr); },
                   {"L = 9", "8"});
}

}  // namespace
}  // namespace posebench::nets
