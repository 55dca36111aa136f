#include "loaders/images/ycbv_images.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

using testing_support::ExpectInputError;

TEST(YcbvImages, ReadsColorDepthAndLabel) {
  const std::string root =
      (std::filesystem::path(posebench::testing_support::TestTempDir()) / "ycbv_images").string();
  std::filesystem::create_directories(root + "/data/0048");
  const FrameId id{48, 1};
  const YcbvFrameImages images(root, id, 10000.0, {4, 3});
  cv::Mat depth(3, 4, CV_16UC1, cv::Scalar(0));
  depth.at<uint16_t>(1, 2) = 12345;
  ASSERT_TRUE(cv::imwrite(images.DepthPath(), depth));
  cv::Mat label(3, 4, CV_8UC1, cv::Scalar(0));
  label.at<uint8_t>(2, 3) = 21;
  ASSERT_TRUE(cv::imwrite(images.LabelPath(), label));
  ASSERT_TRUE(cv::imwrite(images.ColorPath(), cv::Mat(3, 4, CV_8UC3, cv::Scalar(10, 20, 30))));

  const cv::Mat metres = images.DepthMetres();
  ASSERT_EQ(metres.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(metres.at<float>(1, 2), 1.2345f);
  EXPECT_EQ(metres.at<float>(0, 0), 0.0f);
  EXPECT_EQ(images.Label().at<uint8_t>(2, 3), 21);
  EXPECT_EQ(images.Color().type(), CV_8UC3);
  EXPECT_EQ(images.ColorPath(), root + "/data/0048/000001-color.png");

  // Errors name the file and what was expected.
  ExpectInputError([&] { ReadYcbvDepth(images.LabelPath(), 10000.0); },
                   {images.LabelPath(), "16-bit", "got 8-bit unsigned"});
  ExpectInputError([&] { ReadYcbvLabel(images.ColorPath()); },
                   {images.ColorPath(), "single-channel", "3 channel"});
  ExpectInputError(
      [&] {
        ReadYcbvLabel(images.LabelPath(), {640, 480});
      },
      {images.LabelPath(), "640x480", "got 4x3"});
  ExpectInputError(
      [&] {
        YcbvFrameImages(root, FrameId{48, 2}, 1.0).Label();
      },
      {"000002-label.png", "cannot open"});
}

}  // namespace
}  // namespace posebench
