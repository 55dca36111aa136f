// The flat pass of MeanNearestDistance (FlatPassFn, metrics/model_index_kernels.h), written once
// for the AVX2 and the AVX-512 kernels. Not a header: model_index_kernels_avx2.cc and
// model_index_kernels_avx512.cc include it inside their anonymous namespaces, after their
// kernels, so each file instantiates its own copy with its own instruction set and inlines its
// kernels into it (one call per pose instead of some twenty per leaf: docs/performance.md,
// "Seventh pass on issue 12"). Plain C++ only, no std:: function or template (the header says
// why).
//
// K provides the file's kernels as static members: move_leaf (MoveLeafFn), leaf_distances and
// select_leaves (the two steps described in the header), scan_leaf, sort_keys, filter and
// scatter_roots, each with its FooFn's contract.

template <typename K>
void FlatPass(const FlatTree& tree, const double r[12], const FlatScratch& scratch,
              double* roots) {
  const uint32_t stride = tree.stride;
  // Query coordinates and best of one leaf, and the queries a reached leaf must scan
  // (compacted: s0, s1, s2, sbest, their indices in `active`); lengths a multiple of 4.
  double* q0 = scratch.queries;
  double* q1 = q0 + stride;
  double* q2 = q1 + stride;
  double* best = q2 + stride;
  double* s0 = best + stride;
  double* s1 = s0 + stride;
  double* s2 = s1 + stride;
  double* sbest = s2 + stride;
  uint32_t* active = scratch.active;
  const double* x0 = tree.x0;
  const double* x1 = tree.x1;
  const double* x2 = tree.x2;
  for (uint32_t query_leaf = 0; query_leaf < tree.leaves; ++query_leaf) {
    const uint32_t begin = tree.start[query_leaf];
    const uint32_t m = tree.start[query_leaf + 1] - begin;
    const uint32_t m4 = (m + 3) & ~uint32_t{3};
    double lo[3], hi[3];
    // The largest best of the leaf's queries; they are seeded with their own point (a real
    // candidate, close for near-ground-truth poses).
    double bound = K::move_leaf(x0, x1, x2, begin, m, r, q0, q1, q2, best, lo, hi);
    const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    // One pass over every leaf's box: first the leaf nearest to the queries' centre, for every
    // query (no filter: nearly all of them need it; the padding queries past m keep their best
    // of 0, whether the scan computes them or not), then every leaf still closer to the
    // queries' box than the bound, nearest to the centre first.
    const uint32_t first =
        K::leaf_distances(tree.lo0, tree.lo1, tree.lo2, tree.hi0, tree.hi1, tree.hi2,
                          tree.padded, lo, hi, c, scratch.dist2, scratch.keys);
    bound =
        K::scan_leaf(x0, x1, x2, tree.start[first], tree.start[first + 1], q0, q1, q2, m, best);
    const uint32_t num =
        K::select_leaves(scratch.dist2, scratch.keys, tree.padded, bound, scratch.selected);
    K::sort_keys(scratch.selected, num, scratch.sorted);
    for (uint32_t i = 0; i < num; ++i) {
      const auto l = static_cast<uint32_t>(scratch.sorted[i]);
      // A leaf the bound has passed since it was selected is skipped.
      if (l == first || !(scratch.dist2[l] < bound)) continue;
      // The queries whose best could improve in leaf l, scanned together (each against every
      // point of the leaf: the same operations per pair as a query-by-query scan).
      const double leaf_lo[3] = {tree.lo0[l], tree.lo1[l], tree.lo2[l]};
      const double leaf_hi[3] = {tree.hi0[l], tree.hi1[l], tree.hi2[l]};
      double others = 0.0;
      const uint32_t count =
          K::filter(leaf_lo, leaf_hi, q0, q1, q2, best, m4, s0, s1, s2, sbest, active, &others);
      if (count == 0) continue;
      for (uint32_t k = count; k % 4 != 0; ++k) {  // padding lanes: a copy of the first query
        s0[k] = s0[0];
        s1[k] = s1[0];
        s2[k] = s2[0];
        sbest[k] = sbest[0];
      }
      const double scanned =
          K::scan_leaf(x0, x1, x2, tree.start[l], tree.start[l + 1], s0, s1, s2, count, sbest);
      for (uint32_t k = 0; k < count; ++k) best[active[k]] = sbest[k];
      bound = others > scanned ? others : scanned;
    }
    K::scatter_roots(best, m, tree.original + begin, roots);
  }
}

// The flat pass of the certified search (FlatPassSecondFn): the same leaves in the same order as
// FlatPass, each query's threshold W(b1) = wa b1 + wb in place of its best (K::scan_second keeps
// b1 and b2, the header describes them; no w array: K::filter_second computes the thresholds
// from b1), then K::camera_roots for the leaf's queries. The first leaf is scanned for every
// query (b1 = +inf before it); the seeds (each query's own point) are not kept: after the first
// leaf, W(b1) is at most about W(seed) whenever that leaf holds the own point, as it does near
// the ground truth, and a poor bound far from it.
template <typename K>
void FlatPassSecond(const FlatTree& tree, const double* xx, const uint64_t* positions,
                    const double r[12],
                    const FlatScratch& scratch, double wa, double wb, uint64_t tag,
                    const double cam[24], double* roots) {
  const uint32_t stride = tree.stride;
  double* q0 = scratch.queries;
  double* q1 = q0 + stride;
  double* q2 = q1 + stride;
  double* seed = q2 + stride;  // move_leaf's output, not used
  double* s0 = seed + stride;
  double* s1 = s0 + stride;
  double* s2 = s1 + stride;
  double* b1 = s2 + stride;
  double* b2 = b1 + stride;
  uint32_t* active = scratch.active;
  const double* x0 = tree.x0;
  const double* x1 = tree.x1;
  const double* x2 = tree.x2;
  for (uint32_t query_leaf = 0; query_leaf < tree.leaves; ++query_leaf) {
    const uint32_t begin = tree.start[query_leaf];
    const uint32_t m = tree.start[query_leaf + 1] - begin;
    const uint32_t m4 = (m + 3) & ~uint32_t{3};
    double lo[3], hi[3];
    K::move_leaf(x0, x1, x2, begin, m, r, q0, q1, q2, seed, lo, hi);
    for (uint32_t k = 0; k < m4; ++k) b1[k] = b2[k] = __builtin_inf();
    const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const uint32_t first =
        K::leaf_distances(tree.lo0, tree.lo1, tree.lo2, tree.hi0, tree.hi1, tree.hi2,
                          tree.padded, lo, hi, c, scratch.dist2, scratch.keys);
    double bound = K::scan_second(x0, x1, x2, xx, positions, tree.start[first], tree.start[first + 1],
                                  q0, q1, q2, nullptr, m, b1, b2, nullptr, wa, wb, tag);
    const uint32_t num =
        K::select_leaves(scratch.dist2, scratch.keys, tree.padded, bound, scratch.selected);
    K::sort_keys(scratch.selected, num, scratch.sorted);
    for (uint32_t i = 0; i < num; ++i) {
      const auto l = static_cast<uint32_t>(scratch.sorted[i]);
      if (l == first || !(scratch.dist2[l] < bound)) continue;
      const double leaf_lo[3] = {tree.lo0[l], tree.lo1[l], tree.lo2[l]};
      const double leaf_hi[3] = {tree.hi0[l], tree.hi1[l], tree.hi2[l]};
      double others = 0.0;
      const uint32_t count =
          K::filter_second(leaf_lo, leaf_hi, q0, q1, q2, b1, wa, wb, m, s0, s1, s2, active, &others);
      if (count == 0) continue;
      const double scanned = K::scan_second(x0, x1, x2, xx, positions, tree.start[l],
                                            tree.start[l + 1], s0, s1, s2, active, count, b1, b2,
                                            nullptr, wa, wb, tag);
      bound = others > scanned ? others : scanned;
    }
    K::camera_roots(x0, x1, x2, begin, m, b1, b2, wa, wb, tag, cam, tree.original, roots);
  }
}
