#include "loaders/mat/mat_file.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "loaders/mat/mat_v5_reader.h"

namespace posebench {
namespace {

using mat_v5::VariableLocation;

bool IsNumeric(MatClass c) {
  return c != MatClass::kChar && c != MatClass::kCell && c != MatClass::kStruct &&
         c != MatClass::kOther;
}

std::string DescribeClasses(std::initializer_list<MatClass> classes) {
  std::string out;
  size_t i = 0;
  for (MatClass c : classes) {
    if (i > 0) out += i + 1 == classes.size() ? " or " : ", ";
    out += MatClassName(c);
    ++i;
  }
  return out;
}

}  // namespace

const char* MatClassName(MatClass mat_class) {
  switch (mat_class) {
    case MatClass::kDouble:
      return "double";
    case MatClass::kSingle:
      return "single";
    case MatClass::kInt8:
      return "int8";
    case MatClass::kUint8:
      return "uint8";
    case MatClass::kInt16:
      return "int16";
    case MatClass::kUint16:
      return "uint16";
    case MatClass::kInt32:
      return "int32";
    case MatClass::kUint32:
      return "uint32";
    case MatClass::kInt64:
      return "int64";
    case MatClass::kUint64:
      return "uint64";
    case MatClass::kChar:
      return "char";
    case MatClass::kCell:
      return "cell";
    case MatClass::kStruct:
      return "struct";
    case MatClass::kOther:
      return "other (sparse/object)";
  }
  return "?";
}

double MatArray::At(size_t i, size_t j) const { return At(i, j, 0); }

double MatArray::At(size_t i, size_t j, size_t k) const {
  POSEBENCH_CHECK(i < dim(0) && j < dim(1) && k < numel() / std::max<size_t>(1, dim(0) * dim(1)));
  return values[i + dim(0) * (j + dim(1) * k)];
}

std::string JoinDims(const std::vector<size_t>& dims) {
  std::string out;
  for (size_t d = 0; d < dims.size(); ++d) {
    if (d > 0) out += 'x';
    out += std::to_string(dims[d]);
  }
  return out;
}

std::string MatArray::DimsString() const { return JoinDims(dims); }

bool MatArray::Matches(std::initializer_list<long> pattern) const {
  const size_t rank = std::max(dims.size(), pattern.size());
  const long* p = pattern.begin();
  for (size_t d = 0; d < rank; ++d) {
    const long want = d < pattern.size() ? p[d] : 1;
    if (want != kAnyDim && static_cast<size_t>(want) != dim(d)) return false;
  }
  return true;
}

std::string ShapeString(std::initializer_list<long> pattern) {
  std::string out;
  size_t d = 0;
  for (long v : pattern) {
    if (d++ > 0) out += 'x';
    out += v == kAnyDim ? std::string("N") : std::to_string(v);
  }
  return out;
}

void RequireFinite(const std::string& file, const MatArray& array) {
  for (size_t i = 0; i < array.values.size(); ++i) {
    if (!std::isfinite(array.values[i])) {
      throw InputError(file, VariableLocation(array.name),
                       fmt::format("expected finite values, got {} at element {} (column-major)",
                                   array.values[i], i + 1));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// MatFile: every file through the MAT v5 reader (loaders/mat/mat_v5_reader.h), which refuses
// any other version with a message naming it.

struct MatFile::Impl {
  std::unique_ptr<mat_v5::File> v5;
  std::vector<std::string> variables_read;

  const std::string& path() const { return v5->path(); }

  // The variable `name`, recorded as read; InputError listing the variables present when absent.
  const mat_v5::Variable& Read(const std::string& name) {
    variables_read.push_back(name);
    const mat_v5::Variable* v = v5->Find(name);
    if (v != nullptr) return *v;
    std::string present;
    for (const mat_v5::Variable& variable : v5->variables()) {
      if (!present.empty()) present += ", ";
      present += variable.name;
    }
    throw InputError(path(), VariableLocation(name),
                     fmt::format("expected the variable, but the file has no such variable "
                                 "(variables present: {})",
                                 present.empty() ? "none" : present));
  }
};

MatFile::MatFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MatFile::MatFile(MatFile&&) noexcept = default;
MatFile& MatFile::operator=(MatFile&&) noexcept = default;
MatFile::~MatFile() = default;

MatFile MatFile::Open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->v5 = mat_v5::File::Open(path);
  return MatFile(std::move(impl));
}

std::optional<MatFile> MatFile::OpenIfPresent(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  bool absent = false;
  impl->v5 = mat_v5::File::Open(path, &absent);
  if (absent) return std::nullopt;
  return MatFile(std::move(impl));
}

MatFile MatFile::OpenBytes(std::string_view bytes, const std::string& source) {
  auto impl = std::make_unique<Impl>();
  impl->v5 = mat_v5::File::OpenBytes(bytes, source);
  return MatFile(std::move(impl));
}

const std::string& MatFile::path() const { return impl_->path(); }

bool MatFile::Has(const std::string& name) { return impl_->v5->Find(name) != nullptr; }

std::vector<std::string> MatFile::VariableNames() {
  std::vector<std::string> names;
  for (const mat_v5::Variable& v : impl_->v5->variables()) names.push_back(v.name);
  return names;
}

MatClass MatFile::ClassOf(const std::string& name) {
  const mat_v5::Variable* v = impl_->v5->Find(name);
  if (v == nullptr) {
    throw InputError(impl_->path(), VariableLocation(name),
                     "expected the variable, but it is absent");
  }
  return v->mat_class;
}

MatArray MatFile::ReadNumeric(const std::string& name) {
  const mat_v5::Variable& v = impl_->Read(name);
  MatArray out;
  out.name = name;
  out.mat_class = v.mat_class;
  out.dims = v.dims;
  if (!IsNumeric(out.mat_class) || v.is_complex) {
    throw InputError(impl_->path(), VariableLocation(name),
                     fmt::format("expected a real numeric array, got {}{} {}", out.DimsString(),
                                 v.is_complex ? " complex" : "", MatClassName(out.mat_class)));
  }
  out.values = impl_->v5->ReadReal(v);
  return out;
}

MatArray MatFile::ReadNumeric(const std::string& name, std::initializer_list<long> shape,
                              std::initializer_list<MatClass> classes) {
  MatArray array = ReadNumeric(name);
  const bool class_ok = classes.size() == 0 ||
                        std::find(classes.begin(), classes.end(), array.mat_class) != classes.end();
  if (!class_ok || !array.Matches(shape)) {
    throw InputError(impl_->path(), VariableLocation(name),
                     fmt::format("expected {} {}, got {} {}", ShapeString(shape),
                                 classes.size() == 0 ? "numeric" : DescribeClasses(classes),
                                 array.DimsString(), MatClassName(array.mat_class)));
  }
  return array;
}

std::vector<std::string> MatFile::ReadStrings(const std::string& name) {
  return impl_->v5->ReadStrings(impl_->Read(name));
}

std::string MatFile::ReadString(const std::string& name) {
  std::vector<std::string> strings = ReadStrings(name);
  if (strings.size() != 1) {
    throw InputError(impl_->path(), VariableLocation(name),
                     fmt::format("expected one string (1xL char), got {} strings", strings.size()));
  }
  return strings[0];
}

const std::vector<std::string>& MatFile::variables_read() const { return impl_->variables_read; }

}  // namespace posebench
