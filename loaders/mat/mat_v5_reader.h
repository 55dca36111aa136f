// Internal to loaders/mat/mat_file.cc: posebench's reader of MAT v5 files (the format MATLAB's
// `save -v7` and `-v6` and scipy's savemat write, and every YCB-Video file), the only MAT reader:
// list the variables and read real numeric ones, char arrays and cell arrays of strings
// (loaders/mat/mat_v5_strings.cc). Other versions are refused: MAT v7.3 is HDF5 and MAT v4 is
// written only by `save -v4`; no YCB-Video or toolbox file is either (docs/performance.md, "MAT
// reading: one reader").
//
// Why not matio: matio re-scans the file from its start for every variable asked for, through
// stdio with a seek (and a refill of its buffer) per variable header, so reading the four
// variables of a -meta.mat cost about 90 lseek and 50 read system calls (strace, evaluate_bench);
// loading was dominated by them (docs/performance.md, "Where the loading time goes"). This reader
// opens the file once, reads each top-level element's tag and array header with one pread
// (inflating only the first bytes of a compressed element, never its data), and reads a
// variable with one pread and one inflate. matio's cell reader also allocated from inner
// headers it had not checked against their bytes (docs/reliability.md, the fuzz findings), and
// linking it loads HDF5 and 30 more shared libraries into every process.
//
// The format: loaders/mat/mat_v5_format.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "loaders/mat/mat_v5_format.h"

namespace posebench::mat_v5 {

class File {
 public:
  // InputError naming `path` when it cannot be opened, when it is not a MAT v5 file (empty, cut
  // inside its 128-byte header, MAT v7.3/HDF5, MAT v4, another version, not a MAT file: the
  // message says which, and how to re-save it), when any top-level element's declared size runs
  // past the end of the file (a truncated file, naming the variable that is cut), or when a
  // variable's header is corrupt. A File is used by one thread at a time (its reads share a
  // read-ahead buffer).
  // The file is opened with one open and one fstat (no stat of the path first: evaluation opens
  // two files a frame, and every system call costs). A path that does not exist, loops or is
  // not a regular file (a folder, a FIFO: opened without blocking) is an InputError "cannot open
  // file (it does not exist or is not a regular file)", or, when `absent` is given, sets *absent
  // and returns nullptr (MatFile::OpenIfPresent); never nullptr otherwise.
  static std::unique_ptr<File> Open(const std::string& path, bool* absent = nullptr);
  // The same for a whole file's bytes (copied), naming `source` in messages (MatFile::OpenBytes).
  static std::unique_ptr<File> OpenBytes(std::string_view bytes, const std::string& source);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::string& path() const { return path_; }  // named in every message
  const std::vector<Variable>& variables() const { return variables_; }
  // nullptr when absent.
  const Variable* Find(const std::string& name) const;

  // The real part of a numeric variable (any stored data type), converted to double,
  // column-major, numel values. InputError naming the file and the variable when its data is
  // corrupt or its size does not match its dimensions.
  std::vector<double> ReadReal(const Variable& variable) const;

  // The strings of a char array or a cell array of strings (MatFile::ReadStrings' rules), read
  // as MATLAB and scipy write them: char data as miUTF8, miUINT8 or miINT8 (one byte per
  // character) or miUINT16, miINT16 or miUTF16 (one unit per character, ASCII); cell elements as
  // nested miMATRIX elements (a miMATRIX of 0 bytes, and a 0x0 char, is an empty string). Every
  // inner size is checked against the bytes that hold it before anything is allocated.
  // InputError naming the file and the variable otherwise (mat_v5_strings.cc).
  std::vector<std::string> ReadStrings(const Variable& variable) const;

 private:
  File() = default;
  // The variable's miMATRIX element (tag at [0]), inflated when compressed: its declared inflated
  // size is at most what deflate can expand the stored bytes to, and the buffer grows with the
  // inflated data, never ahead of it. InputError naming the variable when corrupt or short.
  std::vector<uint8_t> ReadMatrix(const Variable& variable) const;
  std::vector<uint8_t> ReadBytes(uint64_t offset, size_t n) const;  // short at end of file
  // Checks the header (MAT v5, or an InputError saying what the file is instead) and reads the
  // element table; size_ and fd_ or memory_ are set.
  void ReadElementTable();
  // The bytes read ahead by ReadBytes (so a File is used by one thread at a time): the first
  // read (the file's start: its header and the small variables before a large one, such as a
  // -meta.mat's cls_indexes before its vertmap), kept, and the latest other one.
  mutable std::vector<uint8_t> head_;
  mutable std::vector<uint8_t> window_;
  mutable uint64_t window_offset_ = 0;
  std::string path_;
  int fd_ = -1;         // the open file, or -1 for OpenBytes' bytes:
  std::string memory_;  // OpenBytes' copy of the bytes
  bool swap_ = false;   // big-endian file
  uint64_t size_ = 0;
  std::vector<Variable> variables_;
};

}  // namespace posebench::mat_v5
