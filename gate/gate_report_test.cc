#include "gate/gate_report.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/gate_testing.h"

namespace posebench {
namespace {

using testing_support::Sample;

GateResult Regressed() {
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows.at("024_bowl").add_auc -= 3.0;    // fails
  cur.methods[0].summary.rows.at(kAllObjects).adds_auc += 2.0;  // improvement warning
  return RunGate(Sample(), cur, GateOptions{}, "base.json", "cur.json");
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(GateReport, TextPrintsOnlyFailuresByDefault) {
  std::ostringstream out;
  WriteGateText(Regressed(), out);
  const std::vector<std::string> lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 5u) << out.str();
  EXPECT_EQ(lines[2].rfind("verdict", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("FAIL", 0), 0u) << lines[3];
  EXPECT_NE(lines[3].find("024_bowl"), std::string::npos);
  EXPECT_EQ(lines[4],
            "posebench gate: FAIL: 1 failed, 1 warnings, 7 ok of 9 checks (0 notes; --verbose "
            "lists every check and note)");
  // A pass: no table, only the summary line.
  std::ostringstream pass;
  WriteGateText(RunGate(Sample(), Sample(), GateOptions{}, "base.json", "cur.json"), pass);
  EXPECT_EQ(Lines(pass.str()).size(), 2u) << pass.str();
}

TEST(GateReport, VerboseTextTableListsFailingRowsFirst) {
  std::ostringstream out;
  WriteGateText(Regressed(), out, /*verbose=*/true);
  const std::vector<std::string> lines = Lines(out.str());
  ASSERT_GE(lines.size(), 10u);
  EXPECT_EQ(lines[0], "posebench gate: baseline base.json vs current cur.json");
  EXPECT_EQ(lines[2].rfind("verdict", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("FAIL", 0), 0u) << lines[3];
  EXPECT_NE(lines[3].find("024_bowl"), std::string::npos);
  EXPECT_NE(lines[3].find("60.000"), std::string::npos);
  EXPECT_NE(lines[3].find("57.000"), std::string::npos);
  EXPECT_NE(lines[3].find("-3.000"), std::string::npos);
  EXPECT_NE(lines[3].find("drop<=2.000"), std::string::npos);
  EXPECT_EQ(lines[4].rfind("warn", 0), 0u) << lines[4];
  EXPECT_EQ(lines.back(), "posebench gate: FAIL: 1 failed, 1 warnings, 7 ok of 9 checks");
}

TEST(GateReport, ExactDifferencesPrintWithFullPrecision) {
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows.at("024_bowl").add_auc = std::nextafter(60.0, 100.0);
  GateOptions options;
  options.exact = true;
  std::ostringstream out;
  WriteGateText(RunGate(Sample(), cur, options), out);
  const std::vector<std::string> lines = Lines(out.str());
  EXPECT_NE(lines[3].find("60.00000000000001"), std::string::npos) << lines[3];
  EXPECT_NE(lines[3].find("=="), std::string::npos) << lines[3];
}

TEST(GateReport, GithubAnnotations) {
  std::ostringstream out;
  WriteGateGithub(Regressed(), out);
  const std::vector<std::string> lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "::error title=posebench gate PoseCNN 024_bowl add_auc::PoseCNN 024_bowl add_auc: "
            "dropped by 3.000 > limit 2.000 (baseline 60.000, current 57.000, delta -3.000 "
            "points, limit drop<=2.000)");
  EXPECT_EQ(lines[1].rfind("::warning title=posebench gate PoseCNN ALL adds_auc::", 0), 0u)
      << lines[1];
  EXPECT_NE(lines[1].find("consider updating the baseline"), std::string::npos);

  std::ostringstream none;
  WriteGateGithub(RunGate(Sample(), Sample(), GateOptions{}), none);
  EXPECT_EQ(none.str(), "");
}

TEST(GateReport, GithubEscaping) {
  EXPECT_EQ(EscapeGithubMessage("50% a\nb\r"), "50%25 a%0Ab%0D");
  EXPECT_EQ(EscapeGithubProperty("a:b,c%"), "a%3Ab%2Cc%25");
}

TEST(GateReport, NotesBecomeNotices) {
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows["061_foam_brick"] = testing_support::Row(50.0, 40.0);
  std::ostringstream out;
  WriteGateGithub(RunGate(Sample(), cur, GateOptions{}), out);
  EXPECT_EQ(out.str().rfind("::notice title=posebench gate::method 'PoseCNN': object "
                            "'061_foam_brick'",
                            0),
            0u)
      << out.str();
}

TEST(GateReport, JsonVerdict) {
  std::ostringstream out;
  WriteGateJson(Regressed(), out);
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["schema"], "posebench.gate/1");
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["counts"]["failed"], 1);
  EXPECT_EQ(j["counts"]["warnings"], 1);
  ASSERT_EQ(j["checks"].size(), 9u);
  const nlohmann::json& first = j["checks"][0];
  EXPECT_EQ(first["verdict"], "fail");
  EXPECT_EQ(first["kind"], "drop");
  EXPECT_EQ(first["object"], "024_bowl");
  EXPECT_EQ(first["metric"], "add_auc");
  EXPECT_EQ(first["baseline"], 60.0);
  EXPECT_EQ(first["current"], 57.0);
  EXPECT_EQ(first["limit"], 2.0);
  EXPECT_EQ(j["settings"]["metrics"], nlohmann::json({"adds_auc", "add_auc", "add_or_adds_auc"}));
}

TEST(GateReport, JsonWritesAbsentValuesAsNull) {
  GateOptions options;
  options.floors.push_back({"", "024_bowl", SummaryMetric::kAddsAuc, 1.0});
  ResultsFile base = Sample();
  base.methods[0].summary.rows.erase("024_bowl");
  options.objects = {kAllObjects};
  std::ostringstream out;
  WriteGateJson(RunGate(base, Sample(), options), out);
  const nlohmann::json j = nlohmann::json::parse(out.str());
  const nlohmann::json& floor = j["checks"].back();
  EXPECT_EQ(floor["kind"], "floor");
  EXPECT_TRUE(floor["baseline"].is_null());
  EXPECT_EQ(floor["current"], 88.0);
}

}  // namespace
}  // namespace posebench
