// DepthRenderer's loop over the faces (metrics/depth_render_kernels.h), included inside an
// anonymous namespace by each kernel translation unit after it defines
//   bool SampleRow(float* row, int width, int xa, int xb, double w0, double w1, double b0,
//                  double b1, const double iz[3], double depth_scale, bool spans, int* first,
//                  int* last);
// the samples x = xa .. xb of one row: sample xa has the barycentric weights w0, w1, each next
// sample the previous ones plus b0, b1 (one addition each, in sequence), w2 = 1 - w0 - w1; a
// sample is inside when no weight is below kEps (a NaN weight counts as inside), and its depth
// depth_scale / (w0 iz0 + w1 iz1 + w2 iz2), rounded to float, is kept where the pixel is empty
// (0) or farther. It returns whether a sample was inside, and the first and last such x. And
//   bool DrawNarrow(float* depth, int width, int x_lo, int x_hi, int y_lo, int y_hi, double a0,
//                   double b0, double e0, double a1, double b1, double e1, const double iz[3],
//                   double depth_scale, int written[4]);
// which may draw a whole triangle at most four samples wide (x_hi - x_lo <= 3; the row y's
// weights at sample x_lo are a + e y + b x_lo) with the same operations per sample as SampleRow,
// setting written = {x1, y1, x2, y2} of its samples inside (left as they are when none); it
// returns false when it did not (the rows are then drawn one by one).
// The including file also defines kEps (-1e-9: edges inclusive). Plain C++ only (no std::min:
// see the header).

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

long DrawFaces(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
               double back_sign, double depth_scale, float* depth, int width, int height,
               int bounds[4]) {
  const int max_x = width - 1, max_y = height - 1;
  for (size_t face = 0; face < n_faces; ++face) {
    const int* f = faces + 3 * face;
    if (f[0] < 0 || f[1] < 0 || f[2] < 0 || f[0] >= n_vertices || f[1] >= n_vertices ||
        f[2] >= n_vertices) {
      return static_cast<long>(face);
    }
    const ProjectedVertex& q0 = verts[f[0]];
    const ProjectedVertex& q1 = verts[f[1]];
    const ProjectedVertex& q2 = verts[f[2]];
    if (!(q0.iz > 0 && q1.iz > 0 && q2.iz > 0)) continue;
    // The integer samples inside the triangle's bounds, clipped to the image; most triangles of
    // a fine mesh hold none or a few.
    const int x_lo = MaxInt(0, MinInt(MinInt(q0.cu, q1.cu), q2.cu));
    const int x_hi = MinInt(max_x, MaxInt(MaxInt(q0.fu, q1.fu), q2.fu));
    if (x_lo > x_hi) continue;
    const int y_lo = MaxInt(0, MinInt(MinInt(q0.cv, q1.cv), q2.cv));
    const int y_hi = MinInt(max_y, MaxInt(MaxInt(q0.fv, q1.fv), q2.fv));
    if (y_lo > y_hi) continue;
    const double area = (q1.u - q0.u) * (q2.v - q0.v) - (q1.v - q0.v) * (q2.u - q0.u);
    if (!(__builtin_fabs(area) >= 1e-12)) continue;  // degenerate (or not finite)
    if (back_sign * area > 0) continue;              // facing away, on a closed surface
    // Barycentric weights as edge functions over the signed area, written as a + b x + e y;
    // 1/z is affine in them (perspective-correct interpolation).
    const double inv_area = 1.0 / area;
    const double a0 = (q1.u * q2.v - q2.u * q1.v) * inv_area;
    const double b0 = (q1.v - q2.v) * inv_area;
    const double e0 = (q2.u - q1.u) * inv_area;
    const double a1 = (q2.u * q0.v - q0.u * q2.v) * inv_area;
    const double b1 = (q2.v - q0.v) * inv_area;
    const double e1 = (q0.u - q2.u) * inv_area;
    // Wide triangles: each row's span from the weights (w = c + slope x >= kEps bounds x on one
    // side), with one pixel of slack; narrow ones test every sample of the bounds.
    const bool spans = x_hi - x_lo > 3;
    const double slopes[3] = {b0, b1, -b0 - b1};
    double inv_slopes[3] = {0, 0, 0};
    if (spans) {
      for (int k = 0; k < 3; ++k) inv_slopes[k] = slopes[k] != 0 ? 1.0 / slopes[k] : 0.0;
    }
    const double iz[3] = {q0.iz, q1.iz, q2.iz};
    int written[4] = {width, height, -1, -1};  // the pixels written, bounds
    // A narrow triangle whole, where the version can; else (and a wide one) row by row.
    const bool drawn = !spans && DrawNarrow(depth, width, x_lo, x_hi, y_lo, y_hi, a0, b0, e0, a1,
                                            b1, e1, iz, depth_scale, written);
    int &tx1 = written[0], &ty1 = written[1], &tx2 = written[2], &ty2 = written[3];
    for (int y = drawn ? y_hi + 1 : y_lo; y <= y_hi; ++y) {
      const double c0w = a0 + e0 * y, c1w = a1 + e1 * y;
      int xa = x_lo, xb = x_hi;
      if (spans) {
        const double cs[3] = {c0w, c1w, 1.0 - c0w - c1w};
        double lo = x_lo, hi = x_hi;
        for (int k = 0; k < 3; ++k) {
          if (slopes[k] > 0) {
            lo = MaxDouble(lo, (kEps - cs[k]) * inv_slopes[k]);
          } else if (slopes[k] < 0) {
            hi = MinDouble(hi, (kEps - cs[k]) * inv_slopes[k]);
          } else if (cs[k] < kEps) {
            hi = lo - 3;
          }
        }
        if (hi < lo - 2) continue;
        // Here lo is in [x_lo, x_hi + 2] and hi in [x_lo - 2, x_hi].
        xa = MaxInt(x_lo, FloorSmall(lo) - 1);
        xb = MinInt(x_hi, CeilSmall(hi) + 1);
      }
      float* row = depth + static_cast<size_t>(y) * static_cast<size_t>(width);
      int first = 0, last = 0;
      // The weights at (xa, y), then one step in x at a time.
      const bool any = SampleRow(row, width, xa, xb, c0w + b0 * xa, c1w + b1 * xa, b0, b1, iz,
                                 depth_scale, spans, &first, &last);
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
  return -1;
}
