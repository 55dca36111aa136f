// MATLAB MAT files: MAT v5 (MATLAB's `save -v7` and `-v6`, scipy's savemat), compressed or not,
// through posebench's own reader (loaders/mat/mat_v5_reader.h); MAT v7.3 (HDF5) and v4 files are
// refused with a message saying how to re-save them (no YCB-Video or toolbox file is either).
// Readers read ONE named variable at a time, so a large variable nobody asks for (YCB-Video's
// `vertmap`, 480x640x3 float in every -meta.mat) is never decompressed. MatWriter
// (loaders/mat/mat_writer.h) writes MAT v5 files in the formats the loaders read.
//
// Array order is MATLAB's, column-major: element (i, j, k) of a d0 x d1 x d2 array is
// values[i + d0 * (j + d1 * k)]. Every function that takes or returns a flat array says so.
//
// Thread safety: a MatFile is used by one thread at a time; different objects may be used from
// different threads at once.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posebench {

// The MATLAB class of a variable.
enum class MatClass {
  kDouble,
  kSingle,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kChar,
  kCell,
  kStruct,
  kOther,  // sparse, function handles, objects, ...
};
// "double", "single", "uint8", "char", "cell", ...
const char* MatClassName(MatClass mat_class);

// A dimension in a shape pattern that matches any size (written "N" in messages).
inline constexpr long kAnyDim = -1;
// The most values a numeric variable may hold (2^25, 256 MB as doubles): posebench reads poses,
// boxes and camera data; the largest YCB-Video variable, `vertmap`, has 921600. A variable
// declaring more is refused before its values are converted (a 64 kB compressed file can
// inflate to 67 million bytes).
inline constexpr size_t kMaxMatValues = size_t{1} << 25;

// A real numeric variable converted to double.
struct MatArray {
  std::string name;
  MatClass mat_class = MatClass::kDouble;  // the class in the file (values are converted)
  std::vector<size_t> dims;                // as stored: rank >= 2, MATLAB drops trailing 1s
  std::vector<double> values;              // column-major, size = product of dims

  size_t numel() const { return values.size(); }
  // Size of dimension d; 1 beyond the rank (MATLAB semantics).
  size_t dim(size_t d) const { return d < dims.size() ? dims[d] : 1; }
  // Column-major element access; POSEBENCH_CHECKs the bounds.
  double At(size_t i, size_t j) const;
  double At(size_t i, size_t j, size_t k) const;
  // "3x4x2"
  std::string DimsString() const;
  // Whether the dims match `pattern` (kAnyDim matches any size). Dims beyond the array's rank
  // count as 1, so 3x4 matches {3, 4, kAnyDim}; an array with more non-1 dims than the pattern
  // does not match.
  bool Matches(std::initializer_list<long> pattern) const;
};

// "3x4xN" for {3, 4, kAnyDim}.
std::string ShapeString(std::initializer_list<long> pattern);
// "480x640x3": dimensions as messages name them.
std::string JoinDims(const std::vector<size_t>& dims);

// An open MAT file, read only. Errors are InputError naming the path and the variable.
class MatFile {
 public:
  // Throws InputError naming `path` when it does not exist or is not a readable MAT v5 file
  // (a truncated header, MAT v7.3/HDF5, MAT v4, not a MAT file: "expected a MAT v5 file (...),
  // got MAT v7.3 (HDF5, ...): re-save it in MATLAB with save(..., '-v7')"). The file is also
  // checked to be complete: every top-level element's declared size must fit in the file (only
  // the 8-byte tags are read, nothing is decompressed), so a file cut anywhere, even inside a
  // variable nobody reads (`vertmap`), is an InputError naming the variable that is cut, its
  // declared size and the file's size.
  static MatFile Open(const std::string& path);
  // The same, but nullopt when `path` does not exist or is not a regular file (any other
  // failure still throws): one open instead of a stat and an open, for readers that treat an
  // absent file as a missing frame (evaluation, Dataset::LoadFrameGtIfPresent).
  static std::optional<MatFile> OpenIfPresent(const std::string& path);
  // The same for a whole file's bytes held in memory (the stream overload: fuzzing, archives);
  // messages name `source`.
  static MatFile OpenBytes(std::string_view bytes, const std::string& source);

  MatFile(MatFile&&) noexcept;
  MatFile& operator=(MatFile&&) noexcept;
  ~MatFile();

  const std::string& path() const;

  // Whether the file has a variable `name` (reads variable headers only, never data).
  bool Has(const std::string& name);
  // Names of all variables, in file order (headers only, never data).
  std::vector<std::string> VariableNames();
  // The class of variable `name`; InputError when absent.
  MatClass ClassOf(const std::string& name);

  // Reads variable `name`, which must be a real (not complex, not sparse) numeric array of any
  // class (double, single, (u)int8..64, logical), converted to double. InputError when absent
  // (listing the variables present), of another class, or when its data is truncated/corrupt.
  MatArray ReadNumeric(const std::string& name);
  // Same, then checks the class (one of `classes`, any numeric class when empty) and the shape
  // (MatArray::Matches). Message: "<path>: variable 'poses': expected 3x4xN double, got 3x3
  // double".
  MatArray ReadNumeric(const std::string& name, std::initializer_list<long> shape,
                       std::initializer_list<MatClass> classes = {});
  // A char array: 1xL (or Lx1) gives one string; an MxL char matrix gives its M rows.
  // A cell array of char arrays gives its elements (column-major); an empty element (MATLAB's
  // [] or '') is "". Rows of a char matrix have MATLAB's trailing-space padding removed.
  // Characters are ASCII (one byte, or one UTF-16 unit, each). InputError for anything else,
  // and for any inner size its stored bytes cannot hold (checked before allocating).
  std::vector<std::string> ReadStrings(const std::string& name);
  // A single string (a 1xL char array, or a cell with one string).
  std::string ReadString(const std::string& name);

  // Names of the variables whose data was read so far (ReadNumeric, ReadStrings), in order.
  // Tests use it to show that a reader never reads a variable it does not need.
  const std::vector<std::string>& variables_read() const;

 private:
  struct Impl;
  explicit MatFile(std::unique_ptr<Impl> impl);
  // nullopt only when `absent` is given and set (the path is absent).
  static std::optional<MatFile> Open(std::unique_ptr<Impl> impl, bool* absent);
  std::unique_ptr<Impl> impl_;
};

// Throws InputError(file, "variable '<name>'", "expected <what>, got <values>") when any value
// of `array` is NaN or infinite.
void RequireFinite(const std::string& file, const MatArray& array);

}  // namespace posebench
