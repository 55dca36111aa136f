// The index's build: options, the kernels' choice, the tree (Tree::Build) and its flat arrays.
// Its queries are in model_index_queries.cc and model_index_certified.cc; the tree itself in
// model_index_tree.h.
#include "metrics/model_index.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "core/error.h"
#include "metrics/model_index_kernels.h"
#include "metrics/model_index_tree.h"

namespace posebench {
namespace {

using model_index_internal::kFlatLeaves;
using model_index_internal::kMaxDepth;
using model_index_internal::Node;

// ModelIndexOptions.leaf_size = 0: leaves of 40 points (five vectors of eight doubles) for models
// of up to kFlatLeaves * 40 = 10 240 points, which take the flat pass; 64 above, where the walk
// measured faster with larger leaves (docs/performance.md, "Eighth pass on issue 12").
constexpr int kSmallModelLeaf = 40;
constexpr int kLargeModelLeaf = 64;

}  // namespace

bool ModelIndexOptions::Check(std::string* error) const {
  if (leaf_size < 0 || leaf_size > 1024) {
    if (error != nullptr) {
      *error = fmt::format(
          "ModelIndexOptions.leaf_size = {}: must be 0 (chosen by the model's size) or in "
          "[1, 1024]",
          leaf_size);
    }
    return false;
  }
  if (simd == SimdPath::kAvx2 && !model_index_kernels::Avx2Supported()) {
    if (error != nullptr) {
      *error = "ModelIndexOptions.simd = avx2: this CPU or build has no AVX2/FMA";
    }
    return false;
  }
  if (simd == SimdPath::kAvx512 && !model_index_kernels::Avx512Supported()) {
    if (error != nullptr) {
      *error =
          "ModelIndexOptions.simd = avx512: this CPU, its OS or this build has no AVX-512 "
          "(AVX-512F and VL, with AVX2/FMA)";
    }
    return false;
  }
  return true;
}

bool SimdAvx2Supported() { return model_index_kernels::Avx2Supported(); }
bool SimdAvx512Supported() { return model_index_kernels::Avx512Supported(); }

namespace {

// kAuto: the widest kernels this CPU runs, unless POSEBENCH_SIMD=sse2 (the portable ones) or
// POSEBENCH_SIMD=avx2 (at most AVX2) is set (read once). An explicit path was checked by Check().
const model_index_kernels::Kernels& ChooseKernels(SimdPath path) {
  namespace kernels = model_index_kernels;
  static const std::string forced = [] {
    const char* env = std::getenv("POSEBENCH_SIMD");
    return env == nullptr ? std::string() : std::string(env);
  }();
  if (path == SimdPath::kAuto) {
    path = forced == "sse2"   ? SimdPath::kPortable
           : forced == "avx2" ? SimdPath::kAvx2
                              : SimdPath::kAvx512;
  }
  if (path == SimdPath::kAvx512 && kernels::Avx512Supported()) return kernels::Avx512Kernels();
  if (path != SimdPath::kPortable && kernels::Avx2Supported()) return kernels::Avx2Kernels();
  return kernels::PortableKernels();
}

}  // namespace

uint32_t ModelIndex::Tree::Build(const std::vector<Eigen::Vector3d>& points,
                                 std::vector<uint32_t>& order, uint32_t begin, uint32_t end,
                                 int leaf_size, int depth) {
  POSEBENCH_CHECK(depth < kMaxDepth);
  Node node;
  node.begin = begin;
  node.end = end;
  node.second = 0;
  for (int d = 0; d < 3; ++d) {
    node.lo[d] = std::numeric_limits<double>::infinity();
    node.hi[d] = -std::numeric_limits<double>::infinity();
  }
  for (uint32_t i = begin; i < end; ++i) {
    for (int d = 0; d < 3; ++d) {
      node.lo[d] = std::min(node.lo[d], points[order[i]][d]);
      node.hi[d] = std::max(node.hi[d], points[order[i]][d]);
    }
  }
  const auto self = static_cast<uint32_t>(nodes.size());
  nodes.push_back(node);
  if (end - begin <= static_cast<uint32_t>(leaf_size)) {
    leaves.push_back(self);
    max_leaf_points = std::max(max_leaf_points, end - begin);
    return self;
  }
  int dim = 0;
  for (int d = 1; d < 3; ++d) {
    if (node.hi[d] - node.lo[d] > node.hi[dim] - node.lo[dim]) dim = d;
  }
  // Split at a multiple of leaf_size near the median: the first child gets half the node's
  // leaves (rounded up) of exactly leaf_size points, so every leaf but the last holds exactly
  // leaf_size points (whole vectors for the kernels: docs/performance.md, "Eighth pass on
  // issue 12"). Ties broken by index so the partition does not depend on the library.
  const auto size = static_cast<uint32_t>(leaf_size);
  const uint32_t node_leaves = (end - begin + size - 1) / size;
  const uint32_t mid = begin + (node_leaves + 1) / 2 * size;
  std::nth_element(
      order.begin() + begin, order.begin() + mid, order.begin() + end, [&](uint32_t a, uint32_t b) {
        return points[a][dim] < points[b][dim] || (points[a][dim] == points[b][dim] && a < b);
      });
  Build(points, order, begin, mid, leaf_size, depth + 1);
  const uint32_t second = Build(points, order, mid, end, leaf_size, depth + 1);
  nodes[self].second = second;
  return self;
}

std::unique_ptr<ModelIndex> ModelIndex::Create(std::vector<Eigen::Vector3d> points_in_model,
                                               const ModelIndexOptions& options) {
  std::string error;
  POSEBENCH_CHECK_MSG(options.Check(&error), error);
  POSEBENCH_CHECK(!points_in_model.empty());
  POSEBENCH_CHECK(points_in_model.size() < (size_t{1} << 31));
  for (const Eigen::Vector3d& p : points_in_model) POSEBENCH_CHECK(p.allFinite());

  std::unique_ptr<ModelIndex> index(new ModelIndex());
  index->points_ = std::move(points_in_model);
  index->tree_ = std::make_unique<Tree>();
  Tree& tree = *index->tree_;
  const auto n = static_cast<uint32_t>(index->points_.size());
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i) order[i] = i;
  tree.kernels = &ChooseKernels(options.simd);
  for (const Eigen::Vector3d& p : index->points_) tree.radius = std::max(tree.radius, p.norm());
  tree.positions.resize(size_t{n} + 8);
  for (uint32_t j = 0; j < n + 8; ++j) tree.positions[j] = j;
  // 16 bits up to 65 536 points (the AVX2 kernels put them in with one blend), else the least
  // mask covering every position.
  tree.tag = 0xFFFF;
  while (tree.tag < n - 1) tree.tag = 2 * tree.tag + 1;
  tree.points_per_leaf = options.leaf_size != 0               ? options.leaf_size
                         : n <= kFlatLeaves * kSmallModelLeaf ? kSmallModelLeaf
                                                              : kLargeModelLeaf;
  tree.Build(index->points_, order, 0, n, tree.points_per_leaf, 0);
  tree.original = order;
  if (tree.leaves.size() <= kFlatLeaves) {
    const size_t padded = (tree.leaves.size() + 3) & ~size_t{3};
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::vector<double>* v : {&tree.leaf_lo0, &tree.leaf_lo1, &tree.leaf_lo2}) {
      v->assign(padded, kInf);
    }
    for (std::vector<double>* v : {&tree.leaf_hi0, &tree.leaf_hi1, &tree.leaf_hi2}) {
      v->assign(padded, -kInf);
    }
    for (size_t l = 0; l < tree.leaves.size(); ++l) {
      const Node& node = tree.nodes[tree.leaves[l]];
      POSEBENCH_CHECK(node.begin == (l == 0 ? 0 : tree.nodes[tree.leaves[l - 1]].end));
      tree.leaf_start.push_back(node.begin);
      tree.leaf_lo0[l] = node.lo[0];
      tree.leaf_lo1[l] = node.lo[1];
      tree.leaf_lo2[l] = node.lo[2];
      tree.leaf_hi0[l] = node.hi[0];
      tree.leaf_hi1[l] = node.hi[1];
      tree.leaf_hi2[l] = node.hi[2];
    }
    tree.leaf_start.push_back(n);
  }
  // Three more (zero) entries: the leaf kernels read whole groups of four.
  tree.p0.assign(n + 3, 0.0);
  tree.p1.assign(n + 3, 0.0);
  tree.p2.assign(n + 3, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    tree.p0[i] = index->points_[i].x();
    tree.p1[i] = index->points_[i].y();
    tree.p2[i] = index->points_[i].z();
  }
  tree.x0.assign(n + 3, 0.0);
  tree.x1.assign(n + 3, 0.0);
  tree.x2.assign(n + 3, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    tree.x0[i] = index->points_[order[i]].x();
    tree.x1[i] = index->points_[order[i]].y();
    tree.x2[i] = index->points_[order[i]].z();
  }
  tree.xx.assign(size_t{n} + 8, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    tree.xx[i] = tree.x0[i] * tree.x0[i] + tree.x1[i] * tree.x1[i] + tree.x2[i] * tree.x2[i];
  }
  return index;
}

ModelIndex::~ModelIndex() = default;

const char* ModelIndex::simd_path() const { return tree_->kernels->name; }

int ModelIndex::leaf_size() const { return tree_->points_per_leaf; }

}  // namespace posebench
