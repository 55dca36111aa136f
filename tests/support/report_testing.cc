#include "tests/support/report_testing.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/object_classes.h"
#include "metrics/symmetry.h"

namespace posebench::testing_support {
namespace {

InstanceRecord Record(int scene, int frame, int class_index, double base, bool missed) {
  InstanceRecord r;
  r.frame = {scene, frame};
  r.class_index = class_index;
  r.object = std::string(kYcbvClassNames[class_index - 1]);
  r.score = 1.0;
  r.visible_fraction = 0.8;
  if (missed) {
    r.status = InstanceStatus::kMissed;
    r.score = 0.0;
    return r;
  }
  r.status = InstanceStatus::kMatched;
  r.errors.add = base;
  r.errors.adds = 0.6 * base;
  r.errors.trans_err_m = 0.7 * base;
  r.errors.rot_err_deg = 900.0 * base;
  r.errors.proj_err_px = 250.0 * base;
  return r;
}

MethodResult Method(const std::string& name, int which, const SummaryOptions& options) {
  MethodResult m;
  m.name = name;
  m.spec = fmt::format("{}=results/{}", name, name);
  m.duplicate_policy = "highest-score";
  for (int k = 1; k <= 21; ++k) {
    if (which == 2 && (k == 13 || k == 21)) continue;  // gamma: no 024_bowl, no 061_foam_brick
    for (int i = 0; i < 8; ++i) {
      // alpha and beta agree exactly on object 1 (a tie); elsewhere they differ by object.
      const int variant = (k == 1 && which == 1) ? 0 : which;
      const double base =
          0.002 * (1 + (i * 7 + k * 3 + variant * 5) % 23) * (1.0 + 0.15 * ((k + variant) % 4));
      const bool missed = (i + k + variant) % (which == 2 ? 5 : 9) == 0;
      m.instances.push_back(Record(48 + i % 3, 1 + i, k, base, missed));
    }
  }
  m.summary = Summarize(m.instances, options);
  m.events.estimates = static_cast<int64_t>(m.instances.size()) + which;
  m.events.duplicates = which;
  m.events.ignored_estimates = 2 * which;
  m.events.invalid_estimates = 0;
  m.events.missing_frames = 0;
  return m;
}

}  // namespace

ResultsFile FixedResults() {
  ResultsFile results;
  results.provenance.posebench_version = "0.1.0";
  results.provenance.created = "2026-01-01T00:00:00Z";
  results.provenance.dataset = "data/ycbv";
  results.provenance.layout = "ycbv";
  results.provenance.frames = "keyframe.txt";
  results.provenance.frame_count = 8;
  results.provenance.command_line = "posebench evaluate --dataset data/ycbv (fixed test data)";
  results.options.symmetric = ParseSymmetricSet("densefusion", ObjectClasses::Ycbv());
  results.methods = {Method("alpha", 0, results.options), Method("beta", 1, results.options),
                     Method("gamma", 2, results.options)};
  return results;
}

void WriteResults(const ResultsFile& results, const std::string& path) {
  std::ofstream out(path);
  WriteResultsJson(results, out);
}

std::string GoldenPath(const std::string& name) {
  return std::string(POSEBENCH_GOLDEN_DIR) + "/" + name;
}

std::string CompareWithGolden(const std::string& actual, const std::string& name) {
  const std::string path = GoldenPath(name);
  const char* update = std::getenv("POSEBENCH_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(path, std::ios::binary) << actual;
    return "";
  }
  if (!std::filesystem::exists(path)) {
    return "golden file " + path + " is missing (POSEBENCH_UPDATE_GOLDEN=1 writes it)";
  }
  const std::string expected = ReadFile(path);
  if (expected == actual) return "";
  std::istringstream a(actual), e(expected);
  std::string la, le;
  int line = 0;
  while (true) {
    ++line;
    const bool ga = static_cast<bool>(std::getline(a, la));
    const bool ge = static_cast<bool>(std::getline(e, le));
    if (!ga && !ge) break;
    if (!ga || !ge || la != le) {
      return fmt::format("{} differs at line {}:\n  expected: {}\n  actual:   {}", path, line,
                         ge ? le : "<end of file>", ga ? la : "<end of output>");
    }
  }
  return path + " differs (line endings?)";
}

}  // namespace posebench::testing_support
