// PNG output for headless frames (libpng), written atomically (temp file + rename).
#pragma once

#include <cstdint>

// `rgba`: width * height pixels, 4 bytes each, rows top to bottom, tightly packed.
// Writes RGB (alpha dropped). Returns false (with a message on stderr) on failure.
bool write_png_rgb(const char* path, uint32_t width, uint32_t height, const uint8_t* rgba);
