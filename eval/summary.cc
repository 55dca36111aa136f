#include "eval/summary.h"

#include "metrics/auc.h"

namespace posebench {

const char* InstanceStatusName(InstanceStatus status) {
  switch (status) {
    case InstanceStatus::kMatched:
      return "matched";
    case InstanceStatus::kMissed:
      return "missed";
    case InstanceStatus::kInvalid:
      return "invalid";
  }
  return "unknown";
}

SummaryRow SummarizeRow(const std::vector<const InstanceRecord*>& instances, bool symmetric,
                        double max_threshold) {
  SummaryRow row;
  std::vector<double> add;
  std::vector<double> adds;
  add.reserve(instances.size());
  adds.reserve(instances.size());
  for (const InstanceRecord* r : instances) {
    ++row.n;
    if (r->status == InstanceStatus::kMissed) ++row.misses;
    if (r->status == InstanceStatus::kInvalid) ++row.invalid;
    add.push_back(r->errors.add);
    adds.push_back(r->errors.adds);
  }
  row.add_auc = 100.0 * VocapAuc(add, max_threshold);
  row.adds_auc = 100.0 * VocapAuc(adds, max_threshold);
  row.add_or_adds_auc = symmetric ? row.adds_auc : row.add_auc;
  row.add_lt_2cm = AccuracyBelow(add, 0.02);
  row.adds_lt_2cm = AccuracyBelow(adds, 0.02);
  return row;
}

Summary Summarize(const std::vector<InstanceRecord>& instances, const SummaryOptions& options) {
  std::map<std::string, std::vector<const InstanceRecord*>> by_object;
  for (const InstanceRecord& r : instances) by_object[r.object].push_back(&r);
  Summary summary;
  MeanOfObjects& mean = summary.mean_of_objects;
  for (const auto& [object, records] : by_object) {
    const SummaryRow row =
        SummarizeRow(records, options.symmetric.Contains(object), options.max_threshold);
    summary.rows[object] = row;
    ++mean.objects;
    mean.add_auc += row.add_auc;
    mean.adds_auc += row.adds_auc;
    mean.add_or_adds_auc += row.add_or_adds_auc;
  }
  if (mean.objects > 0) {
    mean.add_auc /= mean.objects;
    mean.adds_auc /= mean.objects;
    mean.add_or_adds_auc /= mean.objects;
  }
  // ALL pools every instance into one curve; for ADD(-S) each instance uses its own object's
  // choice of ADD or ADD-S.
  std::vector<const InstanceRecord*> all;
  all.reserve(instances.size());
  for (const InstanceRecord& r : instances) all.push_back(&r);
  SummaryRow all_row = SummarizeRow(all, false, options.max_threshold);
  std::vector<double> mixed;
  mixed.reserve(instances.size());
  for (const InstanceRecord& r : instances) {
    mixed.push_back(r.errors.AddOrAdds(options.symmetric.Contains(r.object)));
  }
  all_row.add_or_adds_auc = 100.0 * VocapAuc(mixed, options.max_threshold);
  summary.rows[kAllObjects] = all_row;
  return summary;
}

}  // namespace posebench
