// Internal to metrics/model_index*.cc: the inner loops of MeanNearestDistance and
// SumPointErrors, in a portable version (SSE2, the x86-64 baseline; scalar elsewhere), an AVX2
// version and an AVX-512 version, chosen at run time.
//
// The AVX2 and AVX-512 versions live in their own translation units
// (model_index_kernels_avx2.cc, model_index_kernels_avx512.cc) compiled with their instruction
// sets and -ffp-contract=off, and this header holds only plain declarations: no Eigen, no inline
// function or template of the standard library is shared with the SSE2 translation units. (An
// inline function compiled in two kinds of TU would be emitted twice, and the linker may keep
// the wider copy for every caller: an illegal instruction on a CPU without it.)
//
// The AVX2 and AVX-512 versions of the flat pass (FlatPassFn) are one template,
// model_index_flat_pass.inc, included by both files inside their anonymous namespaces (so each
// has its own copy, compiled with its instruction set, and shares nothing with another TU).
//
// All versions do, per (query, point) pair and per lane, the same IEEE operations in the same
// order ((d0*d0 + d1*d1) + d2*d2, no fused multiply-add) and `min` does not round, so they give the
// same bits; model_index_test.cc runs them on the real models and compares them bit for bit.
#pragma once

#include <cstdint>

namespace posebench::model_index_kernels {

// Which queries of a leaf must scan a reached leaf: for k < m (m a multiple of 4; padding
// entries must have best[k] = 0 so they never qualify), lower_k = squared distance from query k
// (q0[k], q1[k], q2[k]) to the box [lo, hi] (a lower bound of its squared distance to every
// point in the box). The queries with lower_k < best[k] are copied, in order, to s0, s1, s2,
// sbest and their k to active; returns their count. Those five arrays hold m entries; the entries
// past the count may be overwritten (the AVX2 version stores four at a time). *others_max = the
// largest best[k] of the other queries (0 when none).
using FilterFn = uint32_t (*)(const double lo[3], const double hi[3], const double* q0,
                              const double* q1, const double* q2, const double* best, uint32_t m,
                              double* s0, double* s1, double* s2, double* sbest, uint32_t* active,
                              double* others_max);

// For each of the `count` queries (c0[i], c1[i], c2[i]):
//   best[i] = min(best[i], min over j in [begin, end) of the squared distance to x_j).
// The arrays c0, c1, c2, best hold `count` entries rounded up to a multiple of 4 (the caller
// fills the padding lanes with copies of query 0, or with a best of 0; a version may compute
// them or leave them alone: the vector ones take the last few queries one at a time, several
// points a lane, when that is fewer vector steps). Returns the largest new best[i] over the
// `count` queries (the caller's bound: a max without a branch in the caller's loop). x0, x1, x2
// must be readable up to end + 3 (the AVX2 version loads a leaf's last points four at a time;
// the lanes past end do not count).
using ScanLeafFn = double (*)(const double* x0, const double* x1, const double* x2, uint32_t begin,
                              uint32_t end, const double* c0, const double* c1, const double* c2,
                              uint32_t count, double* best);

// The flat pass over every leaf box, in two steps (inside FlatPassFn).
// LeafDistances: for the nl boxes [lo_l, hi_l] (coordinate arrays lo0..hi2 of nl entries, nl a
// multiple of 4; a padding box has lo = +inf, hi = -inf), d[l] = the squared distance between
// box l and the queries' box [qlo, qhi] (a lower bound for every pair of a query and a point of
// leaf l), and keys[l] = (bits of (float)e_l) << 32 | l, e_l = the squared distance from the
// queries' centre c to box l: a visiting order (the bits of a non-negative float order as
// integers). Returns the l of the smallest key.
// SelectLeaves: the keys[l] with d[l] < bound, in increasing l, to out; returns their count (out
// holds nl entries; the AVX2 version stores four at a time).

// The queries of a leaf and their seeds: for k < m, with p = (x0, x1, x2)[begin + k],
//   q_i[k] = ((r[3i] p0 + r[3i+1] p1) + r[3i+2] p2) + r[9+i]   (R p + t, R row-major, t = r[9..11])
//   best[k] = (d0 d0 + d1 d1) + d2 d2, d = q[k] - p                 (the point itself, a candidate)
// and best[k] = 0 for m <= k < m rounded up to 4 (padding: never scans a leaf; its q values are
// finite but otherwise unspecified). lo, hi = the box of the m queries. Returns the largest
// best[k]. The x arrays must be readable up to begin + m rounded up to 4.
using MoveLeafFn = double (*)(const double* x0, const double* x1, const double* x2, uint32_t begin,
                              uint32_t m, const double r[12], double* q0, double* q1, double* q2,
                              double* best, double lo[3], double hi[3]);

// The per-point errors of ComputePoseErrors, for the n points p = (p0, p1, p2)[k] (arrays
// readable up to n rounded up to 4), with E p and G p computed as q in MoveLeafFn (est, gt:
// R row-major, then t) except their third coordinate, ((r6 p0 + (r7 p1 + r8 p2)) + t2) (the
// order of Eigen's product in this build, so ADD keeps its bits), and camera = (fx, fy, cx, cy):
//   add_sum  = sum over k, in order, of sqrt((d0 d0 + d1 d1) + d2 d2), d = E p - G p
//   proj_sum = sum over k, in order, of sqrt(du du + dv dv), (u, v) = ((fx x) / z + cx,
//              (fy y) / z + cy) of E p minus that of G p
using PointErrorsFn = void (*)(const double* p0, const double* p1, const double* p2, uint32_t n,
                               const double est[12], const double gt[12], const double camera[4],
                               double* add_sum, double* proj_sum);

// roots[index[k]] = the square root of best[k] for k < m (correctly rounded, so every version
// gives the same bits; the vector ones take the roots several at a time).
using ScatterRootsFn = void (*)(const double* best, uint32_t m, const uint32_t* index,
                                double* roots);

// The flat pass's n candidate keys (distinct, below 2^63: see LeafDistances), in increasing
// order, to out. The vector versions count each key's place (its rank: how many keys are
// smaller) with vector compares up to 64 keys and use SortKeysByInsertion beyond; the portable
// kernels, which never take the flat pass, are SortKeysByInsertion. Distinct keys have one
// order, so every version gives the same.
using SortKeysFn = void (*)(const uint64_t* keys, uint32_t n, uint64_t* out);
void SortKeysByInsertion(const uint64_t* keys, uint32_t n, uint64_t* out);

// A tree of few leaves, as FlatPassFn reads it: the points in leaf order (x0, x1, x2, readable up
// to 3 past the last leaf's end), `leaves` ranges [start[l], start[l + 1]) that tile
// them, of at most `stride` points each (stride a multiple of 4), the leaves' boxes as coordinate
// arrays of `padded` entries (leaves rounded up to 4; a padding box has lo = +inf, hi = -inf), and
// original[j] = the index in the model's points of the point at leaf position j.
struct FlatTree {
  const double* x0;
  const double* x1;
  const double* x2;
  const uint32_t* start;  // leaves + 1 entries
  const double* lo0;
  const double* lo1;
  const double* lo2;
  const double* hi0;
  const double* hi1;
  const double* hi2;
  const uint32_t* original;
  uint32_t leaves;
  uint32_t padded;
  uint32_t stride;
};
// One thread's scratch for FlatPassFn: `queries` holds 8 stride doubles, `active` stride entries,
// `dist2`, `keys`, `selected` and `sorted` padded entries each.
struct FlatScratch {
  double* queries;
  uint32_t* active;
  double* dist2;
  uint64_t* keys;
  uint64_t* selected;
  uint64_t* sorted;
};
// MeanNearestDistance on a tree of few leaves: for each leaf, its points moved by r (row-major R,
// then t) are the queries, seeded with their own point (MoveLeafFn); the leaf nearest to the
// queries' centre is scanned for all of them, then every leaf still closer to the queries' box
// than the bound (the largest best of the queries), nearest to the centre first (LeafDistances,
// SelectLeaves, SortKeysFn; one that the bound has passed meanwhile is skipped), each for the
// queries FilterFn keeps (ScanLeafFn); then roots[original[j]] = the square root of each query's
// best (ScatterRootsFn). The same leaves are reached for the same queries as by the walk of the
// tree, so every query gets its exact nearest squared distance. One call per pose: the kernels
// it runs are inlined into it (model_index_flat_pass.inc).
using FlatPassFn = void (*)(const FlatTree& tree, const double r[12], const FlatScratch& scratch,
                            double* roots);

// The certified search of MeanNearestDistance(gt, est) for an estimate's rotation R that is
// orthonormal only to a tolerance (float32 matrices: docs/metrics.md, "ADD-S with rotations as
// stored"). It searches in the model frame like the kernels above, but a query k keeps, as
// tagged squared distances, its nearest b1[k] and its second nearest b2[k] (+inf while none),
// and a threshold
//   w[k] = min(W(seed), W(b1[k])),  W(b) = wa b + wb,
// seed = the squared distance to its own point, and W, a line without a square root, bounding
// the caller's widened squared radius (rho sqrt(b) + mu)^2 from above for every b >= 0 even as
// rounded (every version may round it its own way: it is only a bound; the caller chooses wa, wb:
// model_index_certified.cc): a point whose squared distance is at least w[k]
// cannot be nearer than b1's point in the camera frame, so a leaf is scanned for a query only
// when its box is closer than w[k] (FilterFn with w for best). At the end b2[k] >= w[k]
// certifies that b1's point is the only candidate; otherwise the caller searches that query
// exactly. A tagged distance is the squared distance (the portable version: (d0 d0 + d1 d1) + d2
// d2; the vector ones: (|x|^2 + |c|^2) - 2 x.c, xx[j] = |x_j|^2, with fused multiply-adds, four
// operations a pair, off by at most 13 2^-53 (|x|^2 + |c|^2), which the caller's wb allows for:
// the bits of these distances need not match any other path, only their bounds) with its low
// mantissa bits, `tag` (a mask 2^k - 1 covering every leaf position), replaced by the point's
// leaf position:
// distinct points never tie, the bits of b1 name its point, and the value moves by less than
// (tag + 1) 2^-52 relative, which the caller's rho allows for.
//
// ScanSecond: for i < count, the query (c0[i], c1[i], c2[i]) against the points [begin, end)
// (positions[j] = j and xx[j] = |x_j|^2, readable up to end + 7) updates b1, b2 and w at active[i]
// (the arrays of the leaf's queries; c0, c1, c2 and active hold count entries and are readable up
// to count rounded up to 4, the entries past count unspecified: a version must not store for them;
// active = nullptr: query i is entry i, read and stored in place). w = nullptr: no w kept (the flat
// pass, whose filter computes W(b1[k]) from b1); then the result is the largest W(b1) instead.
// Returns the largest new w over the count queries.
using ScanSecondFn = double (*)(const double* x0, const double* x1, const double* x2,
                                const double* xx, const uint64_t* positions, uint32_t begin,
                                uint32_t end, const double* c0, const double* c1, const double* c2,
                                const uint32_t* active, uint32_t count, double* b1, double* b2,
                                double* w, double wa, double wb, uint64_t tag);
// The flat pass of the certified search: as FlatPassFn with r = R_e^-1 composed with the ground
// truth, scratch.queries holding 10 stride doubles, xx and positions as for ScanSecondFn, the
// thresholds W(b1) (no w array: its filter computes them from b1; no seeds), and for each point p
// of the model, by its index i in points(): where b2 >= W(b1), roots[i] = its camera-frame distance
// to the certified point q, ||(R_g p + t_g) - (R_e q + t_e)||, in the operations of the Eigen
// formulas of MeanNearestDistanceCameraBruteForce (rows 0 and 1 of a product left to right, row 2
// as a0 + (a1 + a2), then + t, as in PointErrorsFn; the squared norm as (d0 d0 + d1 d1) + d2 d2; no
// fused multiply-add), so its bits; elsewhere roots[i] = -1. cam = (R_g, t_g, R_e, t_e), each
// rotation row-major.
using FlatPassSecondFn = void (*)(const FlatTree& tree, const double* xx, const uint64_t* positions,
                                  const double r[12], const FlatScratch& scratch, double wa,
                                  double wb, uint64_t tag, const double cam[24], double* roots);

struct Kernels {
  const char* name;  // "avx512", "avx2", "sse2" or "scalar"
  // MeanNearestDistance's pass on trees of few leaves; nullptr: it walks the tree (with filter,
  // scan_leaf, move_leaf and scatter_roots). Both visit leaves until no query can improve, so the
  // result is the same; the portable kernels walk (measured faster with SSE2's two lanes).
  FlatPassFn flat_pass;
  FilterFn filter;
  ScanLeafFn scan_leaf;
  MoveLeafFn move_leaf;
  PointErrorsFn point_errors;
  ScatterRootsFn scatter_roots;
  SortKeysFn sort_keys;  // run inside flat_pass; in the table for its test
  // The certified search (above): its flat pass (nullptr: the walk with filter, move_leaf and
  // scan_second) and its scan.
  FlatPassSecondFn flat_pass_second;
  ScanSecondFn scan_second;
};

// The portable kernels ("sse2" on x86-64, "scalar" elsewhere).
const Kernels& PortableKernels();
// The AVX2 kernels; only call them when Avx2Supported().
const Kernels& Avx2Kernels();
// Whether this CPU runs the AVX2 kernels (__builtin_cpu_supports("avx2") && ("fma")) and this
// build has them (x86-64 with GCC or Clang).
bool Avx2Supported();
// The AVX-512 kernels (eight doubles a lane); only call them when Avx512Supported().
const Kernels& Avx512Kernels();
// Whether this CPU and its operating system run the AVX-512 kernels (AVX2 and FMA, and
// __builtin_cpu_supports("avx512f") && ("avx512vl"), which also checks that the OS saves the
// 512-bit registers) and this build has them.
bool Avx512Supported();

}  // namespace posebench::model_index_kernels
