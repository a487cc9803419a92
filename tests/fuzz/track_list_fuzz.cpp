// Fuzzes the track-list reader (parse_track_list).
//
// A list names files that the reader loads from disk, relative to the list's folder. So that the
// target reads nothing but its own files, the list is parsed as if it lay in a private temporary
// folder holding a few small tracks and lists (a .sp, a .json, a nested list, lists that include
// themselves or each other, a list naming missing files, a subfolder), written once, and inputs
// naming anything outside it are skipped: a token that starts with '/' (an absolute path) or
// contains ".." (a step up). The list itself is not on disk, so it cannot name itself; only the
// folder's lists can. The folder is removed at exit.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/track_text.hpp"
#include "fuzz_support.hpp"
#include "vkspline/core/track.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kFiles[][2] = {
    {"a.sp", "4 0\n0 0 0\n1 0 0\n2 1 0\n3 1 1\n"},
    {"b.json",
     "{\"format\": \"vkspline-track\", \"version\": 1, \"curves\": [{\"basis\": \"bezier\",\n"
     " \"points\": [[0, 0, 0], [1, 2, 0], [3, 2, 0.5], [4, 0, 1]]}]}\n"},
    {"splines/c.sp", "3\n0 0 0\n0 1 0\n0 1 1\n"},
    {"nest.txt", "2\na.sp\nsplines/c.sp\n"},
    {"deep.txt", "2 nest.txt nest.txt\n"},
    {"self.txt", "1\nself.txt\n"},
    {"ping.txt", "1 pong.txt\n"},
    {"pong.txt", "1 ping.txt\n"},
    {"missing.txt", "1 nowhere.sp\n"},
    {"bad.sp", "2\n0 0 0\n"},
};

void remove_folder(const fs::path& folder) {
  std::error_code ec;
  fs::remove_all(folder, ec);
}

// The folder the list is read in, made on the first call.
const fs::path& folder() {
  static const fs::path made = [] {
    std::string pattern = (fs::temp_directory_path() / "vks_fuzz_list_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) vks::fuzz::finding("cannot make a temporary folder");
    const fs::path root(pattern);
    for (const auto& [name, text] : kFiles) {
      fs::create_directories((root / name).parent_path());
      std::ofstream(root / name, std::ios::binary) << text;
    }
    return root;
  }();
  static const struct Remover {
    ~Remover() { remove_folder(made); }
  } remover;
  return made;
}

// Whether every path the text could name stays inside the folder.
bool stays_inside(std::string_view text) {
  if (text.find("..") != std::string_view::npos) return false;
  text = vks::track_text::strip_bom(text);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool token_start = i == 0 || vks::track_text::is_space(text[i - 1]);
    if (token_start && text[i] == '/') return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vks;
  const std::string_view text = fuzz::as_text(data, size);
  if (!stays_inside(text)) return -1;  // not added to the corpus
  const LoadOptions options = fuzz::small_limits();
  const std::string file = (folder() / "fuzz.txt").string();
  try {
    const Track track = parse_track_list(text, file, options);
    fuzz::check(!track.curves.empty(), "parse_track_list accepted a list of no curves");
  } catch (const Error& error) {
    fuzz::check_refusal(error, text, file);  // a refusal
  }
  return 0;
}
