#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace vks {
namespace {

// The temporary files an interrupt must remove: fixed storage the signal handler reads
// without allocating (unlink is async-signal-safe). A tool writes one or two files at a time.
constexpr int kSlots = 8;
constexpr std::size_t kPathBytes = 4096;
std::array<std::array<char, kPathBytes>, kSlots> slot_paths{};
std::array<std::atomic<bool>, kSlots> slot_used{};

int claim_slot(const std::string& temporary) {
  if (temporary.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (slot_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(slot_paths[i].data(), temporary.c_str(), temporary.size() + 1);
      return i;
    }
  }
  return -1;  // more than kSlots at once: still atomic, only not removed on an interrupt
}

void release_slot(int slot) {
  if (slot >= 0) slot_used[slot].store(false);
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  for (int i = 0; i < kSlots; ++i) {
    if (slot_used[i].load()) unlink(slot_paths[i].data());
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(errno));
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path, bool binary) : path_(path) {
  struct stat existing {};
  const bool exists = stat(path.c_str(), &existing) == 0;
  if (exists && !S_ISREG(existing.st_mode)) {  // a device or a FIFO: written in place
    file_ = std::fopen(path.c_str(), binary ? "wb" : "w");
    if (file_ == nullptr) fail("cannot write", path);
    return;
  }
  const std::filesystem::path destination(path);
  const std::filesystem::path folder =
      destination.has_parent_path() ? destination.parent_path() : std::filesystem::path(".");
  std::string pattern = (folder / ("." + destination.filename().string() + ".XXXXXX")).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) fail("cannot write", path);
  // mkstemp makes the file 0600: give it what a plain create would (or the old file's mode).
  mode_t mode = 0666;
  if (exists) {
    mode = existing.st_mode & 07777;
  } else {
    const mode_t mask = umask(0);
    umask(mask);
    mode &= ~mask;
  }
  fchmod(fd, mode);
  temporary_ = pattern;
  slot_ = claim_slot(temporary_);
  file_ = fdopen(fd, binary ? "wb" : "w");
  if (file_ == nullptr) {
    const int error = errno;
    close(fd);
    discard();
    errno = error;
    fail("cannot write", path);
  }
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  discard();
}

void AtomicFile::discard() noexcept {
  if (!temporary_.empty()) unlink(temporary_.c_str());
  temporary_.clear();
  release_slot(slot_);
  slot_ = -1;
}

void AtomicFile::commit() {
  if (file_ == nullptr) throw std::runtime_error("'" + path_ + "' was already written");
  std::FILE* file = file_;
  file_ = nullptr;
  const bool flushed = std::fflush(file) == 0 && (temporary_.empty() || fsync(fileno(file)) == 0);
  const int flush_error = errno;
  const bool closed = std::fclose(file) == 0;
  if (!flushed || !closed) {
    if (!flushed) errno = flush_error;
    const int error = errno;
    discard();
    errno = error;
    fail("write to", path_);
  }
  if (temporary_.empty()) return;
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    discard();
    errno = error;
    fail("cannot replace", path_);
  }
  temporary_.clear();
  release_slot(slot_);
  slot_ = -1;
}

void install_interrupt_cleanup() {
  for (int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction current {};
    sigaction(signal_number, nullptr, &current);
    if (current.sa_handler == SIG_IGN) continue;  // inherited as ignored: keep it so
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&action.sa_mask);
    sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace vks
