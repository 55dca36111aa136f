// The HTML report on a small results file built here (reports/html/html_report.h); the command is
// checked end to end, in a browser too, in tests/report_browser_test.cc.
#include "reports/html/html_report.h"

#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eval/results.h"

namespace posebench {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

ResultsFile OneMethod() {
  ResultsFile f;
  f.provenance.posebench_version = "0.1.0";
  f.provenance.dataset = "synthetic";
  f.options.symmetric = {"densefusion", {"024_bowl"}};
  MethodResult m;
  m.name = "Pose<CNN>";
  m.spec = "Pose<CNN>=posecnn:results";
  InstanceRecord a;
  a.frame = {48, 1};
  a.object = "024_bowl";
  a.class_index = 13;
  a.status = InstanceStatus::kMatched;
  a.errors = {0.01, 0.005, 3.5, 0.02, 4.25};
  InstanceRecord b = a;
  b.frame = {48, 26};
  b.status = InstanceStatus::kMissed;
  b.errors = PoseErrors::Failure();
  m.instances = {a, b};
  m.summary = Summarize(m.instances, f.options);
  f.methods.push_back(m);
  return f;
}

std::string Report(const ReportOptions& options) {
  const MethodSet methods =
      MethodSet::FromResults({OneMethod()}, {"results.json"}, MethodSetOptions{});
  std::ostringstream out;
  WriteHtmlReport(methods, options, out);
  return out.str();
}

TEST(WriteHtmlReport, OneSelfContainedPageWithTablesPlotsAndEscapedNames) {
  ReportOptions options;
  options.title = "Runs & <ablations>";
  const std::string html = Report(options);
  EXPECT_THAT(html, HasSubstr("<html"));
  EXPECT_THAT(html, HasSubstr("</html>"));
  EXPECT_THAT(html, HasSubstr("Runs &amp; &lt;ablations&gt;"));
  EXPECT_THAT(html, HasSubstr("Pose&lt;CNN&gt;"));
  EXPECT_THAT(html, Not(HasSubstr("Pose<CNN>")));
  EXPECT_THAT(html, HasSubstr("<svg"));      // the plots, inline
  EXPECT_THAT(html, HasSubstr("<table"));    // the tables
  EXPECT_THAT(html, HasSubstr("024_bowl"));  // the per-object row
  // Self-contained: no scripts, nothing fetched.
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("src=\"http")));
  EXPECT_THAT(html, Not(HasSubstr("href=\"http")));
}

TEST(WriteHtmlReport, PerObjectPlotsOnlyWhenAskedFor) {
  ReportOptions with;
  ReportOptions without;
  without.per_object_plots = false;
  const std::string a = Report(with);
  const std::string b = Report(without);
  EXPECT_GT(a.size(), b.size());
}

}  // namespace
}  // namespace posebench
