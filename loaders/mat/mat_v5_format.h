// Internal to loaders/mat/: the MAT v5 format's vocabulary, shared by the reader
// (mat_v5_reader.cc, mat_v5_strings.cc), the writer (mat_writer.cc) and the facade (mat_file.cc).
//
// Format: "MAT-File Format", The MathWorks (matfile_format.pdf), "Level 5 MAT-File Format": a
// 128-byte header (116 bytes of text, an 8-byte subsystem data offset, the version at bytes
// 124-125, 'IM' at bytes 126-127 for a little-endian file), then data elements of an 8-byte tag
// (type, byte count) and data padded to 8 bytes; miCOMPRESSED (15) elements hold one
// zlib-compressed miMATRIX (14) and are not padded. A miMATRIX holds sub-elements: array flags,
// dimensions, name, real part, (imaginary part). A sub-element of at most 4 bytes may use the
// "small data element" format (type and byte count in one word, the data in the next).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "loaders/mat/mat_file.h"

namespace posebench::mat_v5 {

// Data types (Table 1-1).
inline constexpr uint32_t kMiInt8 = 1, kMiUint8 = 2, kMiInt16 = 3, kMiUint16 = 4, kMiInt32 = 5;
inline constexpr uint32_t kMiUint32 = 6, kMiSingle = 7, kMiDouble = 9, kMiInt64 = 12;
inline constexpr uint32_t kMiUint64 = 13, kMiMatrix = 14, kMiCompressed = 15, kMiUtf8 = 16;
inline constexpr uint32_t kMiUtf16 = 17;

// MATLAB array classes (Table 1-3): the low byte of the array flags.
inline constexpr uint32_t kMxCell = 1, kMxStruct = 2, kMxChar = 4, kMxDouble = 6, kMxSingle = 7;
inline constexpr uint32_t kMxInt8 = 8, kMxUint8 = 9, kMxInt16 = 10, kMxUint16 = 11;
inline constexpr uint32_t kMxInt32 = 12, kMxUint32 = 13, kMxInt64 = 14, kMxUint64 = 15;
// The class of a class code; kOther for objects, sparse arrays, functions, opaque classes.
MatClass ClassFromCode(uint32_t code);

// The version at bytes 124-125 of the header.
inline constexpr uint16_t kVersion5 = 0x0100, kVersion73 = 0x0200;

// "variable 'poses'": the location every message about a variable names.
std::string VariableLocation(const std::string& name);
// The number of elements of `dims`; SIZE_MAX when it overflows (a hostile header's dimensions).
size_t Product(const std::vector<size_t>& dims);

// The 32-bit word at b, byte-swapped when `swap` (a big-endian file).
uint32_t Get32(const uint8_t* b, bool swap);
// The size of one value of a numeric data type (miINT8 ... miUINT64); 0 for others.
size_t DataTypeSize(uint32_t type);

// A top-level variable: its array header and where its element is.
struct Variable {
  std::string name;
  MatClass mat_class = MatClass::kOther;
  bool is_complex = false;
  std::vector<size_t> dims;  // rank >= 2
  uint64_t offset = 0;       // of the element's tag in the file
  uint32_t type = 0;         // kMiMatrix or kMiCompressed
  uint32_t nbytes = 0;       // the tag's byte count
};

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
// dims, name into `v`; `real_part` = where the sub-element after the name starts.
Parse ParseHeader(const uint8_t* m, size_t len, bool swap, Variable& v, size_t& real_part);

// The byte order and version a header (the file's first 128 bytes) declares; nullopt without
// 'IM' or 'MI' at bytes 126-127.
struct HeaderMark {
  bool swap = false;  // 'MI': a big-endian file
  uint16_t version = 0;
};
std::optional<HeaderMark> ReadHeaderMark(const std::vector<uint8_t>& header);

// What a file that is not MAT v5 is instead, from its first 128 bytes (fewer when it is shorter),
// its 8 bytes at offset 512 (where MAT v7.3's HDF5 signature sits) and its size: "MAT v7.3 (HDF5,
// MATLAB save -v7.3): re-save it in MATLAB with save(..., '-v7')", "an empty file", ... for the
// message "expected a MAT v5 file (...), got <this>".
std::string DescribeNotMatV5(const std::vector<uint8_t>& header, const std::vector<uint8_t>& at_512,
                             uint64_t size);

}  // namespace posebench::mat_v5
