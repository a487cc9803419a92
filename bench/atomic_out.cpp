#include "atomic_out.hpp"

#include <sys/stat.h>

#include <string_view>

#include "core/atomic_file.hpp"

namespace vks::bench {

namespace {

constexpr std::string_view kFlag = "--benchmark_out";

}  // namespace

BenchmarkOut::BenchmarkOut(int& argc, char**& argv) {
  std::string destination;
  std::vector<std::string> kept;
  for (int i = 0; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (i > 0 && arg.starts_with(kFlag) && arg.size() > kFlag.size() && arg[kFlag.size()] == '=') {
      destination = std::string(arg.substr(kFlag.size() + 1));
    } else if (i > 0 && arg == kFlag && i + 1 < argc) {
      destination = argv[++i];
    } else {
      kept.emplace_back(arg);
    }
  }
  if (destination.empty()) return;  // no flag (or an empty name, which Google Benchmark ignores)
  file_ = std::make_unique<AtomicFile>(destination, true);
  // A device (/dev/null) is written in place: the flag as it was.
  kept.push_back(std::string(kFlag) + "=" +
                 (file_->temporary_path().empty() ? destination : file_->temporary_path()));
  strings_ = std::move(kept);
  for (std::string& s : strings_) args_.push_back(s.data());
  args_.push_back(nullptr);
  argc = static_cast<int>(strings_.size());
  argv = args_.data();
}

BenchmarkOut::~BenchmarkOut() = default;

void BenchmarkOut::commit() {
  if (file_ == nullptr) return;
  // Nothing written (--benchmark_list_tests, no benchmark matched): no results to keep, so the
  // previous FILE stays.
  struct stat written {};
  const std::string& temporary = file_->temporary_path();
  if (!temporary.empty() && stat(temporary.c_str(), &written) == 0 && written.st_size == 0) return;
  file_->commit();
}

}  // namespace vks::bench
