// safetensors files (https://github.com/huggingface/safetensors): an 8-byte little-endian u64
// header length N, N bytes of JSON {name: {dtype, shape, data_offsets: [begin, end]}, ...,
// "__metadata__": {string: string}}, then the raw little-endian row-major data; offsets are
// relative to byte 8 + N. Every offset, size, dtype and shape is checked when the file is
// opened; a missing key, a wrong dtype or shape is an InputError naming the key and the file.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace posebench::nets {

enum class DType { kF32, kF64, kI64 };
const char* DTypeName(DType dtype);

// A dense row-major float32 tensor.
struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> data;
  int64_t NumElements() const;
};

class SafetensorsFile {
 public:
  struct Entry {
    DType dtype = DType::kF32;
    std::vector<int64_t> shape;
    uint64_t begin = 0;  // byte offset into the data section
    uint64_t end = 0;
  };

  // Reads and validates the whole file; InputError naming the file on any inconsistency.
  static SafetensorsFile Read(const std::string& path);
  // Parses an in-memory file (`path` is only used in messages).
  static SafetensorsFile Parse(std::string bytes, const std::string& path);

  const std::string& path() const { return path_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  std::optional<std::string> Metadata(const std::string& key) const;
  // Keys in header order.
  const std::vector<std::string>& keys() const { return keys_; }
  bool Has(const std::string& key) const { return entries_.count(key) != 0; }
  const Entry& Get(const std::string& key) const;  // InputError when missing

  // Typed access; `expected_shape` entries of -1 match any size. InputError naming the key
  // and the file on a missing key, a wrong dtype, rank or size.
  Tensor Float32(const std::string& key, const std::vector<int64_t>& expected_shape) const;
  std::vector<double> Float64(const std::string& key,
                              const std::vector<int64_t>& expected_shape) const;
  std::vector<int64_t> Int64(const std::string& key,
                             const std::vector<int64_t>& expected_shape) const;
  // The shape of `key` after checking dtype and rank (sizes -1 = any).
  std::vector<int64_t> Shape(const std::string& key, DType dtype,
                             const std::vector<int64_t>& expected_shape) const;

 private:
  const char* Data(const Entry& entry) const;

  std::string path_;
  std::string bytes_;
  uint64_t data_start_ = 0;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> keys_;
  std::map<std::string, std::string> metadata_;
};

// Builds a safetensors file in memory (tests, the synthetic feature dump, benchmarks).
class SafetensorsWriter {
 public:
  void AddF32(const std::string& key, std::vector<int64_t> shape, const std::vector<float>& data);
  void AddF64(const std::string& key, std::vector<int64_t> shape, const std::vector<double>& data);
  void AddI64(const std::string& key, std::vector<int64_t> shape, const std::vector<int64_t>& data);
  void SetMetadata(const std::string& key, const std::string& value) { metadata_[key] = value; }
  std::string Serialize() const;
  // Written atomically (core/atomic_file.h).
  void Write(const std::string& path) const;

 private:
  struct Item {
    std::string key;
    DType dtype;
    std::vector<int64_t> shape;
    std::string bytes;
  };
  void Add(const std::string& key, DType dtype, std::vector<int64_t> shape, const void* data,
           size_t bytes);
  std::vector<Item> items_;
  std::map<std::string, std::string> metadata_;
};

std::string ShapeString(const std::vector<int64_t>& shape);

}  // namespace posebench::nets

namespace posebench::nets {
// `name`, or "module." + name when only that is stored (a DataParallel checkpoint).
std::string ResolveKey(const SafetensorsFile& file, const std::string& name);
}  // namespace posebench::nets
