// End-to-end test of `posebench report` in a real headless browser (Debian's chromium; CI
// installs it with scripts/install-deps --with-browser): the page loads from file:// without
// console errors, its DOM holds the tables and plots, and its screenshot is not blank.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/report_testing.h"

namespace posebench {
namespace {

using testing_support::ReadFile;
using testing_support::RunPosebench;
using testing_support::RunShell;
using testing_support::ShellQuote;

std::string FindChromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    if (RunShell(std::string("command -v ") + name).exit_code == 0) return name;
  }
  return "";
}

std::string Chromium(const std::string& binary, const std::string& profile) {
  return binary +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--user-data-dir=" +
         ShellQuote(profile) + " --enable-logging=stderr --v=0 ";
}

class ReportBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_support::FreshDir("report");
    results_ = dir_ + "/fixed.json";
    testing_support::WriteResults(testing_support::FixedResults(), results_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_, results_;
};

TEST_F(ReportBrowserTest, PageIsSelfContained) {
  const auto r = RunPosebench(
      {"report", "--results", results_, "--out", dir_ + "/out", "--reference", "published"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = ReadFile(dir_ + "/out/report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Offline: no external resources and no scripts.
  EXPECT_EQ(html.find("http://www.w3.org/2000/svg") != std::string::npos, true);
  const std::string without_svg_ns =
      std::regex_replace(html, std::regex("xmlns=\"http://www.w3.org/2000/svg\""), "");
  EXPECT_EQ(without_svg_ns.find("http://"), std::string::npos);
  EXPECT_EQ(without_svg_ns.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // Tables, plots and provenance.
  EXPECT_NE(html.find("id=\"table-objects\""), std::string::npos);
  EXPECT_NE(html.find("id=\"table-stats\""), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("data/ycbv"), std::string::npos);
  EXPECT_NE(html.find("keyframe.txt"), std::string::npos);
  EXPECT_NE(html.find("alpha=results/alpha"), std::string::npos);
  EXPECT_NE(html.find("posebench 0.1.0"), std::string::npos);
  EXPECT_NE(html.find("PoseCNN (published)"), std::string::npos);
}

TEST_F(ReportBrowserTest, LoadsInHeadlessChromiumWithoutConsoleErrors) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium, or "
                    "scripts/install-deps --with-browser); the browser check is skipped";
  }
  const auto r = RunPosebench({"report", "--results", results_, "--out", dir_ + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string url = "file://" + std::filesystem::absolute(dir_ + "/out/report.html").string();
  const std::string png = dir_ + "/shot.png";

  const auto dom =
      RunShell(Chromium(chromium, dir_ + "/profile1") + "--dump-dom " + ShellQuote(url));
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  EXPECT_NE(dom.out.find("<table class=\"pb\" id=\"table-objects\">"), std::string::npos);
  EXPECT_NE(dom.out.find("002_master_chef_can"), std::string::npos);
  EXPECT_NE(dom.out.find("<svg"), std::string::npos);

  const auto shot =
      RunShell(Chromium(chromium, dir_ + "/profile2") + "--screenshot=" + ShellQuote(png) +
               " --window-size=1400,2000 " + ShellQuote(url));
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  for (const std::string* err : {&dom.err, &shot.err}) {
    // Chromium logs page console messages as "CONSOLE(...)" / ":CONSOLE" lines.
    EXPECT_EQ(err->find("CONSOLE"), std::string::npos) << *err;
    EXPECT_EQ(err->find("Uncaught"), std::string::npos) << *err;
    EXPECT_EQ(err->find("ERR_FILE_NOT_FOUND"), std::string::npos) << *err;
  }
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "no screenshot at " << png << "\n" << shot.err;
  EXPECT_EQ(image.cols, 1400);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0) << "the screenshot looks blank";
  // Keep a copy for a human to look at when asked to.
  if (const char* keep = std::getenv("POSEBENCH_KEEP_SCREENSHOT")) {
    std::filesystem::copy_file(png, keep, std::filesystem::copy_options::overwrite_existing);
  }
}

}  // namespace
}  // namespace posebench
