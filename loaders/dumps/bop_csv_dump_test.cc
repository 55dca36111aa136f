#include "loaders/dumps/bop_csv_dump.h"

#include <filesystem>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

using ::testing::HasSubstr;

constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time\n";
constexpr const char* kIdentityRow = "48,1,2,0.5,1 0 0 0 1 0 0 0 1,10 -20 300,0.25\n";

std::string ErrorOf(const std::string& text) {
  std::istringstream in(text);
  try {
    ReadBopCsv(in, "res.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BopCsv, ParsesRowsMillimetresToMetres) {
  std::istringstream in(std::string(kHeader) + kIdentityRow + "\n" +
                        "48,1,5,1.0,0 -1 0 1 0 0 0 0 1,0 0 1000,-1\n49,7,2,0.9,1 0 0 0 1 0 0 0 "
                        "1,1 2 3,0.1\r\n");
  const std::vector<BopCsvRow> rows = ReadBopCsv(in, "res.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].id, (FrameId{48, 1}));
  EXPECT_EQ(rows[0].estimate.class_index, 2);
  EXPECT_DOUBLE_EQ(rows[0].estimate.score, 0.5);
  EXPECT_DOUBLE_EQ(rows[0].time_s, 0.25);
  ASSERT_TRUE(rows[0].estimate.pose.ok());
  EXPECT_TRUE(rows[0].estimate.pose.pose.translation.isApprox(Eigen::Vector3d(0.01, -0.02, 0.3)));
  EXPECT_EQ(rows[0].estimate.origin, "res.csv line 2");
  EXPECT_EQ(rows[1].estimate.origin, "res.csv line 4");  // the blank line counts
  Eigen::Matrix3d rz;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // row-major in the file
  EXPECT_TRUE(rows[1].estimate.pose.pose.rotation.isApprox(rz));
  EXPECT_EQ(rows[2].id, (FrameId{49, 7}));
}

TEST(BopCsv, NonRotationIsKeptAsInvalidEstimate) {
  std::istringstream in(std::string(kHeader) + "48,1,2,0.5,2 0 0 0 1 0 0 0 1,0 0 500,1\n" +
                        "48,1,3,0.5,nan 0 0 0 1 0 0 0 1,0 0 500,1\n");
  const std::unique_ptr<ResultDump> dump = OpenBopCsvDump(in, "res.csv");
  const FrameEstimates frame = dump->Read(FrameId{48, 1});
  ASSERT_EQ(frame.estimates.size(), 2u);
  EXPECT_EQ(frame.estimates[0].pose.defect, PoseDefect::kNotARotation);
  EXPECT_EQ(frame.estimates[1].pose.defect, PoseDefect::kNonFinite);
  EXPECT_FALSE(dump->Has(FrameId{48, 2}));
  EXPECT_TRUE(dump->Read(FrameId{48, 2}).estimates.empty());
  EXPECT_EQ(dump->PathFor(FrameId{48, 1}), "res.csv");
}

TEST(BopCsv, BadLinesNameFileLineAndColumn) {
  const std::string h = kHeader;
  EXPECT_THAT(ErrorOf(h + kIdentityRow + "48,1,2,0.5,1 0 0 0 1 0 0 0 1,10 -20 300\n"),
              HasSubstr("res.csv: line 3: expected 7 comma-separated columns"));
  EXPECT_THAT(ErrorOf(h + "48,1,2,high,1 0 0 0 1 0 0 0 1,1 2 3,1\n"),
              HasSubstr("res.csv: line 2, column 4 (score): expected a finite number, got 'high'"));
  EXPECT_THAT(ErrorOf(h + "48,1,2,1,1 0 0 0 1 0 0 0,1 2 3,1\n"),
              HasSubstr("res.csv: line 2, column 5 (R): expected 9 space-separated numbers"));
  EXPECT_THAT(ErrorOf(h + "48,1,2,1,1 0 0 0 1 0 0 0 1,1 2 x,1\n"),
              HasSubstr("res.csv: line 2, column 6 (t): expected 3 space-separated numbers"));
  EXPECT_THAT(ErrorOf(h + "48,one,2,1,1 0 0 0 1 0 0 0 1,1 2 3,1\n"),
              HasSubstr("res.csv: line 2, column 2 (im_id): expected an integer >= 0"));
  EXPECT_THAT(ErrorOf(h + "48,1,0,1,1 0 0 0 1 0 0 0 1,1 2 3,1\n"),
              HasSubstr("res.csv: line 2, column 3 (obj_id): expected an integer >= 1"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("res.csv: expected rows (after an optional header line"));
  EXPECT_THAT(ErrorOf("\n\n"), HasSubstr("got an empty file"));
  // Only line 1 may be the header (load_bop_results skips it there only); a header with spaces
  // is no header, and its fields are no numbers.
  EXPECT_THAT(ErrorOf(std::string(kIdentityRow) + kHeader),
              HasSubstr("res.csv: line 2, column 1 (scene_id): expected an integer >= 0, got "
                        "'scene_id'"));
  EXPECT_THAT(ErrorOf("scene_id, im_id, obj_id, score, R, t, time\n"),
              HasSubstr("res.csv: line 1, column 1 (scene_id): expected an integer"));
}

// inout.load_bop_results: line 1 is skipped only when it holds the header, so a CSV without the
// header line reads the same rows; R and t are split on any white space (str.split()).
TEST(BopCsv, HeaderLineIsOptional) {
  const std::string rows =
      std::string(kIdentityRow) + "49,7,2,0.9,0 -1 0\t1 0 0  0 0 1,1\t2 3,-1\n";
  std::istringstream with(kHeader + rows), without(rows);
  const std::vector<BopCsvRow> a = ReadBopCsv(with, "a.csv");
  const std::vector<BopCsvRow> b = ReadBopCsv(without, "b.csv");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].estimate.class_index, b[i].estimate.class_index);
    EXPECT_TRUE(a[i].estimate.pose.pose.rotation == b[i].estimate.pose.pose.rotation);
    EXPECT_TRUE(a[i].estimate.pose.pose.translation == b[i].estimate.pose.pose.translation);
    EXPECT_EQ(a[i].time_s, b[i].time_s);
  }
  EXPECT_EQ(b[0].estimate.origin, "b.csv line 1");
  EXPECT_EQ(b[1].estimate.origin, "b.csv line 2");
  EXPECT_DOUBLE_EQ(b[1].estimate.pose.pose.rotation(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(b[1].estimate.pose.pose.translation.y(), 0.002);
  EXPECT_DOUBLE_EQ(b[1].time_s, -1.0);
  // The header alone: no rows.
  std::istringstream header_only(kHeader);
  EXPECT_TRUE(ReadBopCsv(header_only, "h.csv").empty());
}

TEST(BopCsv, MissingFileNamesPath) {
  try {
    OpenBopCsvDump("no/such/results.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/results.csv: cannot open file");
  }
}

// bop_toolkit's sample result file for ycbv: 4913 estimates over 900 images (README of the
// shared data), every one a rotation.
TEST(BopCsv, RealCnosMegaposeResultsParse) {
  const auto ycbv = testing_support::RealYcbvDir();
  if (!ycbv) GTEST_SKIP() << "no real YCB-Video data ($POSEBENCH_DATA/ycbv absent)";
  std::string path;
  for (const auto& entry : std::filesystem::directory_iterator(*ycbv + "/bop")) {
    if (entry.path().extension() == ".csv") path = entry.path().string();
  }
  ASSERT_FALSE(path.empty()) << "no .csv in " << *ycbv << "/bop";
  const std::vector<BopCsvRow> rows = ReadBopCsv(path);
  EXPECT_EQ(rows.size(), 4914u);
  std::set<FrameId> images;
  int invalid = 0;
  for (const BopCsvRow& row : rows) {
    images.insert(row.id);
    invalid += row.estimate.pose.ok() ? 0 : 1;
    EXPECT_GE(row.estimate.class_index, 1);
    EXPECT_LE(row.estimate.class_index, 21);
    EXPECT_GE(row.id.scene, 48);
    EXPECT_LE(row.id.scene, 59);
  }
  EXPECT_EQ(images.size(), 900u);
  EXPECT_EQ(invalid, 0);
  // First data row: scene 59, image 1034, obj 18, t = (-134.806..., 100.626..., 792.326...) mm.
  EXPECT_EQ(rows[0].id, (FrameId{59, 1034}));
  EXPECT_EQ(rows[0].estimate.class_index, 18);
  EXPECT_NEAR(rows[0].estimate.pose.pose.translation.z(), 0.7923268432617188, 1e-12);
  const std::unique_ptr<ResultDump> dump = OpenBopCsvDump(path);
  EXPECT_TRUE(dump->Has(FrameId{59, 1034}));
  EXPECT_GE(dump->Read(FrameId{59, 1034}).estimates.size(), 2u);
}

}  // namespace
}  // namespace posebench
