// End-to-end tests of `posebench plot`: every curve file is written, SVGs are well-formed XML
// with labelled axes and a legend holding each method's AUC, PNGs decode and are not blank, and
// a method keeps its colour across plots.
#include <filesystem>
#include <regex>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/report_testing.h"

namespace posebench {
namespace {

using testing_support::ReadFile;
using testing_support::RunPosebench;

// A small well-formedness check: tags nest and close, attributes are quoted, one root element.
std::string CheckXml(const std::string& text) {
  std::vector<std::string> stack;
  size_t pos = 0;
  int roots = 0;
  if (text.rfind("<?xml", 0) == 0) pos = text.find("?>") + 2;
  while ((pos = text.find('<', pos)) != std::string::npos) {
    const size_t end = text.find('>', pos);
    if (end == std::string::npos) return "unterminated tag";
    std::string tag = text.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
      continue;
    }
    const bool self_closing = tag.back() == '/';
    if (self_closing) tag.pop_back();
    const std::string name = tag.substr(0, tag.find_first_of(" \n\t"));
    // Attributes: name="value" pairs only.
    const std::string attributes = tag.substr(name.size());
    static const std::regex kAttributes(R"((\s+[A-Za-z_:][-A-Za-z0-9_:.]*="[^"<]*")*\s*)");
    if (!std::regex_match(attributes, kAttributes)) return "bad attributes in <" + name + ">";
    if (stack.empty()) ++roots;
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return "expected one root element";
  // Text may not hold a bare '&' that is not an entity.
  static const std::regex kBareAmp(R"(&(?!(amp|lt|gt|quot|apos|#[0-9]+);))");
  if (std::regex_search(text, kBareAmp)) return "bare '&'";
  return "";
}

std::string ColorOf(const std::string& svg, const std::string& method) {
  // Legend: a line with the stroke colour, then the text "<method> (AUC ...".
  const std::regex legend("stroke=\"(#[0-9a-f]{6})\" stroke-width=\"3\"/>\\n<text[^>]*>" + method +
                          " \\(AUC");
  std::smatch m;
  return std::regex_search(svg, m, legend) ? m[1].str() : "";
}

TEST(ReportPlotTest, WritesValidSvgAndPngForAllAndEveryObject) {
  const std::string dir = testing_support::FreshDir("plot");
  const std::string results = dir + "/fixed.json";
  testing_support::WriteResults(testing_support::FixedResults(), results);
  const auto r =
      RunPosebench({"plot", "--results", results, "--out", dir + "/plots", "--format", "svg,png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int svgs = 0, pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/plots")) {
    if (entry.path().extension() == ".svg") ++svgs;
    if (entry.path().extension() == ".png") ++pngs;
  }
  // 6 curves (add, adds, add_or_adds, trans, rot, proj) for ALL and the 21 objects.
  EXPECT_EQ(svgs, 6 * 22);
  EXPECT_EQ(pngs, 6 * 22);

  for (const char* name : {"add_ALL", "adds_ALL", "add_or_adds_ALL", "trans_ALL", "rot_ALL",
                           "proj_ALL", "adds_024_bowl", "rot_011_banana"}) {
    const std::string svg = ReadFile(dir + "/plots/" + name + ".svg");
    ASSERT_FALSE(svg.empty()) << name;
    EXPECT_EQ(
        svg.rfind(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"",
            0),
        0u)
        << name;
    EXPECT_EQ(CheckXml(svg), "") << name;
    EXPECT_NE(svg.find("<polyline"), std::string::npos) << name;
    EXPECT_NE(svg.find("alpha (AUC "), std::string::npos) << name;
    EXPECT_NE(svg.find("threshold ["), std::string::npos) << name;  // x label with unit
    EXPECT_NE(svg.find(">accuracy</text>"), std::string::npos) << name;

    const cv::Mat png = cv::imread(dir + "/plots/" + name + ".png", cv::IMREAD_COLOR);
    ASSERT_FALSE(png.empty()) << name;
    EXPECT_EQ(png.cols, 1280);
    EXPECT_EQ(png.rows, 840);
    cv::Scalar mean, stddev;
    cv::meanStdDev(png, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0) << name << " looks blank";
  }
  // gamma has no bowl instances: no gamma curve there, but alpha's and beta's are.
  const std::string bowl = ReadFile(dir + "/plots/adds_024_bowl.svg");
  EXPECT_EQ(bowl.find("gamma (AUC"), std::string::npos);
  EXPECT_NE(bowl.find("beta (AUC"), std::string::npos);
  // The ALL ADD-S legend carries the table's AUC (same procedure, same instances).
  const std::string table = RunPosebench({"table", "--results", results, "--methods", "alpha",
                                          "--metric", "adds", "--format", "csv"})
                                .out;
  const std::smatch m = [&] {
    std::smatch match;
    std::regex_search(table, match, std::regex("objects,ALL,,alpha,0,ADD-S,([0-9.]+),"));
    return match;
  }();
  ASSERT_TRUE(m.size() > 1) << table;
  const std::string legend = ReadFile(dir + "/plots/adds_ALL.svg");
  EXPECT_NE(legend.find(fmt::format("alpha (AUC {:.1f})", std::stod(m[1].str()))),
            std::string::npos);
  // Colours: one per method, the same in every plot.
  const std::string a1 = ColorOf(ReadFile(dir + "/plots/add_ALL.svg"), "alpha");
  const std::string a2 = ColorOf(ReadFile(dir + "/plots/rot_011_banana.svg"), "alpha");
  const std::string b1 = ColorOf(ReadFile(dir + "/plots/add_ALL.svg"), "beta");
  EXPECT_FALSE(a1.empty());
  EXPECT_EQ(a1, a2);
  EXPECT_NE(a1, b1);
  std::filesystem::remove_all(dir);
}

TEST(ReportPlotTest, OptionsAndErrors) {
  const std::string dir = testing_support::FreshDir("plot-options");
  const std::string results = dir + "/fixed.json";
  testing_support::WriteResults(testing_support::FixedResults(), results);
  auto r = RunPosebench({"plot", "--results", results, "--out", dir + "/p", "--metrics", "proj",
                         "--objects", "ALL", "--proj-max", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/p/proj_ALL.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/p/add_ALL.svg"));
  EXPECT_NE(ReadFile(dir + "/p/proj_ALL.svg").find(">20</text>"), std::string::npos);
  r = RunPosebench({"plot", "--results", results, "--out", dir + "/p", "--metrics", "bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos);
  r = RunPosebench({"plot", "--results", results, "--out", dir + "/p", "--format", "gif"});
  EXPECT_EQ(r.exit_code, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace posebench
