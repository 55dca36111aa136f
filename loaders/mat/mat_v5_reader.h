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
// Format: "MAT-File Format", The MathWorks (matfile_format.pdf): a 128-byte header (bytes
// 126-127 'IM' for little-endian files), then elements of an 8-byte tag (type, byte count) and
// data padded to 8 bytes; miCOMPRESSED (15) elements hold one zlib-compressed miMATRIX (14)
// and are not padded. A miMATRIX holds sub-elements: array flags, dimensions, name, real part,
// (imaginary part). A sub-element of at most 4 bytes may use the "small data element" format.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "loaders/mat/mat_file.h"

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

// The element-level format, shared by mat_v5_reader.cc and mat_v5_strings.cc.
namespace detail {

inline constexpr uint32_t kMiInt8 = 1, kMiUint8 = 2, kMiInt16 = 3, kMiUint16 = 4, kMiInt32 = 5;
inline constexpr uint32_t kMiUint32 = 6, kMiSingle = 7, kMiDouble = 9, kMiInt64 = 12;
inline constexpr uint32_t kMiUint64 = 13, kMiMatrix = 14, kMiCompressed = 15, kMiUtf8 = 16;
inline constexpr uint32_t kMiUtf16 = 17;

uint32_t Get32(const uint8_t* b, bool swap);

// A sub-element of a miMATRIX at m[pos]: its data type, byte count, where its data starts and
// where the next sub-element starts (8-byte aligned from the start of the miMATRIX's tag).
struct SubElement {
  uint32_t type = 0;
  uint32_t nbytes = 0;
  size_t data = 0;
  size_t next = 0;
};
// nullopt when the sub-element's tag or data runs past `len`.
std::optional<SubElement> ReadSubElement(const uint8_t* m, size_t len, size_t pos, bool swap);

enum class Parse { kOk, kNeedMore, kCorrupt };
// The array header of the miMATRIX whose tag is at m[0] and whose bytes end at m[len]: class,
// dims, name; `real_part` = where the sub-element after the name starts.
Parse ParseHeader(const uint8_t* m, size_t len, bool swap, Variable& v, size_t& real_part);

}  // namespace detail
}  // namespace posebench::mat_v5
