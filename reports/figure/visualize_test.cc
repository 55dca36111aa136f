// The figure's geometry and helpers (reports/figure/visualize.h) on hand-made inputs; the command
// is checked end to end, against the synthetic renderer, in tests/visualize_e2e_test.cc.
#include "reports/figure/visualize.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace posebench {
namespace {

Intrinsics Camera() {
  Intrinsics k;
  k.fx = 500.0;
  k.fy = 500.0;
  k.cx = 320.0;
  k.cy = 240.0;
  return k;
}

TEST(OverlayStyle, NamesRoundTripAndUnknownIsNullopt) {
  for (const OverlayStyle s :
       {OverlayStyle::kPoints, OverlayStyle::kContour, OverlayStyle::kAxes, OverlayStyle::kBox3d}) {
    EXPECT_EQ(ParseOverlayStyle(OverlayStyleName(s)), s);
  }
  EXPECT_FALSE(ParseOverlayStyle("outline").has_value());
}

TEST(ProjectModelPoints, PinholeProjectionAndPointsBehindTheCameraLeftOut) {
  Rigid3 cam_from_model;
  cam_from_model.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
  const std::vector<Eigen::Vector3d> points = {
      {0.0, 0.0, 0.0}, {0.1, -0.2, 0.0}, {0.0, 0.0, -1.5}};  // the last is behind the camera
  const std::vector<cv::Point2d> px = ProjectModelPoints(points, cam_from_model, Camera());
  ASSERT_EQ(px.size(), 2u);
  EXPECT_DOUBLE_EQ(px[0].x, 320.0);
  EXPECT_DOUBLE_EQ(px[0].y, 240.0);
  EXPECT_DOUBLE_EQ(px[1].x, 370.0);
  EXPECT_DOUBLE_EQ(px[1].y, 140.0);
}

TEST(SilhouetteMask, AFacingSquareFillsItsProjection) {
  TriangleMesh square;
  square.vertices = {{-0.1, -0.1, 0.0}, {0.1, -0.1, 0.0}, {0.1, 0.1, 0.0}, {-0.1, 0.1, 0.0}};
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  Rigid3 cam_from_model;
  cam_from_model.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
  const cv::Mat mask = SilhouetteMask(square, cam_from_model, Camera(), cv::Size(640, 480));
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(mask.at<uchar>(240, 320), 255);  // the centre
  EXPECT_EQ(mask.at<uchar>(240, 360), 255);  // inside: x 270 ... 370
  EXPECT_EQ(mask.at<uchar>(240, 380), 0);    // outside
  EXPECT_EQ(mask.at<uchar>(100, 320), 0);
  // About 100 x 100 pixels.
  EXPECT_NEAR(cv::countNonZero(mask), 100 * 100, 2 * 101 + 1);
}

TEST(BgrFromHex, ReordersTheChannels) {
  const cv::Scalar c = BgrFromHex("#0072b2");
  EXPECT_EQ(c[0], 0xb2);
  EXPECT_EQ(c[1], 0x72);
  EXPECT_EQ(c[2], 0x00);
}

TEST(ScaleIntrinsics, KeepsPixelCentresAsResizeDoes) {
  const Intrinsics half = ScaleIntrinsics(Camera(), 0.5);
  EXPECT_DOUBLE_EQ(half.fx, 250.0);
  // cv::resize: pixel centre x -> (x + 0.5) s - 0.5.
  EXPECT_DOUBLE_EQ(half.cx, (320.0 + 0.5) * 0.5 - 0.5);
  EXPECT_DOUBLE_EQ(half.cy, (240.0 + 0.5) * 0.5 - 0.5);
}

TEST(MeanAddsPerFrame, AMissMakesTheFrameInfiniteAndFramesAreSorted) {
  MethodResult m;
  InstanceRecord a;
  a.frame = {48, 26};
  a.status = InstanceStatus::kMatched;
  a.errors.adds = 0.02;
  InstanceRecord b = a;
  b.errors.adds = 0.04;
  InstanceRecord c;
  c.frame = {48, 1};
  c.status = InstanceStatus::kMissed;
  InstanceRecord d = a;
  d.frame = {48, 1};
  m.instances = {a, b, c, d};
  const auto means = MeanAddsPerFrame(m);
  ASSERT_EQ(means.size(), 2u);
  EXPECT_EQ(means[0].first, (FrameId{48, 1}));
  EXPECT_EQ(means[0].second, std::numeric_limits<double>::infinity());
  EXPECT_EQ(means[1].first, (FrameId{48, 26}));
  EXPECT_DOUBLE_EQ(means[1].second, 0.03);
  EXPECT_EQ(ResultFrames(m), (std::vector<FrameId>{{48, 1}, {48, 26}}));
}

}  // namespace
}  // namespace posebench
