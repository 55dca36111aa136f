#include "loaders/images/bop_images.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

using testing_support::ExpectInputError;

TEST(BopImages, ReadsDepthInMillimetresAsBopToolkit) {
  const std::string root =
      (std::filesystem::path(testing_support::TestTempDir()) / "bop_images").string();
  const std::string path = BopDepthPath(root, "test", FrameId{48, 7});
  EXPECT_EQ(path, root + "/test/000048/depth/000007.png");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  cv::Mat depth(3, 4, CV_16UC1, cv::Scalar(0));
  depth.at<uint16_t>(1, 2) = 12345;
  depth.at<uint16_t>(2, 3) = 65535;
  ASSERT_TRUE(cv::imwrite(path, depth));
  const std::vector<float> mm = ReadBopDepthMm(path, 0.1, 4, 3);
  ASSERT_EQ(mm.size(), 12u);
  // float32(value) * float32(0.1), as numpy computes `depth *= 0.1` on a float32 image
  // (1234.5 in double arithmetic would round to another float for some values).
  EXPECT_EQ(mm[1 * 4 + 2], 12345.0f * 0.1f);
  EXPECT_EQ(mm[2 * 4 + 3], 65535.0f * 0.1f);
  EXPECT_EQ(mm[0], 0.0f);
  ExpectInputError([&] { ReadBopDepthMm(path, 0.1, 640, 480); },
                   {path, "expected a 640x480 depth image", "got 4x3"});
  ExpectInputError([&] { ReadBopDepthMm(path, 0.0); }, {path, "expected depth_scale > 0"});
  const std::string missing = BopDepthPath(root, "test", FrameId{48, 8});
  ExpectInputError([&] { ReadBopDepthMm(missing, 0.1); },
                   {missing, "missing depth image, which VSD needs"});
  const std::string eight = root + "/eight.png";
  ASSERT_TRUE(cv::imwrite(eight, cv::Mat(3, 4, CV_8UC1, cv::Scalar(3))));
  ExpectInputError([&] { ReadBopDepthMm(eight, 1.0); },
                   {eight, "expected a 16-bit single-channel depth PNG"});
}

// itodd (dataset_params.py depth_ext ".tif"): depth/IIIIII.tif when there is no .png, its
// values as float32 times depth_scale whether the TIFF holds uint16 or float32.
TEST(BopImages, ReadsItoddTiffDepth) {
  const std::string root =
      (std::filesystem::path(testing_support::TestTempDir()) / "bop_images_tif").string();
  std::filesystem::remove_all(root);
  const std::string tif = root + "/test/000001/depth/000003.tif";
  std::filesystem::create_directories(std::filesystem::path(tif).parent_path());
  cv::Mat depth(2, 3, CV_16UC1, cv::Scalar(0));
  depth.at<uint16_t>(1, 2) = 7001;
  ASSERT_TRUE(cv::imwrite(tif, depth));
  EXPECT_EQ(BopDepthPath(root, "test", FrameId{1, 3}), tif);
  EXPECT_EQ(BopDepthPath(root, "test", FrameId{1, 4}), root + "/test/000001/depth/000004.png");
  const std::vector<float> mm = ReadBopDepthMm(tif, 0.1, 3, 2);
  EXPECT_EQ(mm[1 * 3 + 2], 7001.0f * 0.1f);
  cv::Mat real(2, 3, CV_32FC1, cv::Scalar(0.0f));
  real.at<float>(0, 1) = 700.25f;
  ASSERT_TRUE(cv::imwrite(tif, real));
  EXPECT_EQ(ReadBopDepthMm(tif, 1.0)[1], 700.25f);
}

}  // namespace
}  // namespace posebench
