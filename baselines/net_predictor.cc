#include "baselines/net_predictor.h"

#include <fmt/format.h>

#include "core/error.h"
#include "nets/feature_dump.h"

namespace posebench {
namespace {

class NetPredictor : public Predictor {
 public:
  NetPredictor(std::unique_ptr<nets::TemporalHead> head, std::string folder,
               nets::WindowRules rules, nets::TranslationMode translation)
      : head_(std::move(head)),
        folder_(std::move(folder)),
        rules_(rules),
        translation_(translation) {}

  void BeginSequence(const SequenceInfo& sequence) override {
    dump_ = nets::ReadFeatureDump(FeatureDumpPath(folder_, sequence.scene));
    nets::CheckDumpFitsHead(dump_, *head_);
    head_->BeginSequence();
  }

  PredictorOutput Predict(const FrameInput& frame) override {
    const int64_t key = dump_.IndexOf(frame.id().frame);
    if (key < 0) {
      throw InputError(
          dump_.path, "tensor 'frame_ids'",
          fmt::format("frame {} (the run shows it; a dump holds every frame)", frame.id().frame));
    }
    const Intrinsics& k = frame.intrinsics();
    const nets::KeyframeResult result = nets::EstimateKeyframe(
        *head_, dump_, key, rules_, translation_, nets::PinholeIntrinsics{k.fx, k.fy, k.cx, k.cy});
    PredictorOutput out;
    for (const nets::HeadEstimate& e : result.estimates) {
      Estimate estimate;
      estimate.class_index = static_cast<int>(e.class_id);
      estimate.pose = Rigid3FromQuaternion(e.q_wxyz, Eigen::Vector3d(e.t_m[0], e.t_m[1], e.t_m[2]));
      estimate.score = 1.0;
      estimate.origin =
          fmt::format("{} frame {} class {}", dump_.path, frame.id().frame, e.class_id);
      out.estimates.push_back(std::move(estimate));
    }
    return out;
  }

  void EndSequence() override {
    head_->BeginSequence();
    dump_ = {};
  }

  // The per-frame encodings kept for later windows (bounded by L·step frames).
  int64_t StateSize() const override { return head_->CachedFrames(); }

 private:
  std::unique_ptr<nets::TemporalHead> head_;
  std::string folder_;
  nets::WindowRules rules_;
  nets::TranslationMode translation_;
  nets::FeatureDump dump_;
};

}  // namespace

std::string FeatureDumpPath(const std::string& folder, int scene) {
  return fmt::format("{}/{:04d}.safetensors", folder, scene);
}

std::vector<OptionSpec> NetPredictorOptions(nets::HeadKind kind) {
  std::vector<OptionSpec> options = {
      {"weights", OptionType::kPath, "", "the head's weights (.safetensors)", true, {}},
      {"features", OptionType::kPath, "", "folder of feature dumps, SSSS.safetensors", true, {}},
      {"translation",
       OptionType::kChoice,
       "learn_refine",
       "learn_refine: (dx, dy, z) decoded with the box (get_updated_pos); absolute: (Tx, Ty, Tz)",
       false,
       {"learn_refine", "absolute"}},
      {"window_frames",
       OptionType::kChoice,
       "all",
       "all: an object needs a usable box in every window frame (official); present: use the "
       "frames where it has one",
       false,
       {"all", "present"}},
      {"image_width",
       OptionType::kInt,
       "640",
       "image width for the usable-box rule, px",
       false,
       {}},
      {"image_height",
       OptionType::kInt,
       "480",
       "image height for the usable-box rule, px",
       false,
       {}},
      {"threads",
       OptionType::kInt,
       "0",
       "threads of the matrix products (0: OpenMP default)",
       false,
       {}}};
  if (kind == nets::HeadKind::kTransformer) {
    options.push_back({"n_head",
                       OptionType::kInt,
                       "0",
                       "attention heads (0: the weights' metadata n_head)",
                       false,
                       {}});
  }
  return options;
}

std::unique_ptr<Predictor> CreateNetPredictor(nets::HeadKind kind, const PredictorContext& c) {
  nets::HeadOptions head_options;
  head_options.threads = c.options.GetInt("threads");
  if (kind == nets::HeadKind::kTransformer) head_options.n_head = c.options.GetInt("n_head");
  std::unique_ptr<nets::TemporalHead> head =
      nets::LoadHead(c.options.GetString("weights"), head_options, &kind);
  nets::WindowRules rules;
  rules.length = c.run.window;
  rules.step = c.run.step;
  rules.present_frames_only = c.options.GetString("window_frames") == "present";
  rules.image_width = c.options.GetInt("image_width");
  rules.image_height = c.options.GetInt("image_height");
  if (head->MaxLength() >= 0 && rules.length > head->MaxLength()) {
    throw InputError(c.options.GetString("weights"), "tensor 'gru.gru.wpe.weight'",
                     fmt::format("at least L = {} position rows (--window), the table has {}",
                                 rules.length, head->MaxLength()));
  }
  const nets::TranslationMode translation = c.options.GetString("translation") == "absolute"
                                                ? nets::TranslationMode::kAbsolute
                                                : nets::TranslationMode::kLearnRefine;
  return std::make_unique<NetPredictor>(std::move(head), c.options.GetString("features"), rules,
                                        translation);
}

}  // namespace posebench
