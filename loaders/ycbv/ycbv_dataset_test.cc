// OpenYcbvDataset, ReadFrameList and ReadBoxFile.
#include "loaders/ycbv/ycbv_dataset.h"

#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "loaders/dataset/dataset.h"
#include "loaders/mat/mat_writer.h"
#include "loaders/ycbv/box_file.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;

using testing_support::ExpectInputError;

void WriteText(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

// A two-class, two-frame dataset in the YCB-Video layout.
std::string MakeDataset(const std::string& name, bool classes_in_root) {
  const std::string root =
      (fs::path(posebench::testing_support::TestTempDir()) / "ycbv_dataset_test" / name).string();
  fs::remove_all(root);
  WriteText(root + "/image_sets/keyframe.txt", "0048/000001\n\n0048/000005\n");
  WriteText(root + (classes_in_root ? "/classes.txt" : "/image_sets/classes.txt"),
            "002_master_chef_can\n003_cracker_box\n");
  WriteText(root + "/models/003_cracker_box/points.xyz", "0.01 0.02 0.03\n-0.01 0 0.5\n");
  MatWriter out = MatWriter::Create(root + "/data/0048/000001-meta.mat", MatCompression::kZlib);
  out.WriteDouble("poses", std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0.1, 0.2, 0.9}, {3, 4});
  out.WriteUint8("cls_indexes", std::vector<uint8_t>{2}, {1, 1});
  out.WriteDouble("intrinsic_matrix",
                  std::vector<double>{1066.778, 0, 0, 0, 1067.487, 0, 312.9869, 241.3109, 1},
                  {3, 3});
  out.WriteDouble("factor_depth", std::vector<double>{10000}, {1, 1});
  out.Close();
  return root;
}

TEST(YcbvDataset, OpensAndLoads) {
  for (bool classes_in_root : {true, false}) {
    const std::string root = MakeDataset("ok", classes_in_root);
    const auto dataset = OpenYcbvDataset(root);
    EXPECT_STREQ(dataset->layout(), "ycbv");
    EXPECT_EQ(dataset->classes().size(), 2);
    EXPECT_EQ(dataset->DefaultFrames(), (std::vector<FrameId>{{48, 1}, {48, 5}}));
    EXPECT_EQ(dataset->KeyframeList(), dataset->DefaultFrames());
    EXPECT_TRUE(dataset->HasFrame({48, 1}));
    EXPECT_FALSE(dataset->HasFrame({48, 5}));
    EXPECT_EQ(dataset->AnnotationPath({48, 5}), root + "/data/0048/000005-meta.mat");
    EXPECT_FALSE(dataset->LoadFrameGtIfPresent({48, 5}).has_value());
    const std::optional<FrameGt> present = dataset->LoadFrameGtIfPresent({48, 1});
    ASSERT_TRUE(present.has_value());
    ASSERT_EQ(present->instances.size(), 1u);
    EXPECT_EQ(present->instances[0].cam_from_model.translation,
              dataset->LoadFrameGt({48, 1}).instances[0].cam_from_model.translation);
    const FrameGt gt = dataset->LoadFrameGt({48, 1});
    ASSERT_EQ(gt.instances.size(), 1u);
    EXPECT_EQ(gt.instances[0].class_index, 2);
    EXPECT_DOUBLE_EQ(gt.instances[0].cam_from_model.translation.z(), 0.9);
    EXPECT_DOUBLE_EQ(gt.intrinsics.fx, 1066.778);
    EXPECT_EQ(dataset->ModelPath(2), root + "/models/003_cracker_box/points.xyz");
    EXPECT_EQ(dataset->LoadModelPoints(2).size(), 2u);
    ExpectInputError([&] { dataset->LoadFrameGt({48, 5}); }, {"0048/000005-meta.mat"});
    ExpectInputError([&] { dataset->LoadModelPoints(1); },
                     {"models/002_master_chef_can/points.xyz"});
    ExpectInputError([&] { dataset->ModelPath(3); }, {"class 3", "1..2"});
  }
}

TEST(YcbvDataset, RealKeyframesAndClasses) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real YCB-Video files not found ($POSEBENCH_DATA/ycbv)";
  const std::vector<FrameId> frames = ReadFrameList(*dir + "/image_sets/keyframe.txt");
  ASSERT_EQ(frames.size(), 2949u);
  EXPECT_EQ(frames.front(), (FrameId{48, 1}));
  EXPECT_EQ(frames.back().scene, 59);
  EXPECT_EQ(ObjectClasses::Read(*dir + "/image_sets/classes.txt").names(),
            ObjectClasses::Ycbv().names());
}

TEST(YcbvDatasetErrors, MissingFoldersAreNamed) {
  const std::string root = MakeDataset("missing", true);
  fs::remove_all(root + "/models");
  fs::remove_all(root + "/data");
  ExpectInputError([&] { OpenYcbvDataset(root); },
                   {root, "missing", root + "/data/", root + "/models/"});
  ExpectInputError([&] { OpenYcbvDataset(root + "/nope"); }, {root + "/nope", "does not exist"});
}

TEST(YcbvDatasetErrors, MissingClassesNamesBothPlaces) {
  const std::string root = MakeDataset("no_classes", true);
  fs::remove(root + "/classes.txt");
  ExpectInputError([&] { OpenYcbvDataset(root); },
                   {root + "/classes.txt", root + "/image_sets/classes.txt"});
}

TEST(FrameList, ParsesAndSkipsBlankLines) {
  std::istringstream in("0048/000001\n  0059/001234 \n\n");
  EXPECT_EQ(ReadFrameList(in, "list.txt"), (std::vector<FrameId>{{48, 1}, {59, 1234}}));
}

TEST(FrameListErrors, BadLineIsNamed) {
  std::istringstream in("0048/000001\n0048-000002\n");
  ExpectInputError([&] { ReadFrameList(in, "keyframe.txt"); },
                   {"keyframe.txt: line 2", "SSSS/FFFFFF", "0048-000002"});
  std::istringstream twice("0048/000001\n0048/1\n");
  ExpectInputError([&] { ReadFrameList(twice, "k.txt"); }, {"k.txt: line 2", "0048/000001"});
  ExpectInputError([] { ReadFrameList("/nonexistent/keyframe.txt"); },
                   {"/nonexistent/keyframe.txt"});
}

TEST(BoxFile, RealSamplesParse) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real YCB-Video files not found ($POSEBENCH_DATA/ycbv)";
  const std::vector<NamedBox> boxes = ReadBoxFile(*dir + "/meta_samples/000001-box.txt");
  ASSERT_EQ(boxes.size(), 3u);
  EXPECT_EQ(boxes[1].name, "025_mug");
  EXPECT_DOUBLE_EQ(boxes[1].x1, 334.73);
  EXPECT_DOUBLE_EQ(boxes[1].y2, 297.91);
  EXPECT_EQ(ReadBoxFile(*dir + "/meta_samples/000002-box.txt").size(), 4u);
}

TEST(BoxFileErrors, BadLineIsNamed) {
  std::istringstream in("025_mug 1 2 3 4\n\n025_mug 1 2 x 4\n");
  ExpectInputError([&] { ReadBoxFile(in, "000001-box.txt"); },
                   {"000001-box.txt: line 3", "name x1 y1 x2 y2", "025_mug 1 2 x 4"});
  std::istringstream short_line("025_mug 1 2 3\n");
  ExpectInputError([&] { ReadBoxFile(short_line, "b.txt"); }, {"b.txt: line 1"});
}

}  // namespace
}  // namespace posebench
