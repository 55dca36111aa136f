// videopose_transformer: the VideoPose temporal transformer head and pose regressor run natively
// over dumped backbone features (nets/videopose_transformer.h, docs/feature-dump.md).
#include "baselines/net_predictor.h"
#include "baselines/registry.h"

namespace posebench {

PredictorInfo VideoPoseTransformerPredictorInfo() {
  return {"videopose_transformer",
          "VideoPose GPT-2 temporal head + pose regressor over a feature dump or an ONNX "
          "backbone (--set weights= and features= or backbone=)",
          NetPredictorOptions(nets::HeadKind::kTransformer), [](const PredictorContext& c) {
            return CreateNetPredictor(nets::HeadKind::kTransformer, c);
          }};
}

}  // namespace posebench
