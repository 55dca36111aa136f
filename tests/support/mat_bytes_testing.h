// Test helper (include only from *_test.cc): MAT v5 files built byte by byte ("MAT-File Format",
// The MathWorks), for what MatWriter never writes: MATLAB's and scipy's char encodings, hostile
// headers. Little-endian; every function returns the encoded bytes.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace posebench::testing_support {

// MATLAB array classes and flags (Table 1-3 and 1-4), data types (Table 1-1).
inline constexpr uint32_t kCellClass = 1, kStructClass = 2, kCharClass = 4, kSparseClass = 5;
inline constexpr uint32_t kDoubleClass = 6, kComplexFlag = 0x0800;
inline constexpr uint32_t kMiInt8 = 1, kMiUint8 = 2, kMiUint16 = 4, kMiInt32 = 5, kMiUint32 = 6;
inline constexpr uint32_t kMiDouble = 9, kMiUtf8 = 16, kMiUtf16 = 17;

inline void Put32(std::string& out, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

inline void Pad8(std::string& out) {
  while (out.size() % 8 != 0) out.push_back('\0');
}

// A sub-element: tag (type, byte count), data, padding to 8 bytes.
inline std::string SubElement(uint32_t type, const std::string& data) {
  std::string out;
  Put32(out, type);
  Put32(out, static_cast<uint32_t>(data.size()));
  out += data;
  Pad8(out);
  return out;
}

// One uncompressed miMATRIX element: flags, dims, name, then `parts` (already encoded).
inline std::string Variable(const std::string& name, uint32_t flags,
                            const std::vector<int32_t>& dims, const std::string& parts) {
  std::string f;
  Put32(f, flags);
  Put32(f, 0);
  std::string d;
  for (int32_t v : dims) Put32(d, static_cast<uint32_t>(v));
  const std::string body =
      SubElement(kMiUint32, f) + SubElement(kMiInt32, d) + SubElement(kMiInt8, name) + parts;
  std::string element;
  Put32(element, 14);  // miMATRIX
  Put32(element, static_cast<uint32_t>(body.size()));
  return element + body;
}

// `element` (a miMATRIX) as one miCOMPRESSED element, as MATLAB's `save -v7` and scipy's
// savemat(do_compression=True) write it: a zlib stream, not padded.
inline std::string Compressed(const std::string& element) {
  uLongf size = compressBound(static_cast<uLong>(element.size()));
  std::string z(size, '\0');
  compress2(reinterpret_cast<Bytef*>(z.data()), &size,
            reinterpret_cast<const Bytef*>(element.data()), static_cast<uLong>(element.size()),
            Z_DEFAULT_COMPRESSION);
  z.resize(size);
  std::string out;
  Put32(out, 15);  // miCOMPRESSED
  Put32(out, static_cast<uint32_t>(z.size()));
  return out + z;
}

inline std::string Doubles(const std::vector<double>& values) {
  std::string bytes(values.size() * 8, '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return SubElement(kMiDouble, bytes);
}

// `text` as char data of one byte (miUTF8, miUINT8) or one 16-bit unit (miUINT16, miUTF16) per
// character.
inline std::string Chars(uint32_t type, const std::string& text) {
  if (type != kMiUint16 && type != kMiUtf16) return SubElement(type, text);
  std::string units;
  for (char c : text) {
    units.push_back(c);
    units.push_back('\0');
  }
  return SubElement(type, units);
}

// A 1 x L char variable (or cell element, with an empty name).
inline std::string CharRow(const std::string& name, uint32_t type, const std::string& text) {
  return Variable(name, kCharClass, {1, static_cast<int32_t>(text.size())}, Chars(type, text));
}

// The whole file: the 128-byte header, then the elements.
inline std::string MatBytes(const std::vector<std::string>& elements) {
  std::string out = "MATLAB 5.0 MAT-file, hand-made by posebench's tests";
  out.resize(124, ' ');
  out.replace(116, 8, std::string(8, '\0'));
  out += std::string("\x00\x01", 2);
  out += "IM";
  for (const std::string& e : elements) out += e;
  return out;
}

}  // namespace posebench::testing_support
