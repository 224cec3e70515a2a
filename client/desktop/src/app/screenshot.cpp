#include "app/screenshot.hpp"

#include <GL/gl.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "cdp/io/render.hpp"

namespace cdp::client {

void write_screenshot(const std::filesystem::path& file, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error("the window has no pixels to write to " + file.string());
  cv::Mat rgba(height, width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  if (glGetError() != GL_NO_ERROR)
    throw std::runtime_error("glReadPixels failed for " + file.string());
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // OpenGL's rows run bottom-up
  write_png(bgr, file);
}

}  // namespace cdp::client
