// Writers of the CLI's outputs: sample rows (CSV curve,segment,u,x,y,z,dx,dy,dz, or raw
// little-endian float32) and polyline vertices (CSV curve,segment,u,x,y,z).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::cli {

// A buffered output to a file or stdout that reports write errors instead of losing data. A
// file is written atomically (core/atomic_file.hpp): it appears, complete, at finish(), and an
// error or interrupt before that leaves what was there before.
class BufferedOutput {
 public:
  // path "-" or empty: standard output. Throws std::runtime_error when the file cannot be
  // created, naming it and the reason.
  BufferedOutput(const std::string& path, bool binary);
  ~BufferedOutput();
  BufferedOutput(const BufferedOutput&) = delete;
  BufferedOutput& operator=(const BufferedOutput&) = delete;

  void put(const char* bytes, std::size_t size);
  // Flushes and closes; throws std::runtime_error on a write error (disk full...).
  void finish();

 private:
  void flush_buffer();

  std::optional<AtomicFile> atomic_;  // a file; unset: standard output
  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::uint64_t written_ = 0;
  long long fail_after_ = -1;  // VKSPLINE_TEST_FAIL_WRITE_AFTER_BYTES; -1: never
};

enum class SampleFormat { Csv, Bin };

// Numbers are written as the shortest decimal that reads back to the same double (or
// float, for GPU rows), so values survive a round trip exactly.
class SampleWriter {
 public:
  SampleWriter(const std::string& path, SampleFormat format);

  void row(std::size_t curve, std::size_t segment, double u, const Vec3& position,
           const Vec3& derivative);
  // The same row from float32 values (GPU output) relative to `origin`: at the world origin
  // printed as floats, not widened noise; elsewhere the position is origin + position in
  // double (printed as a double: the float alone would lose the precision the origin kept).
  void row(std::size_t curve, std::size_t segment, double u, const Vec3& origin,
           const float position[3], const float derivative[3]);
  void finish() { out_.finish(); }
  std::uint64_t rows() const { return rows_; }

 private:
  BufferedOutput out_;
  SampleFormat format_;
  std::uint64_t rows_ = 0;
};

class VertexWriter {
 public:
  explicit VertexWriter(const std::string& path);
  void row(std::size_t curve, std::size_t segment, double u, const Vec3& position);
  // A GPU vertex relative to `origin`, printed as SampleWriter prints its rows.
  void row(std::size_t curve, std::size_t segment, double u, const Vec3& origin,
           const float position[3]);
  void finish() { out_.finish(); }
  std::uint64_t rows() const { return rows_; }

 private:
  BufferedOutput out_;
  std::uint64_t rows_ = 0;
};

// A writer made only when the first row is ready (so a run refused before it writes creates
// no file); a run that fails afterwards calls discard(), which drops the writer and with it
// its temporary file: the destination keeps what it held before (or stays absent), and a
// device written in place is left alone. Writer: constructible from the path, with finish()
// and rows().
template <typename Writer>
class LazyOutput {
 public:
  explicit LazyOutput(std::string path) : path_(std::move(path)) {}
  Writer& get() {
    if (!writer_) writer_.emplace(path_);
    return *writer_;
  }
  void finish() { get().finish(); }
  std::uint64_t rows() const { return writer_ ? writer_->rows() : 0; }
  bool to_stdout() const { return path_.empty() || path_ == "-"; }
  void discard() noexcept { writer_.reset(); }

 private:
  std::string path_;
  std::optional<Writer> writer_;
};

// The --backend of the commands that take cpu or gpu: true for gpu. Throws Error(BadInput)
// for another name, or for gpu in a vkspline built without the GPU backend.
bool gpu_backend(const std::string& backend);

}  // namespace vks::cli
