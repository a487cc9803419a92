// Files that are never half-written: the bytes go to a temporary file in the destination's
// folder, renamed over the destination only when complete. A failure midway (disk full, a
// device error, an exception) or an interrupt (SIGINT, SIGTERM: install_interrupt_cleanup)
// leaves no truncated file and never replaces an existing file with a partial one. Internal to
// the tools (apps/), not part of the installed API.
#pragma once

#include <cstdio>
#include <string>

namespace vks {

class AtomicFile {
 public:
  // A regular file (or a path that does not exist yet) is written through a temporary file
  // "<folder>/.<name>.XXXXXX"; anything else (a device such as /dev/null or /dev/full, a FIFO)
  // is written in place, since it cannot be replaced. Throws std::runtime_error naming the
  // path and the reason when the file cannot be created.
  AtomicFile(const std::string& path, bool binary);
  // Without commit(): closes and removes the temporary file; the destination is untouched.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* file() const { return file_; }
  const std::string& path() const { return path_; }
  // The temporary file's path, for a writer that opens it by name (Google Benchmark's
  // --benchmark_out); empty when the destination is written in place.
  const std::string& temporary_path() const { return temporary_; }
  // Flushes, syncs and closes the file, then renames it over the destination (keeping the
  // destination's permissions if it existed, else 0666 less the umask). Throws
  // std::runtime_error (the temporary file removed) on a write, sync or rename error.
  void commit();

 private:
  void discard() noexcept;

  std::string path_;
  std::string temporary_;  // empty: written in place
  std::FILE* file_ = nullptr;
  int slot_ = -1;  // its place in the interrupt cleanup list
};

// Installs SIGINT and SIGTERM handlers that remove every AtomicFile's temporary file and then
// end the process by the same signal (status 128 + signal in a shell: 130 for Ctrl-C). A signal
// the process inherited as ignored (a shell's background job) stays ignored. Call once, early
// in main.
void install_interrupt_cleanup();

}  // namespace vks
