#include "sample_writer.hpp"

#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <span>
#include <stdexcept>

#include "vkspline/core/error.hpp"

namespace vks::cli {
namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
static_assert(std::endian::native == std::endian::little,
              "the binary sample format is little-endian; add a byte swap for this target");

// One CSV line: curve, segment, u, then the values and the more values; each number the
// shortest round-trip decimal of its type. The longest line (nine numbers of at most 24
// characters) fits with room to spare.
template <typename T, typename U = T>
void put_csv_line(BufferedOutput& out, std::size_t curve, std::size_t segment, double u,
                  std::span<const T> values, std::span<const U> more = {}) {
  char line[512];
  char* const end = line + sizeof(line) - 1;  // one byte kept for the newline
  char* p = std::to_chars(line, end, curve).ptr;
  auto field = [&](auto value) {
    if (p == end) return;
    *p++ = ',';
    p = std::to_chars(p, end, value).ptr;
  };
  field(segment);
  field(u);
  for (T value : values) field(value);
  for (U value : more) field(value);
  *p++ = '\n';
  out.put(line, static_cast<std::size_t>(p - line));
}

}  // namespace

BufferedOutput::BufferedOutput(const std::string& path, bool binary)
    : path_(path.empty() ? "-" : path), buffer_(kBufferBytes) {
  // The tests' fault injection: a write that fails once this many bytes have gone out.
  if (const char* after = std::getenv("VKSPLINE_TEST_FAIL_WRITE_AFTER_BYTES"); after != nullptr) {
    fail_after_ = std::strtoll(after, nullptr, 10);
  }
  if (path_ == "-") {
    file_ = stdout;
    return;
  }
  atomic_.emplace(path_, binary);
  file_ = atomic_->file();
}

BufferedOutput::~BufferedOutput() = default;  // unfinished: the temporary file goes

void BufferedOutput::put(const char* bytes, std::size_t size) {
  if (used_ + size > buffer_.size()) flush_buffer();
  std::memcpy(buffer_.data() + used_, bytes, size);
  used_ += size;
}

void BufferedOutput::flush_buffer() {
  if (used_ > 0 && fail_after_ >= 0 && written_ + used_ > static_cast<std::uint64_t>(fail_after_)) {
    throw std::runtime_error("write to '" + path_ + "' failed: an injected failure after " +
                             std::to_string(written_) +
                             " bytes (VKSPLINE_TEST_FAIL_WRITE_AFTER_BYTES)");
  }
  if (used_ > 0 && std::fwrite(buffer_.data(), 1, used_, file_) != used_) {
    throw std::runtime_error("write to '" + path_ + "' failed: " + std::strerror(errno));
  }
  written_ += used_;
  used_ = 0;
}

void BufferedOutput::finish() {
  flush_buffer();
  if (atomic_) {
    file_ = nullptr;
    atomic_->commit();  // flushed, synced, renamed into place
    return;
  }
  if (std::fflush(file_) != 0) {
    throw std::runtime_error("write to '" + path_ + "' failed: " + std::strerror(errno));
  }
}

SampleWriter::SampleWriter(const std::string& path, SampleFormat format)
    : out_(path, format == SampleFormat::Bin), format_(format) {
  if (format_ == SampleFormat::Csv) {
    static constexpr char kHeader[] = "curve,segment,u,x,y,z,dx,dy,dz\n";
    out_.put(kHeader, sizeof(kHeader) - 1);
  }
}

void SampleWriter::row(std::size_t curve, std::size_t segment, double u, const Vec3& p,
                       const Vec3& d) {
  if (format_ == SampleFormat::Bin) {
    const float position[3] = {static_cast<float>(p.x), static_cast<float>(p.y),
                               static_cast<float>(p.z)};
    const float derivative[3] = {static_cast<float>(d.x), static_cast<float>(d.y),
                                 static_cast<float>(d.z)};
    row(curve, segment, u, Vec3(0.0), position, derivative);
    return;
  }
  const double values[6] = {p.x, p.y, p.z, d.x, d.y, d.z};
  put_csv_line<double>(out_, curve, segment, u, values);
  ++rows_;
}

void SampleWriter::row(std::size_t curve, std::size_t segment, double u, const Vec3& origin,
                       const float p[3], const float d[3]) {
  if (origin != Vec3(0.0)) {
    const Vec3 world = origin + Vec3(p[0], p[1], p[2]);
    const double position[3] = {world.x, world.y, world.z};
    if (format_ == SampleFormat::Csv) {
      put_csv_line<double, float>(out_, curve, segment, u, position, std::span(d, 3));
    } else {
      const float values[6] = {static_cast<float>(world.x),
                               static_cast<float>(world.y),
                               static_cast<float>(world.z),
                               d[0],
                               d[1],
                               d[2]};
      out_.put(reinterpret_cast<const char*>(values), sizeof(values));
    }
    ++rows_;
    return;
  }
  const float values[6] = {p[0], p[1], p[2], d[0], d[1], d[2]};
  if (format_ == SampleFormat::Csv) {
    put_csv_line<float>(out_, curve, segment, u, values);
  } else {
    out_.put(reinterpret_cast<const char*>(values), sizeof(values));
  }
  ++rows_;
}

VertexWriter::VertexWriter(const std::string& path) : out_(path, false) {
  static constexpr char kHeader[] = "curve,segment,u,x,y,z\n";
  out_.put(kHeader, sizeof(kHeader) - 1);
}

void VertexWriter::row(std::size_t curve, std::size_t segment, double u, const Vec3& p) {
  const double values[3] = {p.x, p.y, p.z};
  put_csv_line<double>(out_, curve, segment, u, values);
  ++rows_;
}

void VertexWriter::row(std::size_t curve, std::size_t segment, double u, const Vec3& origin,
                       const float p[3]) {
  if (origin != Vec3(0.0)) {
    row(curve, segment, u, origin + Vec3(p[0], p[1], p[2]));
    return;
  }
  put_csv_line<float>(out_, curve, segment, u, std::span<const float>(p, 3));
  ++rows_;
}

bool gpu_backend(const std::string& backend) {
  const bool gpu = backend == "gpu";
  if (!gpu && backend != "cpu") {
    throw_bad_input("unknown backend '" + backend + "'; expected cpu or gpu");
  }
#ifndef VKSPLINE_HAVE_GPU
  if (gpu) throw_bad_input("this vkspline was built without the GPU backend");
#endif
  return gpu;
}

}  // namespace vks::cli
