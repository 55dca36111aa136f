// Internal to loaders/mat_file.cc: a direct reader of MAT v5 files (the format MATLAB's
// `save -v7` and scipy's savemat write, and every YCB-Video file), for the one thing evaluation
// does thousands of times: list the variables and read a few real numeric ones.
//
// Why not matio for this: matio re-scans the file from its start for every variable asked for,
// through stdio with a seek (and a refill of its buffer) per variable header, so reading the four
// variables of a -meta.mat cost about 90 lseek and 50 read system calls (strace, evaluate_bench);
// loading was dominated by them (docs/performance.md, "Where the loading time goes"). This reader
// opens the file once, reads each top-level element's tag and array header with one pread
// (inflating only the first bytes of a compressed element, never its data), and reads a
// variable with one pread and one inflate. matio still reads everything else (char and cell
// arrays, MAT v4 and v7.3 files) through MatFile.
//
// Format: "MAT-File Format", The MathWorks (matfile_format.pdf): a 128-byte header (bytes
// 126-127 'IM' for little-endian files), then elements of an 8-byte tag (type, byte count) and
// data padded to 8 bytes; miCOMPRESSED (15) elements hold one zlib-compressed miMATRIX (14)
// and are not padded. A miMATRIX holds sub-elements: array flags, dimensions, name, real part,
// (imaginary part). A sub-element of at most 4 bytes may use the "small data element" format.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "loaders/mat_file.h"

namespace posebench::mat_v5 {

struct Variable {
  std::string name;
  MatClass mat_class = MatClass::kOther;
  bool is_complex = false;
  std::vector<size_t> dims;  // rank >= 2
  uint64_t offset = 0;       // of the element's tag in the file
  uint32_t type = 0;         // 14 (miMATRIX) or 15 (miCOMPRESSED)
  uint32_t nbytes = 0;       // the tag's byte count
};

class File {
 public:
  // nullptr when `path` is not a MAT v5 file (too short, another version: v4 or v7.3/HDF5); the
  // caller then uses matio. InputError naming `path` when it cannot be opened, when any top-level
  // element's declared size runs past the end of the file (a truncated file, naming the variable
  // that is cut), or when a variable's header is corrupt.
  // A File is used by one thread at a time (its reads share a read-ahead buffer).
  static std::unique_ptr<File> Open(const std::string& path) { return Open(path, path); }
  // Opens `open_path`, naming `path` in messages (MatFile::OpenBytes' memory file).
  static std::unique_ptr<File> Open(const std::string& open_path, const std::string& path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::vector<Variable>& variables() const { return variables_; }
  // nullptr when absent.
  const Variable* Find(const std::string& name) const;

  // The real part of a numeric variable (any stored data type), converted to double,
  // column-major, numel values. InputError naming the file and the variable when its data is
  // corrupt or its size does not match its dimensions.
  std::vector<double> ReadReal(const Variable& variable) const;

 private:
  File() = default;
  std::vector<uint8_t> ReadBytes(uint64_t offset, size_t n) const;  // short at end of file
  // The last bytes read ahead by ReadBytes (so a File is used by one thread at a time).
  mutable std::vector<uint8_t> window_;
  mutable uint64_t window_offset_ = 0;
  std::string path_;
  int fd_ = -1;
  bool swap_ = false;  // big-endian file
  uint64_t size_ = 0;
  std::vector<Variable> variables_;
};

}  // namespace posebench::mat_v5
