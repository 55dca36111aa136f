#include "loaders/mat/mat_v5_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"

namespace posebench::mat_v5 {
namespace {

// Bytes of a compressed element inflated to read its array header (flags, dims, name: a few
// dozen bytes for the arrays in practice); more is inflated only when a header is longer.
constexpr size_t kHeaderProbe = 512;
// Bytes read at once for headers and small variables: the small elements before and after a
// -meta.mat's vertmap, or a whole result file, come with one pread.
constexpr size_t kReadAhead = 16384;

// This thread's zlib stream, reset for a new stream; nullptr (and the message) when zlib could
// not set one up. One per thread instead of inflateInit and inflateEnd per call: each call would
// allocate zlib's state and its 32 KiB window and free them again, and a -meta.mat takes about 15
// calls: one per element header, two per variable read (docs/performance.md, "Seventh pass").
z_stream* ThreadInflater(std::string* message) {
  struct Inflater {
    z_stream z{};
    bool ok = inflateInit(&z) == Z_OK;
    Inflater() = default;
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;
    ~Inflater() {
      if (ok) inflateEnd(&z);
    }
  };
  thread_local Inflater inflater;
  if (!inflater.ok || inflateReset(&inflater.z) != Z_OK) {
    *message = "zlib: inflateInit failed";
    return nullptr;
  }
  return &inflater.z;
}

// Inflates `in` into `out` until `out` is full or the stream ends; returns the bytes written,
// or nullopt (and the zlib message) on corrupt data. A stream cut short is not an error here.
std::optional<size_t> Inflate(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size,
                              std::string* message) {
  z_stream* stream = ThreadInflater(message);
  if (stream == nullptr) return std::nullopt;
  z_stream& z = *stream;
  z.next_in = const_cast<Bytef*>(in);
  z.avail_in = static_cast<uInt>(in_size);
  z.next_out = out;
  z.avail_out = static_cast<uInt>(out_size);
  int rc = Z_OK;
  while (rc == Z_OK && z.avail_out > 0 && z.avail_in > 0) rc = inflate(&z, Z_NO_FLUSH);
  const size_t written = out_size - z.avail_out;
  if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
    *message = fmt::format("zlib: {}", z.msg != nullptr ? z.msg : "inflate failed");
    return std::nullopt;
  }
  return written;
}

// Inflates `in` into `out`, at most `want` bytes: false (and the zlib message, if any) when the
// data is corrupt, or when the stream is cut before either `want` bytes or its end. A complete
// stream may hold less than `want` (matio, posebench's MatWriter until issue 26, wrote compressed
// char arrays whose inner tag counts 8 bytes more than follow it; the header and data checks
// after this see the real length). `out` grows as the inflated data arrives (from 4x the stored
// size), so a corrupt declared size costs at most what the stream really holds.
bool InflateUpTo(const uint8_t* in, size_t in_size, size_t want, std::vector<uint8_t>& out,
                 std::string* message) {
  z_stream* stream = ThreadInflater(message);
  if (stream == nullptr) return false;
  z_stream& z = *stream;
  z.next_in = const_cast<Bytef*>(in);
  z.avail_in = static_cast<uInt>(in_size);
  out.assign(std::min(want, std::max<size_t>(4096, 4 * in_size)), 0);
  size_t done = 0;
  bool ok = true;
  bool ended = false;
  while (done < want) {
    if (done == out.size()) out.resize(std::min(want, 2 * out.size()));
    z.next_out = out.data() + done;
    z.avail_out = static_cast<uInt>(std::min<size_t>(out.size() - done, size_t{1} << 30));
    const uInt before = z.avail_out;
    const int rc = inflate(&z, Z_NO_FLUSH);
    done += before - z.avail_out;
    ended = rc == Z_STREAM_END;
    if (ended || rc == Z_BUF_ERROR) break;
    if (rc != Z_OK) {
      *message = fmt::format("zlib: {}", z.msg != nullptr ? z.msg : "inflate failed");
      ok = false;
      break;
    }
    if (z.avail_out > 0 && z.avail_in == 0) break;  // the input is used up
  }
  out.resize(done);
  return ok && (done == want || ended);
}

template <typename T>
void Convert(const uint8_t* p, size_t n, bool swap, double* out) {
  for (size_t i = 0; i < n; ++i) {
    T v;
    if (swap) {
      uint8_t b[sizeof(T)];
      for (size_t k = 0; k < sizeof(T); ++k) b[k] = p[i * sizeof(T) + sizeof(T) - 1 - k];
      std::memcpy(&v, b, sizeof(T));
    } else {
      std::memcpy(&v, p + i * sizeof(T), sizeof(T));
    }
    out[i] = static_cast<double>(v);
  }
}

}  // namespace

File::~File() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<uint8_t> File::ReadBytes(uint64_t offset, size_t n) const {
  // Served from the file's start or the read-ahead window when one holds the range; otherwise
  // one pread of at least kReadAhead bytes (docs/performance.md: a -meta.mat then costs 2
  // preads instead of 10).
  const auto from = [&](const std::vector<uint8_t>& bytes,
                        uint64_t at) -> std::optional<std::vector<uint8_t>> {
    if (offset < at || offset - at > bytes.size() || n > bytes.size() - (offset - at)) {
      return std::nullopt;
    }
    const auto first = bytes.begin() + static_cast<std::ptrdiff_t>(offset - at);
    return std::vector<uint8_t>(first, first + static_cast<std::ptrdiff_t>(n));
  };
  if (fd_ < 0) {  // OpenBytes: the bytes are all here
    const size_t at = static_cast<size_t>(std::min<uint64_t>(offset, memory_.size()));
    const auto first = memory_.begin() + static_cast<std::ptrdiff_t>(at);
    return std::vector<uint8_t>(
        first, first + static_cast<std::ptrdiff_t>(std::min(n, memory_.size() - at)));
  }
  if (auto bytes = from(head_, 0)) return std::move(*bytes);
  if (auto bytes = from(window_, window_offset_)) return std::move(*bytes);
  const size_t want =
      offset < size_
          ? static_cast<size_t>(std::min<uint64_t>(std::max(n, kReadAhead), size_ - offset))
          : 0;
  std::vector<uint8_t> bytes(want);
  size_t done = 0;
  while (done < want) {
    const ssize_t r =
        ::pread(fd_, bytes.data() + done, want - done, static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      throw InputError(path_, "", fmt::format("cannot read the file: {}", std::strerror(errno)));
    }
    if (r == 0) break;
    done += static_cast<size_t>(r);
  }
  bytes.resize(done);
  if (n >= kReadAhead) {  // a variable's data: read once, not kept
    bytes.resize(std::min(done, n));
    return bytes;
  }
  std::vector<uint8_t>& kept = offset == 0 && head_.empty() ? head_ : window_;
  kept = std::move(bytes);
  if (&kept == &window_) window_offset_ = offset;
  return std::vector<uint8_t>(kept.begin(),
                              kept.begin() + static_cast<std::ptrdiff_t>(std::min(done, n)));
}

std::unique_ptr<File> File::Open(const std::string& path, bool* absent) {
  const auto not_there = [&]() -> std::unique_ptr<File> {
    if (absent == nullptr) {
      throw InputError(path, "", "cannot open file (it does not exist or is not a regular file)");
    }
    *absent = true;
    return nullptr;
  };
  if (absent != nullptr) *absent = false;
  std::unique_ptr<File> file(new File());
  file->path_ = path;
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below); reads of a
  // regular file ignore the flag.
  file->fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (file->fd_ < 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR || error == ELOOP) return not_there();
    throw InputError(path, "", fmt::format("cannot open file: {}", std::strerror(error)));
  }
  struct stat st {};
  if (::fstat(file->fd_, &st) != 0) {
    throw InputError(path, "", fmt::format("cannot open file: {}", std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) return not_there();
  file->size_ = static_cast<uint64_t>(st.st_size);
  file->ReadElementTable();
  return file;
}

std::unique_ptr<File> File::OpenBytes(std::string_view bytes, const std::string& source) {
  std::unique_ptr<File> file(new File());
  file->path_ = source;
  file->memory_.assign(bytes);
  file->size_ = file->memory_.size();
  file->ReadElementTable();
  return file;
}

void File::ReadElementTable() {
  const std::vector<uint8_t> header = ReadBytes(0, 128);
  const std::optional<HeaderMark> mark = ReadHeaderMark(header);
  if (!mark || mark->version != kVersion5) {
    throw InputError(path_, "",
                     "expected a MAT v5 file (MATLAB save -v7 or -v6, scipy.io.savemat), got " +
                         DescribeNotMatV5(header, ReadBytes(512, 8), size_));
  }
  swap_ = mark->swap;
  uint64_t offset = 128;
  for (size_t element = 1; offset < size_; ++element) {
    // One pread for the tag and the start of the element, enough for its array header.
    size_t probe = kHeaderProbe;
    std::vector<uint8_t> chunk =
        ReadBytes(offset, static_cast<size_t>(std::min<uint64_t>(size_ - offset, 8 + probe)));
    const std::string unknown =
        fmt::format("element {} (cut inside its header, so its name is unknown)", element);
    if (chunk.size() < 8) {
      throw InputError(path_, unknown,
                       fmt::format("expected a complete MAT file, but it is truncated: the "
                                   "element starts at byte {} and needs at least its 8-byte tag, "
                                   "the file has {} bytes",
                                   offset, size_));
    }
    Variable v;
    v.offset = offset;
    v.type = Get32(chunk.data(), swap_);
    v.nbytes = Get32(chunk.data() + 4, swap_);
    uint64_t end = offset + 8 + v.nbytes;
    // Padding to 8 bytes counts from the element's own start (one that follows an unpadded
    // miCOMPRESSED element need not start at a multiple of 8).
    if (v.type != kMiCompressed) end += (8 - v.nbytes % 8) % 8;
    // The last uncompressed element may lack its padding.
    const bool fits = end <= size_ + (v.type != kMiCompressed ? 7 : 0);
    const uint64_t present = std::min<uint64_t>(v.nbytes, size_ - offset - 8);
    Parse parse = Parse::kCorrupt;
    std::string zlib_message;
    if (v.type == kMiMatrix || v.type == kMiCompressed) {
      while (true) {
        size_t real_part = 0;
        if (v.type == kMiMatrix) {
          parse = ParseHeader(chunk.data(), chunk.size(), swap_, v, real_part);
        } else {
          std::vector<uint8_t> out(probe);
          const auto n =
              Inflate(chunk.data() + 8, chunk.size() - 8, out.data(), out.size(), &zlib_message);
          parse = n ? ParseHeader(out.data(), *n, swap_, v, real_part) : Parse::kCorrupt;
        }
        if (parse != Parse::kNeedMore || chunk.size() - 8 >= present) break;
        probe *= 8;
        chunk = ReadBytes(offset, static_cast<size_t>(std::min<uint64_t>(present, probe) + 8));
      }
    }
    const std::string where = parse == Parse::kOk ? VariableLocation(v.name) : unknown;
    if (!fits) {
      throw InputError(
          path_, where,
          fmt::format("expected a complete MAT file, but it is truncated: the element starts at "
                      "byte {} and declares {} bytes (ending at byte {}), the file has {} bytes",
                      offset, v.nbytes, end, size_));
    }
    if (v.type == kMiMatrix || v.type == kMiCompressed) {
      if (parse != Parse::kOk) {
        throw InputError(path_, fmt::format("element {}", element),
                         fmt::format("expected a MATLAB array header (flags, dimensions, name), "
                                     "but it is corrupt{}",
                                     zlib_message.empty() ? "" : " (" + zlib_message + ")"));
      }
      variables_.push_back(std::move(v));
    }
    offset = end;
  }
}

const Variable* File::Find(const std::string& name) const {
  for (const Variable& v : variables_) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

std::vector<uint8_t> File::ReadMatrix(const Variable& variable) const {
  const auto corrupt = [&](const std::string& what) {
    return InputError(path_, VariableLocation(variable.name),
                      "cannot read its data (corrupt file): " + what);
  };
  std::vector<uint8_t> element = ReadBytes(variable.offset, size_t{8} + variable.nbytes);
  if (element.size() < size_t{8} + variable.nbytes) throw corrupt("the file ends inside it");
  if (variable.type != kMiCompressed) return element;
  std::string message;
  uint8_t tag[8];
  // The inner miMATRIX tag gives the inflated size.
  const auto n = Inflate(element.data() + 8, variable.nbytes, tag, 8, &message);
  if (!n || *n < 8) throw corrupt(message.empty() ? "short compressed data" : message);
  // deflate compresses at most 1032:1, so a larger declared size is a corrupt tag (and must
  // not become a huge allocation).
  const uint64_t inner = Get32(tag + 4, swap_);
  if (inner > uint64_t{1032} * variable.nbytes + 1024) {
    throw corrupt(fmt::format("its compressed data ({} bytes) declares {} bytes inflated",
                              variable.nbytes, inner));
  }
  std::vector<uint8_t> inflated;
  if (!InflateUpTo(element.data() + 8, variable.nbytes, size_t{8} + inner, inflated, &message) ||
      inflated.size() < 8) {
    throw corrupt(message.empty() ? "the compressed data ends early" : message);
  }
  return inflated;
}

std::vector<double> File::ReadReal(const Variable& variable) const {
  const std::vector<uint8_t> element = ReadMatrix(variable);
  const uint8_t* m = element.data();
  const size_t len = element.size();
  Variable header;
  size_t real_part = 0;
  if (ParseHeader(m, len, swap_, header, real_part) != Parse::kOk) {
    throw InputError(path_, VariableLocation(variable.name),
                     "cannot read its data (corrupt file): bad array header");
  }
  const size_t numel = Product(header.dims);
  if (numel == std::numeric_limits<size_t>::max()) {
    throw InputError(path_, VariableLocation(variable.name),
                     "cannot read its data (corrupt file): its dimensions overflow");
  }
  if (numel == 0) return {};
  if (numel > kMaxMatValues) {
    throw InputError(path_, VariableLocation(variable.name),
                     fmt::format("expected at most {} values (poses, boxes, camera data), got {}",
                                 kMaxMatValues, numel));
  }
  // Checked before allocating: the data must hold numel values.
  const auto real = ReadSubElement(m, len, real_part, swap_);
  const size_t type_size = real ? DataTypeSize(real->type) : 0;
  if (!real || type_size == 0 || real->nbytes / type_size < numel) {
    throw InputError(path_, VariableLocation(variable.name),
                     fmt::format("expected {} values of {} data, got {} bytes", numel,
                                 MatClassName(variable.mat_class), real ? real->nbytes : 0));
  }
  std::vector<double> values(numel);
  const uint8_t* p = m + real->data;
  switch (real->type) {
    case kMiInt8:
      Convert<int8_t>(p, numel, swap_, values.data());
      break;
    case kMiUint8:
      Convert<uint8_t>(p, numel, swap_, values.data());
      break;
    case kMiInt16:
      Convert<int16_t>(p, numel, swap_, values.data());
      break;
    case kMiUint16:
      Convert<uint16_t>(p, numel, swap_, values.data());
      break;
    case kMiInt32:
      Convert<int32_t>(p, numel, swap_, values.data());
      break;
    case kMiUint32:
      Convert<uint32_t>(p, numel, swap_, values.data());
      break;
    case kMiSingle:
      Convert<float>(p, numel, swap_, values.data());
      break;
    case kMiDouble:
      Convert<double>(p, numel, swap_, values.data());
      break;
    case kMiInt64:
      Convert<int64_t>(p, numel, swap_, values.data());
      break;
    case kMiUint64:
      Convert<uint64_t>(p, numel, swap_, values.data());
      break;
    default:
      POSEBENCH_CHECK(false);
  }
  return values;
}

}  // namespace posebench::mat_v5
