#include "loaders/mat/mat_file.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <matio.h>

#include "core/error.h"
#include "loaders/mat/mat_v5_reader.h"

namespace posebench {
namespace {

// matio reports problems through a global log function; by default it prints to stderr. We keep
// the last message of the calling thread instead, to put it into our own error message.
thread_local std::string g_matio_message;

void MatioLog(int /*log_level*/, char* message) {
  g_matio_message = message != nullptr ? message : "";
}

void InstallMatioLogger() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("posebench", &MatioLog); });
}

// " (matio: <message>)" for the last matio message of this thread, or "".
std::string TakeMatioMessage() {
  std::string message;
  std::swap(message, g_matio_message);
  return message.empty() ? std::string() : fmt::format(" (matio: {})", message);
}

std::string VariableLocation(const std::string& name) { return fmt::format("variable '{}'", name); }

bool IsNumeric(MatClass c) {
  return c != MatClass::kChar && c != MatClass::kCell && c != MatClass::kStruct &&
         c != MatClass::kOther;
}

// Saturates at SIZE_MAX instead of wrapping (a hostile header's dimensions).
size_t Product(const std::vector<size_t>& dims) {
  size_t n = 1;
  for (size_t d : dims) {
    if (__builtin_mul_overflow(n, d, &n)) return std::numeric_limits<size_t>::max();
  }
  return n;
}

// Owns a matvar_t.
struct VarDeleter {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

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

bool ValidMatlabName(const std::string& name) {
  if (name.empty() || name.size() > 63) return false;
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  });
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

// ---------------------------------------------------------------------------------------------
// MatWriter

struct MatWriter::Impl {
  std::string path;
  std::string temp_path;
  mat_t* mat = nullptr;
  matio_compression compression = MAT_COMPRESSION_NONE;
  std::set<std::string> names;

  ~Impl() {
    if (mat != nullptr) {
      Mat_Close(mat);
      std::error_code ec;
      std::filesystem::remove(temp_path, ec);
    }
  }

  void Add(const std::string& name, matio_classes mat_class, matio_types type,
           std::vector<size_t> dims, const void* data, size_t count) {
    POSEBENCH_CHECK_MSG(mat != nullptr, "MatWriter used after Close(): " + path);
    POSEBENCH_CHECK_MSG(ValidMatlabName(name), "not a MATLAB variable name: '" + name + "'");
    POSEBENCH_CHECK_MSG(names.insert(name).second, "duplicate MAT variable '" + name + "'");
    if (dims.size() == 1) dims.insert(dims.begin(), 1);
    POSEBENCH_CHECK_MSG(dims.size() >= 2, "MAT variable '" + name + "' needs dims");
    POSEBENCH_CHECK_MSG(
        Product(dims) == count,
        fmt::format("MAT variable '{}': {} values for dims {}", name, count, JoinDims(dims)));
    VarPtr var(Mat_VarCreate(name.c_str(), mat_class, type, static_cast<int>(dims.size()),
                             dims.data(), count == 0 ? nullptr : const_cast<void*>(data), 0));
    POSEBENCH_CHECK(var != nullptr);
    Write(var.get());
  }

  void Write(matvar_t* var) {
    g_matio_message.clear();
    if (Mat_VarWrite(mat, var, compression) != 0) {
      throw InputError(temp_path, VariableLocation(var->name),
                       "cannot write the variable" + TakeMatioMessage());
    }
  }
};

MatWriter::MatWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MatWriter::MatWriter(MatWriter&&) noexcept = default;
MatWriter& MatWriter::operator=(MatWriter&&) noexcept = default;
MatWriter::~MatWriter() = default;

MatWriter MatWriter::Create(const std::string& path, MatCompression compression) {
  InstallMatioLogger();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->temp_path = fmt::format("{}.tmp-{}", path, static_cast<long>(getpid()));
  impl->compression =
      compression == MatCompression::kZlib ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  // A fixed header (matio's default holds the date) keeps the output byte-identical.
  g_matio_message.clear();
  impl->mat = Mat_CreateVer(impl->temp_path.c_str(), "MATLAB 5.0 MAT-file, written by posebench",
                            MAT_FT_MAT5);
  if (impl->mat == nullptr) {
    throw InputError(path, "", "cannot create the MAT file" + TakeMatioMessage());
  }
  return MatWriter(std::move(impl));
}

void MatWriter::WriteDouble(const std::string& name, std::span<const double> column_major,
                            std::vector<size_t> dims) {
  impl_->Add(name, MAT_C_DOUBLE, MAT_T_DOUBLE, std::move(dims), column_major.data(),
             column_major.size());
}
void MatWriter::WriteSingle(const std::string& name, std::span<const float> column_major,
                            std::vector<size_t> dims) {
  impl_->Add(name, MAT_C_SINGLE, MAT_T_SINGLE, std::move(dims), column_major.data(),
             column_major.size());
}
void MatWriter::WriteInt32(const std::string& name, std::span<const int32_t> column_major,
                           std::vector<size_t> dims) {
  impl_->Add(name, MAT_C_INT32, MAT_T_INT32, std::move(dims), column_major.data(),
             column_major.size());
}
void MatWriter::WriteUint8(const std::string& name, std::span<const uint8_t> column_major,
                           std::vector<size_t> dims) {
  impl_->Add(name, MAT_C_UINT8, MAT_T_UINT8, std::move(dims), column_major.data(),
             column_major.size());
}
void MatWriter::WriteUint16(const std::string& name, std::span<const uint16_t> column_major,
                            std::vector<size_t> dims) {
  impl_->Add(name, MAT_C_UINT16, MAT_T_UINT16, std::move(dims), column_major.data(),
             column_major.size());
}

namespace {
template <typename T>
std::vector<T> RoundTo(std::span<const double> values, const std::string& name) {
  std::vector<T> out(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double r = std::round(values[i]);
    POSEBENCH_CHECK_MSG(r >= static_cast<double>(std::numeric_limits<T>::min()) &&
                            r <= static_cast<double>(std::numeric_limits<T>::max()),
                        fmt::format("MAT variable '{}': value {} out of range", name, values[i]));
    out[i] = static_cast<T>(r);
  }
  return out;
}
}  // namespace

void MatWriter::WriteNumeric(const std::string& name, MatClass mat_class,
                             std::span<const double> column_major, std::vector<size_t> dims) {
  switch (mat_class) {
    case MatClass::kDouble:
      WriteDouble(name, column_major, std::move(dims));
      return;
    case MatClass::kSingle: {
      std::vector<float> values(column_major.begin(), column_major.end());
      for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(column_major[i]);
      WriteSingle(name, values, std::move(dims));
      return;
    }
    case MatClass::kInt32:
      WriteInt32(name, RoundTo<int32_t>(column_major, name), std::move(dims));
      return;
    case MatClass::kUint8:
      WriteUint8(name, RoundTo<uint8_t>(column_major, name), std::move(dims));
      return;
    case MatClass::kUint16:
      WriteUint16(name, RoundTo<uint16_t>(column_major, name), std::move(dims));
      return;
    default:
      POSEBENCH_CHECK_MSG(false, std::string("MatWriter::WriteNumeric: unsupported class ") +
                                     MatClassName(mat_class));
  }
}

void MatWriter::WriteString(const std::string& name, std::string_view text) {
  impl_->Add(name, MAT_C_CHAR, MAT_T_UINT8, {1, text.size()}, text.data(), text.size());
}

void MatWriter::WriteStringCell(const std::string& name, const std::vector<std::string>& texts,
                                std::vector<size_t> dims) {
  POSEBENCH_CHECK_MSG(impl_->mat != nullptr, "MatWriter used after Close(): " + impl_->path);
  POSEBENCH_CHECK_MSG(ValidMatlabName(name), "not a MATLAB variable name: '" + name + "'");
  POSEBENCH_CHECK_MSG(impl_->names.insert(name).second, "duplicate MAT variable '" + name + "'");
  if (dims.empty()) dims = {1, texts.size()};
  if (dims.size() == 1) dims.insert(dims.begin(), 1);
  POSEBENCH_CHECK_MSG(
      Product(dims) == texts.size(),
      fmt::format("MAT cell '{}': {} strings for dims {}", name, texts.size(), JoinDims(dims)));
  VarPtr cell(Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, static_cast<int>(dims.size()),
                            dims.data(), nullptr, 0));
  POSEBENCH_CHECK(cell != nullptr);
  for (size_t i = 0; i < texts.size(); ++i) {
    size_t string_dims[2] = {1, texts[i].size()};
    matvar_t* element =
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, string_dims,
                      texts[i].empty() ? nullptr : const_cast<char*>(texts[i].data()), 0);
    POSEBENCH_CHECK(element != nullptr);
    Mat_VarSetCell(cell.get(), static_cast<int>(i), element);  // the cell owns it now
  }
  impl_->Write(cell.get());
}

void MatWriter::Close() {
  POSEBENCH_CHECK_MSG(impl_->mat != nullptr, "MatWriter::Close() twice: " + impl_->path);
  const int close_status = Mat_Close(impl_->mat);
  impl_->mat = nullptr;
  std::error_code ec;
  if (close_status != 0) {
    std::filesystem::remove(impl_->temp_path, ec);
    throw InputError(impl_->path, "", "cannot finish writing the MAT file" + TakeMatioMessage());
  }
  std::filesystem::rename(impl_->temp_path, impl_->path, ec);
  if (ec) {
    std::filesystem::remove(impl_->temp_path, ec);
    throw InputError(impl_->path, "", "cannot rename the finished MAT file into place");
  }
}

const std::string& MatWriter::path() const { return impl_->path; }

}  // namespace posebench
