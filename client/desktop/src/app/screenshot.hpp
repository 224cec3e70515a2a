#pragma once
// The framebuffer of the current frame as a PNG (glReadPixels, then OpenCV's encoder through
// the engine's write_png).

#include <filesystem>

namespace cdp::client {

// Reads the back buffer (width x height pixels) and writes it; throws std::runtime_error (or the
// engine's error for a bad path) naming the file.
void write_screenshot(const std::filesystem::path& file, int width, int height);

}  // namespace cdp::client
