#include "loaders/mat/mat_v5_format.h"

#include <cstring>
#include <limits>

#include <fmt/format.h>

namespace posebench::mat_v5 {

MatClass ClassFromCode(uint32_t code) {
  switch (code) {
    case kMxCell:
      return MatClass::kCell;
    case kMxStruct:
      return MatClass::kStruct;
    case kMxChar:
      return MatClass::kChar;
    case kMxDouble:
      return MatClass::kDouble;
    case kMxSingle:
      return MatClass::kSingle;
    case kMxInt8:
      return MatClass::kInt8;
    case kMxUint8:
      return MatClass::kUint8;
    case kMxInt16:
      return MatClass::kInt16;
    case kMxUint16:
      return MatClass::kUint16;
    case kMxInt32:
      return MatClass::kInt32;
    case kMxUint32:
      return MatClass::kUint32;
    case kMxInt64:
      return MatClass::kInt64;
    case kMxUint64:
      return MatClass::kUint64;
    default:
      return MatClass::kOther;  // object, sparse, function, opaque
  }
}

std::string VariableLocation(const std::string& name) { return fmt::format("variable '{}'", name); }

size_t Product(const std::vector<size_t>& dims) {
  size_t n = 1;
  for (size_t d : dims) {
    if (__builtin_mul_overflow(n, d, &n)) return std::numeric_limits<size_t>::max();
  }
  return n;
}

uint32_t Get32(const uint8_t* b, bool swap) {
  uint32_t v;
  std::memcpy(&v, b, 4);
  return swap ? __builtin_bswap32(v) : v;
}

size_t DataTypeSize(uint32_t type) {
  switch (type) {
    case kMiInt8:
    case kMiUint8:
      return 1;
    case kMiInt16:
    case kMiUint16:
      return 2;
    case kMiInt32:
    case kMiUint32:
    case kMiSingle:
      return 4;
    case kMiDouble:
    case kMiInt64:
    case kMiUint64:
      return 8;
    default:
      return 0;
  }
}

std::optional<SubElement> ReadSubElement(const uint8_t* m, size_t len, size_t pos, bool swap) {
  if (pos + 8 > len) return std::nullopt;
  SubElement e;
  const uint32_t word = Get32(m + pos, swap);
  if ((word >> 16) != 0) {  // small data element: type and size in one word, data in the next
    e.type = word & 0xFFFF;
    e.nbytes = word >> 16;
    if (e.nbytes > 4) return std::nullopt;
    e.data = pos + 4;
    e.next = pos + 8;
    return e;
  }
  e.type = word;
  e.nbytes = Get32(m + pos + 4, swap);
  e.data = pos + 8;
  const uint64_t end = uint64_t{e.data} + e.nbytes;
  if (end > len) return std::nullopt;
  e.next = static_cast<size_t>(end + (8 - end % 8) % 8);
  return e;
}

Parse ParseHeader(const uint8_t* m, size_t len, bool swap, Variable& v, size_t& real_part) {
  if (len < 8) return Parse::kNeedMore;
  if (Get32(m, swap) != kMiMatrix) return Parse::kCorrupt;
  const auto flags = ReadSubElement(m, len, 8, swap);
  if (!flags) return Parse::kNeedMore;
  if (flags->type != kMiUint32 || flags->nbytes != 8) return Parse::kCorrupt;
  const uint32_t flag_word = Get32(m + flags->data, swap);
  v.mat_class = ClassFromCode(flag_word & 0xFF);
  v.is_complex = ((flag_word >> 8) & 0x08) != 0;
  const auto dims = ReadSubElement(m, len, flags->next, swap);
  if (!dims) return Parse::kNeedMore;
  if (dims->type != kMiInt32 || dims->nbytes < 8 || dims->nbytes % 4 != 0) return Parse::kCorrupt;
  v.dims.clear();
  for (uint32_t d = 0; d < dims->nbytes / 4; ++d) {
    const auto value = static_cast<int32_t>(Get32(m + dims->data + 4 * d, swap));
    if (value < 0) return Parse::kCorrupt;
    v.dims.push_back(static_cast<size_t>(value));
  }
  const auto name = ReadSubElement(m, len, dims->next, swap);
  if (!name) return Parse::kNeedMore;
  if (name->type != kMiInt8 && name->type != kMiUint8 && name->type != kMiUtf8) {
    return Parse::kCorrupt;
  }
  v.name.assign(reinterpret_cast<const char*>(m + name->data), name->nbytes);
  real_part = name->next;
  return Parse::kOk;
}

std::optional<HeaderMark> ReadHeaderMark(const std::vector<uint8_t>& header) {
  if (header.size() < 128) return std::nullopt;
  HeaderMark mark;
  mark.swap = header[126] == 'M' && header[127] == 'I';
  if (!mark.swap && !(header[126] == 'I' && header[127] == 'M')) return std::nullopt;
  mark.version = static_cast<uint16_t>(mark.swap ? header[124] << 8 | header[125]
                                                 : header[125] << 8 | header[124]);
  return mark;
}

namespace {

// Whether `head` starts like a MAT v4 file (MATLAB `save -v4`; "MAT-File Format", MAT-File
// Version 4): a 20-byte header of type, mrows, ncols, imagf, namlen, the type's decimal digits
// M O P T saying M = 0 (little-endian) or 1 (big-endian), O = 0, P = 0..5, T = 0..2, then a
// NUL-terminated name. A guess for the message only: such a file is refused either way.
bool LooksLikeMat4(const std::vector<uint8_t>& head, uint64_t size) {
  if (head.size() < 20) return false;
  for (const bool big : {false, true}) {
    const auto word = [&](size_t at) {
      uint32_t v = Get32(head.data() + at, false);
      return big ? __builtin_bswap32(v) : v;
    };
    const uint32_t type = word(0);
    if (type > 1052 || type / 1000 != (big ? 1u : 0u) || type / 100 % 10 != 0 ||
        type / 10 % 10 > 5 || type % 10 > 2 || word(12) > 1) {
      continue;
    }
    const uint32_t name_length = word(16);
    if (name_length == 0 || name_length > 64 || 20 + uint64_t{name_length} > size) continue;
    if (20 + name_length <= head.size() && head[19 + name_length] != 0) continue;
    return true;
  }
  return false;
}

}  // namespace

std::string DescribeNotMatV5(const std::vector<uint8_t>& header, const std::vector<uint8_t>& at_512,
                             uint64_t size) {
  static constexpr char kResave[] = "re-save it in MATLAB with save(..., '-v7')";
  static constexpr uint8_t kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1A, '\n'};
  const auto starts = [](const std::vector<uint8_t>& bytes, const void* what, size_t n) {
    return bytes.size() >= n && std::memcmp(bytes.data(), what, n) == 0;
  };
  if (size == 0) return "an empty file";
  if (starts(header, kHdf5, 8)) return "an HDF5 file without a MAT header, not a MAT file";
  if (const std::optional<HeaderMark> mark = ReadHeaderMark(header)) {
    if (mark->version == kVersion73 || starts(at_512, kHdf5, 8)) {
      return fmt::format("MAT v7.3 (HDF5, MATLAB save -v7.3): {}", kResave);
    }
    return fmt::format("MAT-file version 0x{:04X} (MAT v5 is 0x0100)", mark->version);
  }
  if (starts(header, "MATLAB", 6) && header.size() < 128) {
    return fmt::format("{} bytes: the file is cut inside its 128-byte header", size);
  }
  if (LooksLikeMat4(header, size)) return fmt::format("MAT v4 (MATLAB save -v4): {}", kResave);
  if (header.size() < 128) {
    return fmt::format("{} bytes, not a MAT file (a MAT v5 file starts with a 128-byte header)",
                       size);
  }
  return "a file that is not a MAT file (bytes 126-127 of its header are not 'IM' or 'MI')";
}

}  // namespace posebench::mat_v5
