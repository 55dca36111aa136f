// DepthRenderer's loop over the faces (metrics/depth_render_kernels.h), included inside an
// anonymous namespace by each kernel translation unit, which defines kEps (-1e-9: edges
// inclusive) before it and the three functions declared below after it. Plain C++ only (no
// std::min: see the header).

inline int MinInt(int a, int b) { return a < b ? a : b; }
inline int MaxInt(int a, int b) { return a > b ? a : b; }
inline double MinDouble(double a, double b) { return b < a ? b : a; }
inline double MaxDouble(double a, double b) { return a < b ? b : a; }
// floor and ceil of a value well inside the int range, through the integer conversion (which
// truncates): the same integers, without the library call of an SSE2 build.
inline int FloorSmall(double x) {
  const int t = static_cast<int>(x);
  return t - (t > x);
}
inline int CeilSmall(double x) {
  const int t = static_cast<int>(x);
  return t + (t < x);
}

// A triangle set up for drawing: the samples of its bounds [x_lo, x_hi] x [y_lo, y_hi] (in the
// image), its barycentric weights w_k = a_k + b_k x + e_k y (k = 0, 1; w2 = 1 - w0 - w1), the
// inverse depths of its vertices, and, when wide (spans), the slopes of its weights in x and
// their inverses (0 for a zero slope).
struct Triangle {
  int x_lo, x_hi, y_lo, y_hi;
  double a0, b0, e0, a1, b1, e1;
  double iz[3];
  bool spans;
  double slopes[3], inv_slopes[3];
};

// Row y's samples to test, xa .. xb, and its weights at sample xa (c + b xa, c = a + e y);
// false when the row holds none. A narrow triangle tests its whole bounds; a wide one the span
// where every weight can reach kEps (w = c + slope x >= kEps bounds x on one side), with one
// pixel of slack.
inline bool RowSpan(const Triangle& t, int y, int* xa, int* xb, double* w0, double* w1) {
  const double c0w = t.a0 + t.e0 * y, c1w = t.a1 + t.e1 * y;
  *xa = t.x_lo;
  *xb = t.x_hi;
  if (t.spans) {
    const double cs[3] = {c0w, c1w, 1.0 - c0w - c1w};
    double lo = t.x_lo, hi = t.x_hi;
    for (int k = 0; k < 3; ++k) {
      if (t.slopes[k] > 0) {
        lo = MaxDouble(lo, (kEps - cs[k]) * t.inv_slopes[k]);
      } else if (t.slopes[k] < 0) {
        hi = MinDouble(hi, (kEps - cs[k]) * t.inv_slopes[k]);
      } else if (cs[k] < kEps) {
        hi = -__builtin_inf();  // no sample of the row (lo - 3 would equal lo past 2^53)
      }
    }
    if (hi < lo - 2) return false;
    // Here lo is in [x_lo, x_hi + 2] and hi in [x_lo - 2, x_hi].
    *xa = MaxInt(t.x_lo, FloorSmall(lo) - 1);
    *xb = MinInt(t.x_hi, CeilSmall(hi) + 1);
  }
  *w0 = c0w + t.b0 * *xa;
  *w1 = c1w + t.b1 * *xa;
  return true;
}

// The samples x = xa .. xb of one row: sample xa has the weights w0, w1 (RowSpan), each next
// sample the previous ones plus b0, b1 (one addition each, in sequence), w2 = 1 - w0 - w1; a
// sample is inside when no weight is below kEps (a NaN weight counts as inside), and its depth
// depth_scale / (w0 iz0 + w1 iz1 + w2 iz2), rounded to float, is kept where the pixel is empty
// (0) or farther. Returns whether a sample was inside, and the first and last such x.
bool SampleRow(float* row, int width, int xa, int xb, double w0, double w1, const Triangle& t,
               double depth_scale, int* first, int* last);
// May draw the whole triangle, every sample with the operations of RowSpan and SampleRow in
// their order, widening written = {x1, y1, x2, y2} to the samples inside; false when it did not
// (then its rows are drawn one by one with SampleRow).
bool DrawWhole(const Triangle& t, float* depth, int width, double depth_scale, int written[4]);

// Draws a set-up triangle (DrawFaces: bounds, weights, 1/z, spans) in order: its slopes, then
// the whole triangle where the version can, else row by row; widens bounds by the samples inside.
inline void DrawTriangle(Triangle& t, float* depth, int width, double depth_scale, int bounds[4]) {
  t.slopes[0] = t.b0, t.slopes[1] = t.b1, t.slopes[2] = -t.b0 - t.b1;
  t.inv_slopes[0] = t.inv_slopes[1] = t.inv_slopes[2] = 0.0;
  if (t.spans) {
    for (int k = 0; k < 3; ++k) t.inv_slopes[k] = t.slopes[k] != 0 ? 1.0 / t.slopes[k] : 0.0;
  }
  int written[4] = {width, 1 << 30, -1, -1};  // the pixels written, bounds
  int &tx1 = written[0], &ty1 = written[1], &tx2 = written[2], &ty2 = written[3];
  const bool drawn = DrawWhole(t, depth, width, depth_scale, written);
  for (int y = drawn ? t.y_hi + 1 : t.y_lo; y <= t.y_hi; ++y) {
    int xa, xb;
    double w0, w1;
    if (!RowSpan(t, y, &xa, &xb, &w0, &w1)) continue;
    float* row = depth + static_cast<size_t>(y) * static_cast<size_t>(width);
    int first = 0, last = 0;
    const bool any = SampleRow(row, width, xa, xb, w0, w1, t, depth_scale, &first, &last);
    // Without branches (whether a row of a small triangle holds a sample is unpredictable).
    tx1 = any ? MinInt(tx1, first) : tx1;
    tx2 = any ? MaxInt(tx2, last) : tx2;
    ty1 = any ? MinInt(ty1, y) : ty1;
    ty2 = any ? y : ty2;
  }
  if (ty2 >= 0) {
    if (bounds[2] < bounds[0]) {
      bounds[0] = tx1, bounds[1] = ty1, bounds[2] = tx2, bounds[3] = ty2;
    } else {
      bounds[0] = MinInt(bounds[0], tx1);
      bounds[1] = MinInt(bounds[1], ty1);
      bounds[2] = MaxInt(bounds[2], tx2);
      bounds[3] = MaxInt(bounds[3], ty2);
    }
  }
}

// A face's bounds: the integer samples inside its vertices' bounds, clipped to the image (most
// triangles of a fine mesh hold none or a few), into t, and its signed area (twice the area, in
// samples); false when it draws nothing: a vertex behind the camera, no sample in the bounds, or
// degenerate.
inline bool SetUpBounds(const ProjectedVertex& q0, const ProjectedVertex& q1,
                        const ProjectedVertex& q2, int max_x, int max_y, Triangle* t,
                        double* area) {
  if (!(q0.iz > 0 && q1.iz > 0 && q2.iz > 0)) return false;
  t->x_lo = MaxInt(0, MinInt(MinInt(q0.cu, q1.cu), q2.cu));
  t->x_hi = MinInt(max_x, MaxInt(MaxInt(q0.fu, q1.fu), q2.fu));
  if (t->x_lo > t->x_hi) return false;
  t->y_lo = MaxInt(0, MinInt(MinInt(q0.cv, q1.cv), q2.cv));
  t->y_hi = MinInt(max_y, MaxInt(MaxInt(q0.fv, q1.fv), q2.fv));
  if (t->y_lo > t->y_hi) return false;
  *area = (q1.u - q0.u) * (q2.v - q0.v) - (q1.v - q0.v) * (q2.u - q0.u);
  return __builtin_fabs(*area) >= 1e-12;  // else degenerate (or not finite)
}

// The rest of a face's set-up: barycentric weights as edge functions over the signed area,
// written as a + b x + e y (1/z is affine in them: perspective-correct interpolation), 1/z at the
// vertices, and whether the triangle is wide (each row's span from the weights; a narrow one tests
// every sample of its bounds).
inline void SetUpWeights(const ProjectedVertex& q0, const ProjectedVertex& q1,
                         const ProjectedVertex& q2, double area, Triangle* t) {
  const double inv_area = 1.0 / area;
  t->a0 = (q1.u * q2.v - q2.u * q1.v) * inv_area;
  t->b0 = (q1.v - q2.v) * inv_area;
  t->e0 = (q2.u - q1.u) * inv_area;
  t->a1 = (q2.u * q0.v - q0.u * q2.v) * inv_area;
  t->b1 = (q2.v - q0.v) * inv_area;
  t->e1 = (q0.u - q2.u) * inv_area;
  t->iz[0] = q0.iz, t->iz[1] = q1.iz, t->iz[2] = q2.iz;
  t->spans = t->x_hi - t->x_lo > 3;
}

// The loop over faces first .. n_faces - 1. `deferred` (a type each translation unit defines
// after this file) may take a face to draw later, out of the faces' order, where the version has
// shown that the order cannot change the image (Deferred in the AVX2 version): Take a set-up
// narrow triangle; its Finish draws what it took and widens bounds, before a return.
template <typename Deferred>
long DrawFacesFrom(size_t first, const ProjectedVertex* verts, int n_vertices, const int* faces,
                   size_t n_faces, double back_sign, double depth_scale, float* depth, int width,
                   int height, int bounds[4], Deferred& deferred) {
  const int max_x = width - 1, max_y = height - 1;
  for (size_t face = first; face < n_faces; ++face) {
    const int* f = faces + 3 * face;
    if (f[0] < 0 || f[1] < 0 || f[2] < 0 || f[0] >= n_vertices || f[1] >= n_vertices ||
        f[2] >= n_vertices) {
      deferred.Finish(bounds);  // the faces before it are drawn
      return static_cast<long>(face);
    }
    const ProjectedVertex& q0 = verts[f[0]];
    const ProjectedVertex& q1 = verts[f[1]];
    const ProjectedVertex& q2 = verts[f[2]];
    Triangle t;
    double area;
    if (!SetUpBounds(q0, q1, q2, max_x, max_y, &t, &area)) continue;
    if (back_sign * area > 0) continue;  // facing away, on a closed surface
    SetUpWeights(q0, q1, q2, area, &t);
    if (deferred.Take(t, face)) continue;
    DrawTriangle(t, depth, width, depth_scale, bounds);
  }
  deferred.Finish(bounds);
  return -1;
}
