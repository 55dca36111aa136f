#include "nets/safetensors.h"

#include <cstring>

#include <gtest/gtest.h>

#include "tests/support/input_error_testing.h"

namespace posebench::nets {
namespace {

using testing_support::ExpectInputError;

std::string SmallFile() {
  SafetensorsWriter w;
  w.SetMetadata("model", "test");
  w.AddF32("a", {2, 3}, {1, 2, 3, 4, 5, 6});
  w.AddI64("ids", {2}, {7, -1});
  w.AddF64("d", {}, {0.5});
  return w.Serialize();
}

TEST(Safetensors, RoundTrip) {
  const SafetensorsFile f = SafetensorsFile::Parse(SmallFile(), "mem.safetensors");
  EXPECT_EQ(f.Metadata("model").value(), "test");
  EXPECT_EQ(f.keys(), (std::vector<std::string>{"a", "ids", "d"}));
  const Tensor a = f.Float32("a", {2, -1});
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(a.data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(f.Int64("ids", {2}), (std::vector<int64_t>{7, -1}));
  EXPECT_EQ(f.Float64("d", {}), (std::vector<double>{0.5}));
}

TEST(Safetensors, HeaderIsPaddedToEightBytes) {
  const std::string bytes = SmallFile();
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ((8 + n) % 8, 0u);
}

TEST(Safetensors, ErrorsNameKeyAndFile) {
  const SafetensorsFile f = SafetensorsFile::Parse(SmallFile(), "w.safetensors");
  ExpectInputError([&] { f.Float32("missing", {1}); }, {"w.safetensors", "'missing'", "missing"});
  ExpectInputError([&] { f.Float32("ids", {2}); }, {"w.safetensors", "'ids'", "F32", "I64"});
  ExpectInputError([&] { f.Float32("a", {3, 2}); }, {"'a'", "[3, 2]", "[2, 3]"});
  ExpectInputError([&] { f.Float32("a", {6}); }, {"'a'", "[6]"});
}

TEST(Safetensors, TruncatedFileIsAnError) {
  std::string bytes = SmallFile();
  bytes.resize(bytes.size() - 4);
  ExpectInputError([&] { SafetensorsFile::Parse(bytes, "t.safetensors"); },
                   {"t.safetensors", "truncated"});
  ExpectInputError([&] { SafetensorsFile::Parse("abc", "s.safetensors"); },
                   {"s.safetensors", "8-byte"});
}

TEST(Safetensors, BadHeaderLengthAndJson) {
  std::string bytes = SmallFile();
  const uint64_t huge = 1u << 30;
  std::memcpy(bytes.data(), &huge, 8);
  ExpectInputError([&] { SafetensorsFile::Parse(bytes, "h.safetensors"); },
                   {"h.safetensors", "header length"});
  std::string bad(8, '\0');
  const uint64_t n = 8;
  std::memcpy(bad.data(), &n, 8);
  bad += "{not json";
  ExpectInputError([&] { SafetensorsFile::Parse(bad, "j.safetensors"); }, {"JSON"});
}

std::string WithHeader(const std::string& json, size_t data_bytes) {
  std::string out(8, '\0');
  const uint64_t n = json.size();
  std::memcpy(out.data(), &n, 8);
  return out + json + std::string(data_bytes, '\0');
}

// A tensor named twice would be read as whichever came last (docs/reliability.md).
TEST(Safetensors, DuplicatedTensorNameAndDeepNestingAreErrors) {
  const std::string entry = R"({"dtype": "F32", "shape": [1], "data_offsets": [0, 4]})";
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(WithHeader("{\"w\": " + entry + ", \"w\": " + entry + "}", 4),
                               "d.safetensors");
      },
      {"d.safetensors", "key 'w'", "expected each key once"});
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(WithHeader(std::string(200, '[') + std::string(200, ']'), 0),
                               "n.safetensors");
      },
      {"n.safetensors", "nested at most 128 levels"});
}

TEST(Safetensors, OffsetsMustMatchShapeAndDtype) {
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(
            WithHeader(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,4]}})", 8), "o");
      },
      {"'x'", "needs 8"});
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(
            WithHeader(R"({"x":{"dtype":"BF16","shape":[2],"data_offsets":[0,4]}})", 8), "o");
      },
      {"'x'", "dtype"});
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(
            WithHeader(R"({"x":{"dtype":"F32","shape":[-2],"data_offsets":[0,4]}})", 8), "o");
      },
      {"'x'", "shape"});
  ExpectInputError(
      [&] {
        SafetensorsFile::Parse(
            WithHeader(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[8,0]}})", 8), "o");
      },
      {"'x'", "data_offsets"});
}

TEST(Safetensors, ModulePrefixIsResolved) {
  SafetensorsWriter w;
  w.AddF32("module.a", {1}, {1});
  const SafetensorsFile f = SafetensorsFile::Parse(w.Serialize(), "m");
  EXPECT_EQ(ResolveKey(f, "a"), "module.a");
  EXPECT_EQ(ResolveKey(f, "b"), "b");
}

}  // namespace
}  // namespace posebench::nets
