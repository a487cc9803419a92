// A minimal PNG writer (8-bit RGBA, deflate "stored" blocks: no compression library needed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

// Writes `rgba` (width * height * 4 bytes, rows top to bottom) to `path`; false on an I/O error.
bool write_png(const std::string& path, std::uint32_t width, std::uint32_t height,
               const std::vector<std::uint8_t>& rgba);
