#include "loaders/mat/mat_file.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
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

MatClass FromMatio(const matvar_t& var) {
  switch (var.class_type) {
    case MAT_C_DOUBLE:
      return MatClass::kDouble;
    case MAT_C_SINGLE:
      return MatClass::kSingle;
    case MAT_C_INT8:
      return MatClass::kInt8;
    case MAT_C_UINT8:
      return MatClass::kUint8;
    case MAT_C_INT16:
      return MatClass::kInt16;
    case MAT_C_UINT16:
      return MatClass::kUint16;
    case MAT_C_INT32:
      return MatClass::kInt32;
    case MAT_C_UINT32:
      return MatClass::kUint32;
    case MAT_C_INT64:
      return MatClass::kInt64;
    case MAT_C_UINT64:
      return MatClass::kUint64;
    case MAT_C_CHAR:
      return MatClass::kChar;
    case MAT_C_CELL:
      return MatClass::kCell;
    case MAT_C_STRUCT:
      return MatClass::kStruct;
    default:
      return MatClass::kOther;
  }
}

bool IsNumeric(MatClass c) {
  return c != MatClass::kChar && c != MatClass::kCell && c != MatClass::kStruct &&
         c != MatClass::kOther;
}

std::vector<size_t> DimsOf(const matvar_t& var) {
  std::vector<size_t> dims;
  for (int d = 0; d < var.rank; ++d) dims.push_back(var.dims[d]);
  while (dims.size() < 2) dims.push_back(1);
  return dims;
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

template <typename T>
void Convert(const void* data, size_t n, std::vector<double>& out) {
  const T* typed = static_cast<const T*>(data);
  out.resize(n);
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<double>(typed[i]);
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

// matio opens whatever is not MAT v5 or v7.3 as MAT v4 and allocates each variable's name and
// data from its 20-byte header (type, mrows, ncols, imagf, namlen) before checking them against
// the file: fuzzed files asked for 1.6 and 2 GB there. Every v4 header is walked first and must
// fit in the file, in the byte order matio reads it (mat4.c, Mat_VarReadNextInfo4): the type
// word M*1000+O*100+P*10+T is read little-endian and byte-swapped when it is not in 0..4052; its
// digit M then says how the rest of that header is read (0 little-, 1 big-endian), whichever
// order the type word itself had (a fuzzed file's big-endian type 1 made matio read a
// little-endian name length of 1.9 GB).
static void CheckMat4Headers(const std::string& open_path, const std::string& path) {
  std::ifstream in(open_path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 20 || bytes.compare(0, 6, "MATLAB") == 0) return;  // matio decides
  const auto word = [&](size_t at, bool big) {
    uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k) {
      const auto byte = static_cast<unsigned char>(bytes[at + (big ? k : 3 - k)]);
      v = v << 8 | byte;
    }
    return v;
  };
  uint64_t offset = 0;
  for (int variable = 1; offset + 20 <= bytes.size(); ++variable) {
    uint32_t type = word(offset, false);
    if (type > 4052) type = __builtin_bswap32(type);
    const bool big = type / 1000 == 1;
    const uint64_t rows = word(offset + 4, big), cols = word(offset + 8, big);
    const uint64_t parts = word(offset + 12, big) != 0 ? 2 : 1;
    const uint64_t name_length = word(offset + 16, big);
    static constexpr uint64_t kSize[] = {8, 4, 4, 2, 2, 1};
    const uint32_t p = type / 10 % 10;
    const uint64_t element = p < 6 ? kSize[p] : 8;
    const uint64_t left = bytes.size() - offset - 20;
    const bool fits = name_length <= left && rows <= left && cols <= left && rows * cols <= left &&
                      rows * cols * element * parts <= left - name_length;
    if (type > 4052 || type / 1000 > 1 || !fits) {
      throw InputError(path, fmt::format("variable {}", variable),
                       fmt::format("expected a MAT file, but as MAT v4 its header (type {}, {}x{}, "
                                   "name length {}) does not fit in the file's {} bytes",
                                   type, rows, cols, name_length, bytes.size()));
    }
    offset += 20 + name_length + rows * cols * element * parts;
  }
}

// ---------------------------------------------------------------------------------------------
// MatFile

struct MatFile::Impl {
  std::string path;       // named in every message
  std::string open_path;  // opened: `path`, or /proc/self/fd/N of OpenBytes' memory file
  int memory_fd = -1;     // OpenBytes' memory file, closed with the MatFile
  // MAT v5 files (every YCB-Video file) are listed and read by the direct reader
  // (loaders/mat/mat_v5_reader.h: numeric, char and cell-of-string variables); matio is opened only
  // for MAT v4 and v7.3 files.
  std::unique_ptr<mat_v5::File> v5;
  mat_t* mat = nullptr;
  std::vector<std::string> variables_read;

  ~Impl() {
    if (mat != nullptr) Mat_Close(mat);
    if (memory_fd >= 0) ::close(memory_fd);
  }

  void OpenMatio() {
    if (mat != nullptr) return;
    g_matio_message.clear();
    mat = Mat_Open(open_path.c_str(), MAT_ACC_RDONLY);
    if (mat == nullptr) {
      throw InputError(path, "",
                       "expected a MAT file (MATLAB v4/v5/v7.3), but matio cannot open it: not a "
                       "MAT file, or truncated" +
                           TakeMatioMessage());
    }
  }

  [[noreturn]] void ThrowAbsent(const std::string& name) {
    std::string present;
    for (const std::string& n : Names()) {
      if (!present.empty()) present += ", ";
      present += n;
    }
    throw InputError(path, VariableLocation(name),
                     fmt::format("expected the variable, but the file has no such variable "
                                 "(variables present: {})",
                                 present.empty() ? "none" : present));
  }

  // A header claiming more elements than its stored bytes can hold (2^40 of them, say) is
  // refused before matio allocates for them: every element of a dense, char, cell or struct
  // array takes at least one stored byte, and deflate expands at most 1032:1. Sparse arrays
  // (MatClass::kOther) store only their non-zeros and are not bounded by their dimensions.
  void CheckDeclaredSize(const std::string& name, const std::vector<size_t>& dims,
                         MatClass mat_class, uint64_t stored_bytes, bool compressed) {
    if (mat_class == MatClass::kOther) return;
    const uint64_t numel = Product(dims);
    const uint64_t max_numel = compressed ? uint64_t{1032} * stored_bytes + 1024 : stored_bytes;
    if (numel > max_numel) {
      throw InputError(path, VariableLocation(name),
                       fmt::format("cannot read its data (corrupt file): it declares {} {} "
                                   "elements, more than its {} stored bytes can hold",
                                   JoinDims(dims), MatClassName(mat_class), stored_bytes));
    }
  }

  // MAT v4 / v7.3 only: the variable's data through Mat_VarRead (only it is decompressed).
  VarPtr Read(const std::string& name) {
    POSEBENCH_CHECK(v5 == nullptr);
    variables_read.push_back(name);
    if (VarPtr info = ReadInfo(name); info != nullptr) {
      // MAT v4 is stored uncompressed; v7.3 (HDF5) may be compressed.
      std::error_code ec;
      const uintmax_t size = std::filesystem::file_size(open_path, ec);
      CheckDeclaredSize(name, DimsOf(*info), FromMatio(*info), ec ? 0 : size,
                        Mat_GetVersion(mat) == MAT_FT_MAT73);
    }
    OpenMatio();
    g_matio_message.clear();
    VarPtr var(Mat_VarRead(mat, name.c_str()));
    std::string matio = TakeMatioMessage();
    if (var != nullptr && matio.empty()) return var;
    var.reset();
    const std::vector<std::string> names = Names();
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw InputError(path, VariableLocation(name), "cannot read its data (corrupt file)" + matio);
    }
    ThrowAbsent(name);
  }

  VarPtr ReadInfo(const std::string& name) {
    OpenMatio();
    g_matio_message.clear();
    return VarPtr(Mat_VarReadInfo(mat, name.c_str()));
  }

  std::vector<std::string> Names() {
    std::vector<std::string> names;
    if (v5 != nullptr) {
      for (const mat_v5::Variable& v : v5->variables()) names.push_back(v.name);
      return names;
    }
    OpenMatio();
    if (Mat_Rewind(mat) != 0) return names;
    while (true) {
      VarPtr var(Mat_VarReadNextInfo(mat));
      if (var == nullptr) break;
      if (var->name != nullptr) names.emplace_back(var->name);
    }
    Mat_Rewind(mat);
    return names;
  }
};

MatFile::MatFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MatFile::MatFile(MatFile&&) noexcept = default;
MatFile& MatFile::operator=(MatFile&&) noexcept = default;
MatFile::~MatFile() = default;

MatFile MatFile::Open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->open_path = path;
  return std::move(*Open(std::move(impl), nullptr));
}

std::optional<MatFile> MatFile::OpenIfPresent(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->open_path = path;
  bool absent = false;
  std::optional<MatFile> file = Open(std::move(impl), &absent);
  if (absent) return std::nullopt;
  return file;
}

MatFile MatFile::OpenBytes(std::string_view bytes, const std::string& source) {
  auto impl = std::make_unique<Impl>();
  impl->path = source;
  // matio reads only from a named file: a memory file (memfd) gives the bytes one, with no disk
  // write and nothing left behind.
  impl->memory_fd = ::memfd_create("posebench-mat", MFD_CLOEXEC);
  if (impl->memory_fd < 0) {
    throw InputError(source, "", fmt::format("cannot hold the bytes: {}", std::strerror(errno)));
  }
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(impl->memory_fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(source, "", fmt::format("cannot hold the bytes: {}", std::strerror(errno)));
    }
    done += static_cast<size_t>(n);
  }
  impl->open_path = fmt::format("/proc/self/fd/{}", impl->memory_fd);
  return std::move(*Open(std::move(impl), nullptr));
}

std::optional<MatFile> MatFile::Open(std::unique_ptr<Impl> impl, bool* absent) {
  InstallMatioLogger();
  const std::string& path = impl->path;
  // A MAT v5 file: its element table is read and checked (a truncation anywhere is an error
  // naming the variable that is cut) without matio. The v5 reader also opens every other file
  // first, so a path that is absent or not a regular file is reported by it, for every version.
  impl->v5 = mat_v5::File::Open(impl->open_path, path, absent);
  if (absent != nullptr && *absent) return std::nullopt;
  if (impl->v5 != nullptr) return MatFile(std::move(impl));
  CheckMat4Headers(impl->open_path, path);
  impl->OpenMatio();
  if (Mat_GetVersion(impl->mat) == MAT_FT_MAT4 && impl->Names().empty()) {
    // matio opens any file it cannot otherwise place (an empty one included) as MAT v4.
    throw InputError(path, "", "expected a MAT file, got an empty file or one without variables");
  }
  return MatFile(std::move(impl));
}

const std::string& MatFile::path() const { return impl_->path; }

bool MatFile::Has(const std::string& name) {
  if (impl_->v5 != nullptr) return impl_->v5->Find(name) != nullptr;
  return impl_->ReadInfo(name) != nullptr;
}

std::vector<std::string> MatFile::VariableNames() { return impl_->Names(); }

MatClass MatFile::ClassOf(const std::string& name) {
  if (impl_->v5 != nullptr) {
    const mat_v5::Variable* v = impl_->v5->Find(name);
    if (v == nullptr) {
      throw InputError(impl_->path, VariableLocation(name),
                       "expected the variable, but it is absent");
    }
    return v->mat_class;
  }
  VarPtr info = impl_->ReadInfo(name);
  if (info == nullptr) {
    throw InputError(impl_->path, VariableLocation(name),
                     "expected the variable, but it is absent");
  }
  return FromMatio(*info);
}

MatArray MatFile::ReadNumeric(const std::string& name) {
  if (impl_->v5 != nullptr) {
    impl_->variables_read.push_back(name);
    const mat_v5::Variable* v = impl_->v5->Find(name);
    if (v == nullptr) impl_->ThrowAbsent(name);
    MatArray out;
    out.name = name;
    out.mat_class = v->mat_class;
    out.dims = v->dims;
    if (!IsNumeric(out.mat_class) || v->is_complex) {
      throw InputError(impl_->path, VariableLocation(name),
                       fmt::format("expected a real numeric array, got {}{} {}", out.DimsString(),
                                   v->is_complex ? " complex" : "", MatClassName(out.mat_class)));
    }
    out.values = impl_->v5->ReadReal(*v);
    return out;
  }
  VarPtr var = impl_->Read(name);
  MatArray out;
  out.name = name;
  out.mat_class = FromMatio(*var);
  out.dims = DimsOf(*var);
  if (!IsNumeric(out.mat_class) || var->isComplex != 0) {
    throw InputError(
        impl_->path, VariableLocation(name),
        fmt::format("expected a real numeric array, got {}{} {}", out.DimsString(),
                    var->isComplex != 0 ? " complex" : "", MatClassName(out.mat_class)));
  }
  const size_t n = Product(out.dims);
  if (n == 0) return out;
  if (n > kMaxMatValues) {  // also keeps n * element_size below from overflowing
    throw InputError(impl_->path, VariableLocation(name),
                     fmt::format("expected at most {} values (poses, boxes, camera data), got {}",
                                 kMaxMatValues, n));
  }
  const size_t element_size = Mat_SizeOfClass(var->class_type);
  if (var->data == nullptr || element_size == 0 || var->nbytes < n * element_size) {
    throw InputError(impl_->path, VariableLocation(name),
                     fmt::format("expected {} values of {} data, got {} bytes", n,
                                 MatClassName(out.mat_class), var->nbytes));
  }
  switch (out.mat_class) {
    case MatClass::kDouble:
      Convert<double>(var->data, n, out.values);
      break;
    case MatClass::kSingle:
      Convert<float>(var->data, n, out.values);
      break;
    case MatClass::kInt8:
      Convert<int8_t>(var->data, n, out.values);
      break;
    case MatClass::kUint8:
      Convert<uint8_t>(var->data, n, out.values);
      break;
    case MatClass::kInt16:
      Convert<int16_t>(var->data, n, out.values);
      break;
    case MatClass::kUint16:
      Convert<uint16_t>(var->data, n, out.values);
      break;
    case MatClass::kInt32:
      Convert<int32_t>(var->data, n, out.values);
      break;
    case MatClass::kUint32:
      Convert<uint32_t>(var->data, n, out.values);
      break;
    case MatClass::kInt64:
      Convert<int64_t>(var->data, n, out.values);
      break;
    case MatClass::kUint64:
      Convert<uint64_t>(var->data, n, out.values);
      break;
    default:
      POSEBENCH_CHECK(false);
  }
  return out;
}

MatArray MatFile::ReadNumeric(const std::string& name, std::initializer_list<long> shape,
                              std::initializer_list<MatClass> classes) {
  MatArray array = ReadNumeric(name);
  const bool class_ok = classes.size() == 0 ||
                        std::find(classes.begin(), classes.end(), array.mat_class) != classes.end();
  if (!class_ok || !array.Matches(shape)) {
    throw InputError(impl_->path, VariableLocation(name),
                     fmt::format("expected {} {}, got {} {}", ShapeString(shape),
                                 classes.size() == 0 ? "numeric" : DescribeClasses(classes),
                                 array.DimsString(), MatClassName(array.mat_class)));
  }
  return array;
}

namespace {

// The characters of a char matvar_t (MAT v4 / v7.3), column-major; nullopt when the encoding is
// not one byte or one UTF-16 unit per character, checked against matio's bytes before allocating.
std::optional<std::string> CharData(const matvar_t& var) {
  const size_t n = Product(DimsOf(var));
  if (n == 0) return std::string();
  if (var.data == nullptr) return std::nullopt;
  switch (var.data_type) {
    case MAT_T_UINT8:
    case MAT_T_INT8:
    case MAT_T_UTF8: {
      if (var.nbytes != n) return std::nullopt;
      std::string out(n, ' ');
      std::memcpy(out.data(), var.data, n);
      return out;
    }
    case MAT_T_UINT16:
    case MAT_T_INT16:
    case MAT_T_UTF16: {
      if (var.nbytes % 2 != 0 || var.nbytes / 2 != n) return std::nullopt;
      std::string out(n, ' ');
      const uint16_t* units = static_cast<const uint16_t*>(var.data);
      for (size_t i = 0; i < n; ++i) {
        if (units[i] > 127) return std::nullopt;
        out[i] = static_cast<char>(units[i]);
      }
      return out;
    }
    default:
      return std::nullopt;
  }
}

// The rows of an M x L char array, trailing spaces removed; a 1xL or Lx1 array is one string.
// An M x 0 array is M empty strings, so M is bounded by `max_rows` (the bytes that hold it).
std::optional<std::vector<std::string>> CharRows(const matvar_t& var, uint64_t max_rows) {
  const std::optional<std::string> data = CharData(var);
  if (!data) return std::nullopt;
  const std::vector<size_t> dims = DimsOf(var);
  if (dims.size() != 2) return std::nullopt;
  if (dims[1] == 0 && dims[0] > std::max<uint64_t>(max_rows, 1)) return std::nullopt;
  if (dims[1] == 1 || dims[0] == 1) return std::vector<std::string>{*data};
  std::vector<std::string> rows(dims[0]);
  for (size_t r = 0; r < dims[0]; ++r) {
    for (size_t c = 0; c < dims[1]; ++c) rows[r] += (*data)[r + dims[0] * c];
    rows[r].erase(rows[r].find_last_not_of(' ') + 1);
  }
  return rows;
}

}  // namespace

std::vector<std::string> MatFile::ReadStrings(const std::string& name) {
  if (impl_->v5 != nullptr) {
    impl_->variables_read.push_back(name);
    const mat_v5::Variable* v = impl_->v5->Find(name);
    if (v == nullptr) impl_->ThrowAbsent(name);
    return impl_->v5->ReadStrings(*v);
  }
  VarPtr var = impl_->Read(name);
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(impl_->open_path, ec), max_rows = ec ? 0 : size;
  const MatClass mat_class = FromMatio(*var);
  const std::string got = JoinDims(DimsOf(*var)) + " " + MatClassName(mat_class);
  if (mat_class == MatClass::kChar) {
    auto rows = CharRows(*var, max_rows);
    if (!rows) {
      throw InputError(impl_->path, VariableLocation(name),
                       fmt::format("expected an ASCII char array (a string or rows of strings), "
                                   "got {}",
                                   got));
    }
    return *rows;
  }
  if (mat_class == MatClass::kCell) {
    const size_t n = Product(DimsOf(*var));
    std::vector<std::string> out;
    for (size_t i = 0; i < n; ++i) {
      const matvar_t* cell = Mat_VarGetCell(var.get(), static_cast<int>(i));
      std::optional<std::vector<std::string>> rows;
      if (cell != nullptr && cell->class_type == MAT_C_CHAR) rows = CharRows(*cell, max_rows);
      if (!rows || rows->size() != 1) {
        throw InputError(impl_->path, VariableLocation(name),
                         fmt::format("expected a cell array of strings, element {} is not a "
                                     "string (1xL char)",
                                     i + 1));
      }
      out.push_back((*rows)[0]);
    }
    return out;
  }
  throw InputError(impl_->path, VariableLocation(name),
                   fmt::format("expected a char array or a cell array of strings, got {}", got));
}

std::string MatFile::ReadString(const std::string& name) {
  std::vector<std::string> strings = ReadStrings(name);
  if (strings.size() != 1) {
    throw InputError(impl_->path, VariableLocation(name),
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
