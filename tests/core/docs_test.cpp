// The documents name what the code has: README.md every basis and every track-file key (and
// include/vkspline/core/track.hpp's format comment every key),
// docs/SUBDIVISION.md every subdivision mode, docs/CONTRIBUTING.md its five checklists. A
// basis, key or mode added without its documentation fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mode_examples.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/core/track_schema.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_doc(const std::string& relative) {
  std::ifstream in(fs::path(VKS_SOURCE_DIR) / relative, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The part of `text` from the line starting with `heading` to the next heading of its level.
std::string section(const std::string& text, const std::string& heading) {
  const std::size_t start = text.find("\n" + heading + "\n");
  if (start == std::string::npos) return "";
  const std::string level = heading.substr(0, heading.find(' ') + 1);
  const std::size_t end = text.find("\n" + level, start + heading.size() + 1);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

bool mentions_key(const std::string& text, std::string_view key) {
  const std::string k(key);
  return text.find("`" + k + "`") != std::string::npos ||
         text.find("`\"" + k + "\"`") != std::string::npos ||
         text.find("\"" + k + "\":") != std::string::npos;
}

}  // namespace

TEST(Docs, readme_names_every_basis) {
  const std::string readme = read_doc("README.md");
  const std::size_t line = readme.find("- Basis names:");
  ASSERT_NE(line, std::string::npos);
  const std::string names = readme.substr(line, readme.find('\n', line) - line);
  for (vks::BasisType basis : vks::kAllBases) {
    EXPECT_NE(names.find("`" + std::string(vks::basis_name(basis)) + "`"), std::string::npos)
        << "README.md's \"Basis names\" line lacks " << vks::basis_name(basis);
  }
}

TEST(Docs, readme_documents_every_track_file_key) {
  const std::string tracks = section(read_doc("README.md"), "## Track files");
  ASSERT_FALSE(tracks.empty());
  for (std::string_view key : vks::track_schema::kTopKeys) {
    EXPECT_TRUE(mentions_key(tracks, key)) << "README.md's Track files lacks \"" << key << "\"";
  }
  for (std::string_view key : vks::track_schema::kCurveKeyNames) {
    EXPECT_TRUE(mentions_key(tracks, key)) << "README.md's Track files lacks \"" << key << "\"";
  }
}

// track.hpp's opening comment describes the format key by key, for readers of the code.
TEST(Docs, track_hpp_documents_every_track_file_key) {
  const std::string header = read_doc("include/vkspline/core/track.hpp");
  const std::string comment = header.substr(0, header.find("#pragma once"));
  for (std::string_view key : vks::track_schema::kCurveKeyNames) {
    EXPECT_NE(comment.find("\"" + std::string(key) + "\""), std::string::npos)
        << "include/vkspline/core/track.hpp's format comment lacks \"" << key << "\"";
  }
}

TEST(Docs, subdivision_md_describes_every_mode) {
  const std::string doc = read_doc("docs/SUBDIVISION.md");
  for (vks::SubdivisionMode mode : vks::kAllSubdivisionModes) {
    // Each mode's paragraph opens with its name in bold.
    const std::string name = vks::testing::mode_spelling(mode);
    const bool described = doc.find("**" + name + " ") != std::string::npos ||
                           doc.find("**" + name + ",") != std::string::npos;
    EXPECT_TRUE(described) << "docs/SUBDIVISION.md has no paragraph for " << name;
  }
}

TEST(Docs, contributing_md_has_the_five_checklists) {
  const std::string doc = read_doc("docs/CONTRIBUTING.md");
  for (const char* heading :
       {"## Add a uniform basis", "## Add an adaptive mode", "## Add a GPU pass",
        "## Add a track-file field", "## Add a benchmark"}) {
    EXPECT_FALSE(section(doc, heading).empty()) << "docs/CONTRIBUTING.md lacks " << heading;
  }
}
