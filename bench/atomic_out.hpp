// Google Benchmark writes --benchmark_out=FILE as the runs finish, so a run that is
// interrupted or fails would leave a truncated JSON where the last good one was. BenchmarkOut
// points the flag at a temporary file beside FILE (core/atomic_file.hpp) and renames it over
// FILE only when every run has finished: FILE is the previous run's or this run's, whole.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace vks {
class AtomicFile;
}

namespace vks::bench {

class BenchmarkOut {
 public:
  // Finds --benchmark_out=FILE (or "--benchmark_out FILE"; the last one counts, as for Google
  // Benchmark) in argv and rewrites it to the temporary file; argv then points into this
  // object, which must outlive its use. Throws std::runtime_error when the temporary file
  // cannot be created beside FILE.
  BenchmarkOut(int& argc, char**& argv);
  // Without commit(): the temporary file is removed, FILE untouched.
  ~BenchmarkOut();
  BenchmarkOut(const BenchmarkOut&) = delete;
  BenchmarkOut& operator=(const BenchmarkOut&) = delete;

  // After RunSpecifiedBenchmarks (which has closed the file): renames it over FILE, unless
  // nothing was written (--benchmark_list_tests, no benchmark matched), which leaves FILE as it
  // was. Throws std::runtime_error when the rename fails. Nothing to do without the flag.
  void commit();

 private:
  std::unique_ptr<AtomicFile> file_;
  std::vector<std::string> strings_;
  std::vector<char*> args_;
};

}  // namespace vks::bench
