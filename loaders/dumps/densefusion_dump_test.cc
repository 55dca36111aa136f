#include <filesystem>

#include <gtest/gtest.h>

#include "core/error.h"
#include "loaders/dataset/dataset.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

std::string TestDir() {
  const auto dir =
      std::filesystem::path(posebench::testing_support::TestTempDir()) / "densefusion_dump_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(DenseFusionDump, RealFilesAllParseAndAlignWithPoseCnnRois) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real YCB-Video files not found ($POSEBENCH_DATA/ycbv)";
  const std::vector<FrameId> keyframes = ReadFrameList(*dir + "/image_sets/keyframe.txt");
  const std::string rois = *dir + "/results_PoseCNN_RSS2018";
  const auto dump = OpenDenseFusionDump(*dir + "/results_SaMfENet", rois, keyframes);
  const auto posecnn = OpenPoseCnnDump(rois, "poses", keyframes);
  size_t total = 0;
  size_t valid = 0;
  for (const FrameId& id : keyframes) {
    ASSERT_TRUE(dump->Has(id)) << dump->PathFor(id);
    // Read() throws when the row counts differ; the classes come from the rois.
    const FrameEstimates e = dump->Read(id);
    const FrameEstimates p = posecnn->Read(id);
    ASSERT_EQ(e.estimates.size(), p.estimates.size()) << dump->PathFor(id);
    for (size_t k = 0; k < e.estimates.size(); ++k) {
      ASSERT_EQ(e.estimates[k].class_index, p.estimates[k].class_index);
      valid += e.estimates[k].pose.ok() ? 1 : 0;
    }
    total += e.estimates.size();
  }
  EXPECT_EQ(total, 15435u);
  EXPECT_GT(valid, 0u);
  EXPECT_EQ(dump->PathFor(keyframes[12]), *dir + "/results_SaMfENet/0012.mat");
}

TEST(DenseFusionDumpErrors, RowCountMismatchNamesBothFiles) {
  const std::string rois_dir = TestDir() + "/rois";
  const std::string dir = TestDir() + "/df";
  std::filesystem::create_directories(rois_dir);
  std::filesystem::create_directories(dir);
  {
    MatWriter out = MatWriter::Create(rois_dir + "/000000.mat", MatCompression::kZlib);
    // Two rois, classes 4 and 9: [0 cls x1 y1 x2 y2 score] column-major.
    out.WriteSingle("rois", std::vector<float>{0, 0, 4, 9, 1, 1, 1, 1, 2, 2, 2, 2, 0.5f, 0.7f},
                    {2, 7});
    out.Close();
  }
  {
    MatWriter out = MatWriter::Create(dir + "/0000.mat");
    out.WriteDouble("poses", std::vector<double>{1, 0, 0, 0, 0, 0, 1}, {1, 7});
    out.Close();
  }
  const std::vector<FrameId> keyframes = {{48, 1}};
  try {
    OpenDenseFusionDump(dir, rois_dir, keyframes)->Read(keyframes[0]);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir + "/0000.mat: variable 'poses'"), std::string::npos) << message;
    EXPECT_NE(message.find(rois_dir + "/000000.mat"), std::string::npos) << message;
    EXPECT_NE(message.find("expected 2x7"), std::string::npos) << message;
  }
  {
    MatWriter out = MatWriter::Create(dir + "/0000.mat");
    out.WriteDouble("poses", std::vector<double>{1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1}, {2, 7});
    out.Close();
  }
  const FrameEstimates e = OpenDenseFusionDump(dir, rois_dir, keyframes)->Read(keyframes[0]);
  ASSERT_EQ(e.estimates.size(), 2u);
  EXPECT_EQ(e.estimates[1].class_index, 9);
  EXPECT_FLOAT_EQ(static_cast<float>(e.estimates[1].score), 0.7f);
  EXPECT_EQ(e.estimates[1].origin, dir + "/0000.mat row 2");
}

}  // namespace
}  // namespace posebench
