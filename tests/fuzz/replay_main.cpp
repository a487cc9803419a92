// Replays inputs through a fuzz target without libFuzzer: every regular file under the
// directories (or the files) given, in sorted order, goes to LLVMFuzzerTestOneInput once.
// Built with the ordinary compiler, so that ctest runs the corpus and every reproducer in the
// release build and under ASan + UBSan. A finding aborts (or the sanitizer stops the process);
// a path that does not exist or no input at all is an error, so that a moved corpus cannot
// pass by replaying nothing.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  std::size_t total = 0;
  for (int a = 1; a < argc; ++a) {
    const fs::path root(argv[a]);
    std::vector<fs::path> inputs;
    if (fs::is_directory(root)) {
      for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root)) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else if (fs::is_regular_file(root)) {
      inputs.push_back(root);
    } else {
      std::fprintf(stderr, "%s: no such file or directory\n", argv[a]);
      return 2;
    }
    std::sort(inputs.begin(), inputs.end());
    for (const fs::path& input : inputs) {
      std::ifstream in(input, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      if (!in.good() && !in.eof()) {
        std::fprintf(stderr, "%s: cannot read\n", input.c_str());
        return 2;
      }
      // Named before it runs, so that a crash's log says which input it was.
      std::fprintf(stderr, "replaying %s (%zu bytes)\n", input.c_str(), bytes.size());
      (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                   bytes.size());
    }
    std::printf("%s: %zu inputs replayed\n", argv[a], inputs.size());
    total += inputs.size();
  }
  if (total == 0) {
    std::fprintf(stderr, "no inputs to replay\n");
    return 2;
  }
  return 0;
}
