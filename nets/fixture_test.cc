// Every fixture set under $POSEBENCH_FIXTURES (default ../shared/fixtures) whose weights carry
// metadata model = videopose_transformer or convgru: every case, on every SIMD path this CPU
// has (only the active one when POSEBENCH_SIMD is set), on 1 and 2 threads (same bits).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "nets/convgru.h"
#include "nets/kernels.h"
#include "nets/videopose_transformer.h"
#include "tests/support/test_data.h"

namespace posebench::nets {
namespace {

namespace fs = std::filesystem;

constexpr double kPoseTol = 2e-6;    // q_raw, t (fixture READMEs)
constexpr double kPixelTol = 1e-4;   // t_est
constexpr double kHiddenTol = 1e-5;  // hidden states, future

struct FixtureSet {
  std::string dir;
  std::string model;
};

std::vector<FixtureSet> FindSets() {
  std::vector<FixtureSet> sets;
  const fs::path root = testing_support::SharedFixturesDir();
  if (!fs::is_directory(root)) return sets;
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(root)) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    if (!fs::exists(dir / "weights.safetensors") || !fs::exists(dir / "cases.safetensors")) {
      continue;
    }
    const auto weights = SafetensorsFile::Read((dir / "weights.safetensors").string());
    if (auto model = weights.Metadata("model")) sets.push_back({dir.string(), *model});
  }
  return sets;
}

std::vector<SimdPath> PathsToTest() {
  if (std::getenv("POSEBENCH_SIMD") != nullptr) return {ActiveSimdPath()};
  std::vector<SimdPath> paths = {SimdPath::kPortable};
  if (SimdPathSupported(SimdPath::kAvx2Fma)) paths.push_back(SimdPath::kAvx2Fma);
  return paths;
}

// max |got - want| over n values.
double MaxDiff(const float* got, const double* want, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; ++i) m = std::max(m, std::abs(static_cast<double>(got[i]) - want[i]));
  return m;
}

std::vector<int64_t> ParseLengths(const SafetensorsFile& cases) {
  return cases.Int64("window_lengths", {-1});
}

struct Outputs {
  std::vector<float> q, t_est, t;
};

Outputs Poses(const PoseRegressor& reg, const std::vector<float>& y, int64_t rows,
              const Tensor& boxes, const std::vector<float>& k, int threads) {
  std::vector<PoseOutput> out(static_cast<size_t>(rows));
  reg.Run(y.data(), rows, threads, out.data());
  const PinholeIntrinsics intr{k[0], k[1], k[2], k[3]};
  Outputs o;
  for (int64_t i = 0; i < rows; ++i) {
    const auto& p = out[static_cast<size_t>(i)];
    o.q.insert(o.q.end(), p.q_raw_wxyz.begin(), p.q_raw_wxyz.end());
    o.t_est.insert(o.t_est.end(), p.t_est.begin(), p.t_est.end());
    const std::array<float, 4> box = {boxes.data[i * 4], boxes.data[i * 4 + 1],
                                      boxes.data[i * 4 + 2], boxes.data[i * 4 + 3]};
    for (double v : DecodeTranslation(p.t_est, box, intr)) o.t.push_back(static_cast<float>(v));
  }
  return o;
}

// Values [track, window, rest] of an expected F64 tensor at (track k, window wi).
const double* At(const std::vector<double>& v, int64_t k, int64_t wi, int64_t windows,
                 int64_t rest) {
  return v.data() + (k * windows + wi) * rest;
}

void CheckTransformer(const std::string& dir, int threads) {
  const auto weights = SafetensorsFile::Read(dir + "/weights.safetensors");
  const auto cases = SafetensorsFile::Read(dir + "/cases.safetensors");
  const auto model = VideoPoseTransformer::Load(weights, {});
  const int64_t d = model.d_model();
  const Tensor features = cases.Float32("features", {-1, -1, model.d_in()});
  const int64_t tracks = features.shape[0], frames = features.shape[1];
  const Tensor boxes = cases.Float32("boxes", {tracks, 4});
  const std::vector<float> k = cases.Float32("intrinsics", {4}).data;
  const std::vector<int64_t> lengths = ParseLengths(cases);
  const auto nw = static_cast<int64_t>(lengths.size());
  const auto q_want = cases.Float64("q_raw", {tracks, nw, 4});
  const auto t_want = cases.Float64("t", {tracks, nw, 3});
  const auto te_want = cases.Float64("t_est", {tracks, nw, 3});
  const auto last_want = cases.Float64("last_hidden", {tracks, nw, d});
  const auto future_want = cases.Float64("future_last", {tracks, nw, d});
  for (int64_t wi = 0; wi < nw; ++wi) {
    const int64_t len = lengths[static_cast<size_t>(wi)];
    // Encode every frame once, then gather each track's window (its last `len` frames).
    std::vector<float> enc(static_cast<size_t>(tracks * frames * d));
    model.Encode(features.data.data(), tracks * frames, enc.data(), threads);
    std::vector<float> windows(static_cast<size_t>(tracks * len * d));
    for (int64_t tr = 0; tr < tracks; ++tr) {
      std::copy_n(enc.begin() + (tr * frames + frames - len) * d, len * d,
                  windows.begin() + tr * len * d);
    }
    std::vector<float> last(static_cast<size_t>(tracks * d));
    model.Decode(windows.data(), tracks, len, threads, last.data(), nullptr, nullptr);
    std::vector<float> future(static_cast<size_t>(tracks * d));
    model.Future(last.data(), tracks, future.data(), threads);
    const Outputs o = Poses(model.regressor(), last, tracks, boxes, k, threads);
    for (int64_t tr = 0; tr < tracks; ++tr) {
      SCOPED_TRACE(dir + " track " + std::to_string(tr) + " L " + std::to_string(len));
      EXPECT_LT(MaxDiff(&last[tr * d], At(last_want, tr, wi, nw, d), d), kHiddenTol);
      EXPECT_LT(MaxDiff(&future[tr * d], At(future_want, tr, wi, nw, d), d), kHiddenTol);
      EXPECT_LT(MaxDiff(&o.q[tr * 4], At(q_want, tr, wi, nw, 4), 4), kPoseTol);
      EXPECT_LT(MaxDiff(&o.t_est[tr * 3], At(te_want, tr, wi, nw, 3), 3), kPixelTol);
      EXPECT_LT(MaxDiff(&o.t[tr * 3], At(t_want, tr, wi, nw, 3), 3), kPoseTol);
    }
  }
  // Every position of the causal window, and the debug residual streams.
  const int64_t len = std::stoll(cases.Metadata("causal_window_length").value());
  std::vector<float> x(static_cast<size_t>(tracks * len * model.d_in()));
  for (int64_t tr = 0; tr < tracks; ++tr) {
    std::copy_n(features.data.begin() + (tr * frames + frames - len) * model.d_in(),
                len * model.d_in(), x.begin() + tr * len * model.d_in());
  }
  std::vector<float> enc(static_cast<size_t>(tracks * len * d));
  model.Encode(x.data(), tracks * len, enc.data(), threads);
  std::vector<float> last(static_cast<size_t>(tracks * d));
  std::vector<float> all(static_cast<size_t>(tracks * len * d));
  VideoPoseTransformer::Trace trace;
  model.Decode(enc.data(), tracks, len, threads, last.data(), all.data(), &trace);
  std::vector<float> future(all.size());
  model.Future(all.data(), tracks * len, future.data(), threads);
  const auto n = static_cast<size_t>(tracks * len * d);
  EXPECT_LT(
      MaxDiff(all.data(), cases.Float64("causal_last_hidden_state", {tracks, len, d}).data(), n),
      kHiddenTol);
  EXPECT_LT(MaxDiff(future.data(), cases.Float64("causal_future", {tracks, len, d}).data(), n),
            kHiddenTol);
  EXPECT_LT(
      MaxDiff(trace.embed.data(), cases.Float64("debug_causal_embed", {tracks, len, d}).data(), n),
      kHiddenTol);
  const auto blocks = cases.Float64("debug_causal_block_out", {tracks, model.n_layer(), len, d});
  for (int64_t tr = 0; tr < tracks; ++tr) {
    for (int64_t l = 0; l < model.n_layer(); ++l) {
      EXPECT_LT(MaxDiff(&trace.block_out[static_cast<size_t>(l)][tr * len * d],
                        &blocks[(tr * model.n_layer() + l) * len * d], len * d),
                kHiddenTol)
          << dir << " track " << tr << " block " << l;
    }
  }
}

void CheckConvGru(const std::string& dir, int threads) {
  const auto weights = SafetensorsFile::Read(dir + "/weights.safetensors");
  const auto cases = SafetensorsFile::Read(dir + "/cases.safetensors");
  const auto model = ConvGru::Load(weights);
  const int64_t s = model.roi_size(), c_in = model.c_in(), s2 = s * s;
  const Tensor features = cases.Float32("features", {-1, -1, c_in, s, s});
  const int64_t tracks = features.shape[0], frames = features.shape[1];
  const Tensor boxes = cases.Float32("boxes", {tracks, 4});
  const std::vector<float> k = cases.Float32("intrinsics", {4}).data;
  const std::vector<int64_t> lengths = ParseLengths(cases);
  const auto nw = static_cast<int64_t>(lengths.size());
  const auto q_want = cases.Float64("q_raw", {tracks, nw, 4});
  const auto t_want = cases.Float64("t", {tracks, nw, 3});
  const auto te_want = cases.Float64("t_est", {tracks, nw, 3});
  const int64_t frame_size = c_in * s2;
  const int64_t debug_len = std::stoll(cases.Metadata("debug_window_length").value());
  for (int64_t wi = 0; wi < nw; ++wi) {
    const int64_t len = lengths[static_cast<size_t>(wi)];
    std::vector<float> x(static_cast<size_t>(tracks * len * frame_size));
    for (int64_t tr = 0; tr < tracks; ++tr) {
      std::copy_n(features.data.begin() + (tr * frames + frames - len) * frame_size,
                  len * frame_size, x.begin() + tr * len * frame_size);
    }
    std::vector<float> top(static_cast<size_t>(tracks * model.top_features()));
    ConvGru::Trace trace;
    model.Run(x.data(), tracks, len, threads, top.data(), &trace);
    const Outputs o = Poses(model.regressor(), top, tracks, boxes, k, threads);
    for (int64_t l = 0; l < model.n_layers(); ++l) {
      const int64_t c = model.hidden(l);
      const auto want =
          cases.Float64("final_hidden_layer" + std::to_string(l), {tracks, nw, c, s, s});
      for (int64_t tr = 0; tr < tracks; ++tr) {
        const float* got = &trace.steps[static_cast<size_t>(l)][(tr * len + len - 1) * c * s2];
        EXPECT_LT(MaxDiff(got, At(want, tr, wi, nw, c * s2), c * s2), kHiddenTol)
            << dir << " layer " << l << " track " << tr << " L " << len;
      }
      if (len != debug_len) continue;
      const auto steps =
          cases.Float64("debug_hidden_steps_layer" + std::to_string(l), {tracks, len, c, s, s});
      EXPECT_LT(MaxDiff(trace.steps[static_cast<size_t>(l)].data(), steps.data(), steps.size()),
                kHiddenTol)
          << dir << " layer " << l << " steps";
    }
    for (int64_t tr = 0; tr < tracks; ++tr) {
      SCOPED_TRACE(dir + " track " + std::to_string(tr) + " L " + std::to_string(len));
      EXPECT_LT(MaxDiff(&o.q[tr * 4], At(q_want, tr, wi, nw, 4), 4), kPoseTol);
      EXPECT_LT(MaxDiff(&o.t_est[tr * 3], At(te_want, tr, wi, nw, 3), 3), kPixelTol);
      EXPECT_LT(MaxDiff(&o.t[tr * 3], At(t_want, tr, wi, nw, 3), 3), kPoseTol);
    }
  }
}

TEST(NetsFixture, EverySetOnEveryPath) {
  const std::vector<FixtureSet> sets = FindSets();
  if (sets.empty())
    GTEST_SKIP() << "no fixture sets under " << testing_support::SharedFixturesDir();
  const SimdPath before = ActiveSimdPath();
  int checked = 0;
  for (SimdPath path : PathsToTest()) {
    ASSERT_TRUE(SetSimdPath(path));
    for (const FixtureSet& set : sets) {
      for (int threads : {1, 2}) {
        SCOPED_TRACE(set.dir + " path " + SimdPathName(path) + " threads " +
                     std::to_string(threads));
        if (set.model == "videopose_transformer") {
          CheckTransformer(set.dir, threads);
        } else if (set.model == "convgru") {
          CheckConvGru(set.dir, threads);
        } else {
          continue;  // another network's fixtures
        }
        ++checked;
      }
    }
  }
  SetSimdPath(before);
  EXPECT_GT(checked, 0) << "no set with model videopose_transformer or convgru";
}

// The comparison can fail: with the wrong number of heads the hidden states move far beyond the
// tolerance (guards against a check that compares nothing).
TEST(NetsFixture, WrongHeadCountIsDetected) {
  for (const FixtureSet& set : FindSets()) {
    if (set.model != "videopose_transformer") continue;
    const auto weights = SafetensorsFile::Read(set.dir + "/weights.safetensors");
    const auto cases = SafetensorsFile::Read(set.dir + "/cases.safetensors");
    const auto right = VideoPoseTransformer::Load(weights, {});
    const auto wrong = VideoPoseTransformer::Load(weights, {static_cast<int>(right.n_head() / 2)});
    const int64_t d = right.d_model(), len = 10;
    const Tensor features = cases.Float32("features", {-1, -1, right.d_in()});
    const int64_t frames = features.shape[1];
    std::vector<float> enc(static_cast<size_t>(len * d)), a(static_cast<size_t>(d)), b(a);
    right.Encode(features.data.data() + (frames - len) * right.d_in(), len, enc.data(), 1);
    right.Decode(enc.data(), 1, len, 1, a.data(), nullptr, nullptr);
    wrong.Decode(enc.data(), 1, len, 1, b.data(), nullptr, nullptr);
    double diff = 0.0;
    for (int64_t i = 0; i < d; ++i) diff = std::max(diff, std::abs(double{a[i]} - b[i]));
    EXPECT_GT(diff, 100 * kHiddenTol) << set.dir;
    return;
  }
  GTEST_SKIP() << "no transformer fixture under " << testing_support::SharedFixturesDir();
}

}  // namespace
}  // namespace posebench::nets
