// convgru: the paper's ConvGRU video baseline (stacked ConvGRU cells + the pose regressor) run
// natively over dumped ROI feature maps (nets/convgru.h, docs/feature-dump.md).
#include "baselines/net_predictor.h"
#include "baselines/registry.h"

namespace posebench {

PredictorInfo ConvGruPredictorInfo() {
  return {"convgru",
          "ConvGRU video baseline + pose regressor over a feature dump of ROI maps or an "
          "ONNX backbone (--set weights= and features= or backbone=)",
          NetPredictorOptions(nets::HeadKind::kConvGru), [](const PredictorContext& c) {
            return CreateNetPredictor(nets::HeadKind::kConvGru, c);
          }};
}

}  // namespace posebench
