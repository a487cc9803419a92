// PLACEHOLDER: being written (track loaders). Replaced before the first commit.
#include "core/track.hpp"
namespace vks {
TrackError::TrackError(std::string file, std::size_t line, std::string message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
      file_(std::move(file)), line_(line), message_(std::move(message)) {}
Track load_track(const std::filesystem::path& path, const LoadOptions&) {
  throw TrackError(path.string(), 0, "not yet implemented");
}
}  // namespace vks
