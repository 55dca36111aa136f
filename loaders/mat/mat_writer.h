// MatWriter: MAT v5 files written by posebench (the synthetic dataset's, tests' inputs), read by
// MatFile (loaders/mat/mat_file.h), MATLAB and scipy alike. Array order is MATLAB's,
// column-major (mat_file.h). Thread safety: a MatWriter is used by one thread at a time;
// different objects may be used from different threads at once.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "loaders/mat/mat_file.h"

namespace posebench {

enum class MatCompression { kNone, kZlib };

// Writes a MAT v5 file (as MATLAB's `save -v7` / scipy's savemat: what every YCB-Video tool
// reads; the layout: loaders/mat/mat_writer.cc). The file is written to "<path>.tmp-<pid>" and
// renamed onto `path` by Close(), so a failed or abandoned write never leaves half a file. Missing
// parent folders are created.
//
// Every Write* takes the values in column-major (MATLAB) order and the dims (rank >= 1; rank 1
// {n} is stored as 1 x n, MATLAB's row vector). values.size() must equal the product of dims
// (POSEBENCH_CHECK: a program error, not a data error). Variable names must be valid MATLAB
// identifiers and unique within the file (checked).
//
// Example, a 2x3 double matrix [1 2 3; 4 5 6]:
//   MatWriter out = MatWriter::Create("a.mat", MatCompression::kZlib);
//   out.WriteDouble("m", std::vector<double>{1, 4, 2, 5, 3, 6}, {2, 3});
//   out.Close();
class MatWriter {
 public:
  // Throws InputError naming `path` when the file cannot be created.
  static MatWriter Create(const std::string& path,
                          MatCompression compression = MatCompression::kNone);

  MatWriter(MatWriter&&) noexcept;
  MatWriter& operator=(MatWriter&&) noexcept;
  // Without Close(), the temporary file is removed and `path` is untouched.
  ~MatWriter();

  void WriteDouble(const std::string& name, std::span<const double> column_major,
                   std::vector<size_t> dims);
  void WriteSingle(const std::string& name, std::span<const float> column_major,
                   std::vector<size_t> dims);
  void WriteInt32(const std::string& name, std::span<const int32_t> column_major,
                  std::vector<size_t> dims);
  void WriteUint8(const std::string& name, std::span<const uint8_t> column_major,
                  std::vector<size_t> dims);
  void WriteUint16(const std::string& name, std::span<const uint16_t> column_major,
                   std::vector<size_t> dims);
  // Converts `column_major` doubles to `mat_class` (kDouble, kSingle, kInt32, kUint8, kUint16)
  // and writes them; integer classes round to nearest and POSEBENCH_CHECK the range.
  void WriteNumeric(const std::string& name, MatClass mat_class,
                    std::span<const double> column_major, std::vector<size_t> dims);
  // A 1 x L char array (ASCII).
  void WriteString(const std::string& name, std::string_view text);
  // A cell array of 1 x L char arrays with dims `dims` (default 1 x n), elements column-major.
  void WriteStringCell(const std::string& name, const std::vector<std::string>& texts,
                       std::vector<size_t> dims = {});

  // Finishes the file and renames it onto the target path; InputError when that fails.
  void Close();
  const std::string& path() const;

 private:
  struct Impl;
  explicit MatWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace posebench
