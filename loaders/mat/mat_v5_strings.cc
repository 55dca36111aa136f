// mat_v5::File::ReadStrings (loaders/mat/mat_v5_reader.h): char arrays and cell arrays of strings
// of a MAT v5 file.
//
// Format ("MAT-File Format", The MathWorks; matio's src/mat5.c, ReadNextCell and Mat_VarRead5):
// a char array's real part is one sub-element of miUTF8/miUINT8/miINT8 (one byte per character)
// or miUINT16/miINT16/miUTF16 (one unit per character), column-major. A cell array's data is its
// elements, column-major, each a complete miMATRIX element (tag, array flags, dimensions, name,
// data) inside the cell's own bytes; an element of 0 bytes is an empty array. Sizes are checked
// against the bytes that hold them before anything is allocated: a cell's element count against
// its bytes (each element takes at least an 8-byte tag), each element's length against what is
// left of its parent, a char array's characters against its data's byte count.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "loaders/mat/mat_v5_reader.h"

namespace posebench::mat_v5 {
namespace {

// Why an array is not read as strings: not text (the caller's "expected ..." message), or a
// corrupt element (its own message).
struct Refusal {
  bool corrupt = false;
  std::string what;
};

// The rows of the char array whose miMATRIX tag is at m[0] (`len` bytes, header parsed into
// `header`, data sub-element at m[data_pos]): trailing spaces of an M x L matrix's rows removed,
// a 1xL or Lx1 array one string (MatFile::ReadStrings' rules).
std::vector<std::string> CharRows(const uint8_t* m, size_t len, bool swap, const Variable& header,
                                  size_t data_pos, Refusal& refusal) {
  const std::vector<size_t>& dims = header.dims;
  const size_t numel = Product(dims);
  if (header.is_complex || dims.size() != 2) {
    refusal = {false, header.is_complex ? "complex" : "not 2-D"};
    return {};
  }
  // Every character takes a stored byte; so does every row (an M x 0 array is M empty strings),
  // so neither count can exceed the element's bytes.
  if (numel > len || dims[0] > len) {
    refusal = {true, fmt::format("it declares {} char elements, more than its {} stored bytes "
                                 "can hold",
                                 JoinDims(dims), len)};
    return {};
  }
  std::string chars;
  if (numel > 0) {
    const auto data = ReadSubElement(m, len, data_pos, swap);
    if (!data) {
      refusal = {true, "its char data runs past the end of its element"};
      return {};
    }
    size_t unit = 0;
    switch (data->type) {
      case kMiUtf8:
      case kMiUint8:
      case kMiInt8:
        unit = 1;
        break;
      case kMiUint16:
      case kMiInt16:
      case kMiUtf16:
        unit = 2;
        break;
      default:
        refusal = {false, fmt::format("its char data has data type {}", data->type)};
        return {};
    }
    if (numel > data->nbytes / unit) {
      refusal = {true, fmt::format("it declares {} char elements, more than its {} stored bytes "
                                   "can hold",
                                   JoinDims(dims), data->nbytes)};
      return {};
    }
    if (data->nbytes != numel * unit) {  // multi-byte UTF-8 characters, or stray bytes
      refusal = {false, fmt::format("{} characters in {} bytes", numel, data->nbytes)};
      return {};
    }
    const uint8_t* p = m + data->data;
    chars.resize(numel);
    for (size_t i = 0; i < numel; ++i) {
      if (unit == 1) {
        chars[i] = static_cast<char>(p[i]);
        continue;
      }
      const uint16_t u = swap ? static_cast<uint16_t>(p[2 * i] << 8 | p[2 * i + 1])
                              : static_cast<uint16_t>(p[2 * i + 1] << 8 | p[2 * i]);
      if (u > 127) {
        refusal = {false, fmt::format("character {} is U+{:04X}, not ASCII", i + 1, u)};
        return {};
      }
      chars[i] = static_cast<char>(u);
    }
  }
  if (dims[0] == 1 || dims[1] == 1) return {chars};
  std::vector<std::string> rows(dims[0]);
  for (size_t r = 0; r < dims[0]; ++r) {
    for (size_t c = 0; c < dims[1]; ++c) rows[r] += chars[r + dims[0] * c];
    rows[r].erase(rows[r].find_last_not_of(' ') + 1);
  }
  return rows;
}

}  // namespace

std::vector<std::string> File::ReadStrings(const Variable& variable) const {
  const std::string where = VariableLocation(variable.name);
  const auto corrupt = [&](const std::string& what) {
    return InputError(path_, where, "cannot read its data (corrupt file): " + what);
  };
  const std::vector<uint8_t> element = ReadMatrix(variable);
  const uint8_t* m = element.data();
  // The miMATRIX's own extent: its tag's byte count, within what was read.
  const size_t len =
      static_cast<size_t>(std::min<uint64_t>(element.size(), uint64_t{8} + Get32(m + 4, swap_)));
  Variable header;
  size_t data_pos = 0;
  if (ParseHeader(m, len, swap_, header, data_pos) != Parse::kOk) throw corrupt("bad array header");
  const std::string got = JoinDims(header.dims) + " " + MatClassName(header.mat_class);
  Refusal refusal;
  if (header.mat_class == MatClass::kChar) {
    std::vector<std::string> rows = CharRows(m, len, swap_, header, data_pos, refusal);
    if (refusal.corrupt) throw corrupt(refusal.what);
    if (!refusal.what.empty()) {
      throw InputError(path_, where,
                       fmt::format("expected an ASCII char array (a string or rows of strings), "
                                   "got {}{}",
                                   got, refusal.what.empty() ? "" : " (" + refusal.what + ")"));
    }
    return rows;
  }
  if (header.mat_class != MatClass::kCell) {
    throw InputError(path_, where,
                     fmt::format("expected a char array or a cell array of strings, got {}", got));
  }
  const size_t numel = Product(header.dims);
  const size_t stored = len > data_pos ? len - data_pos : 0;
  if (numel > stored / 8) {
    throw corrupt(
        fmt::format("it declares {} cell elements, more than its {} stored bytes can "
                    "hold (at least 8 each)",
                    JoinDims(header.dims), stored));
  }
  std::vector<std::string> out;
  out.reserve(numel);
  size_t pos = data_pos;
  for (size_t i = 0; i < numel; ++i) {
    const std::string cell = fmt::format("element {} of the cell", i + 1);
    if (len - pos < 8) throw corrupt(cell + " is cut off by the end of the cell");
    const uint32_t type = Get32(m + pos, swap_);
    const uint32_t nbytes = Get32(m + pos + 4, swap_);
    if (type != kMiMatrix) {
      throw corrupt(
          fmt::format("{} is not a MATLAB array (data type {}, expected 14)", cell, type));
    }
    if (nbytes > len - pos - 8) {
      throw corrupt(fmt::format("{} declares {} bytes, more than the {} left in the cell", cell,
                                nbytes, len - pos - 8));
    }
    const uint8_t* sub = m + pos;
    const size_t sub_len = size_t{8} + nbytes;
    pos += sub_len + (8 - sub_len % 8) % 8;  // the next element, 8-byte aligned
    pos = std::min(pos, len);
    if (nbytes == 0) {  // an empty element ([], as MATLAB writes an empty cell)
      out.emplace_back();
      continue;
    }
    Variable inner;
    size_t inner_data = 0;
    if (ParseHeader(sub, sub_len, swap_, inner, inner_data) != Parse::kOk) {
      throw corrupt(cell + " has a bad array header");
    }
    std::vector<std::string> rows;
    Refusal inner_refusal;
    if (inner.mat_class == MatClass::kChar) {
      rows = CharRows(sub, sub_len, swap_, inner, inner_data, inner_refusal);
      if (inner_refusal.corrupt) throw corrupt(cell + ": " + inner_refusal.what);
      if (inner_refusal.what.empty() && rows.empty() && Product(inner.dims) == 0) {
        rows.emplace_back();  // a 0x0 char, MATLAB's ''
      }
    }
    if (rows.size() != 1) {
      throw InputError(path_, where,
                       fmt::format("expected a cell array of strings, element {} is not a string "
                                   "(1xL char), got {} {}",
                                   i + 1, JoinDims(inner.dims), MatClassName(inner.mat_class)));
    }
    out.push_back(std::move(rows[0]));
  }
  return out;
}

}  // namespace posebench::mat_v5
