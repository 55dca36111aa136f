#include "eval/results.h"

#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench {
namespace {

ResultsFile Sample() {
  ResultsFile f;
  f.provenance.posebench_version = "0.1.0";
  f.provenance.dataset = "synthetic";
  f.options.symmetric = {"densefusion", {"024_bowl"}};
  MethodResult m;
  m.name = "PoseCNN";
  m.spec = "PoseCNN=posecnn:results";
  m.duplicate_policy = "highest-score";
  InstanceRecord a;
  a.frame = {48, 1};
  a.object = "024_bowl";
  a.class_index = 13;
  a.status = InstanceStatus::kMatched;
  a.errors = {0.1234567890123456789, 0.01, 3.5, 0.02, 4.25};
  InstanceRecord b = a;
  b.status = InstanceStatus::kMissed;
  b.errors = PoseErrors::Failure();
  m.instances = {a, b};
  m.summary = Summarize(m.instances, f.options);
  f.methods.push_back(m);
  return f;
}

TEST(Results, RoundTripKeepsFullPrecisionAndInfinity) {
  const ResultsFile f = Sample();
  std::stringstream text;
  WriteResultsJson(f, text);
  const ResultsFile g = ReadResultsJson(text, "mem.json");
  ASSERT_EQ(g.methods.size(), 1u);
  const MethodResult& m = g.methods[0];
  EXPECT_EQ(m.instances[0].errors.add, f.methods[0].instances[0].errors.add);
  EXPECT_TRUE(m.instances[1].errors.IsFailure());
  EXPECT_EQ(m.instances[1].status, InstanceStatus::kMissed);
  EXPECT_EQ(m.summary.rows.at("ALL").add_auc, f.methods[0].summary.rows.at("ALL").add_auc);
  EXPECT_EQ(g.options.symmetric.objects, f.options.symmetric.objects);
  std::stringstream again;
  WriteResultsJson(g, again);
  EXPECT_EQ(again.str(), text.str());
}

TEST(Results, SchemaMismatchNamesTheField) {
  std::stringstream text;
  WriteResultsJson(Sample(), text);
  std::string s = text.str();
  s.replace(s.find("posebench.results/1"), 19, "posebench.results/9");
  std::istringstream in(s);
  try {
    ReadResultsJson(in, "old.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("old.json: field 'schema': expected 'posebench.results/1'"),
        std::string::npos)
        << e.what();
  }
}

TEST(Results, MissingFieldAndBadJson) {
  std::istringstream missing(R"({"schema": "posebench.results/1"})");
  EXPECT_THROW(ReadResultsJson(missing, "x.json"), InputError);
  std::istringstream bad("{not json");
  EXPECT_THROW(ReadResultsJson(bad, "x.json"), InputError);
}

}  // namespace
}  // namespace posebench
