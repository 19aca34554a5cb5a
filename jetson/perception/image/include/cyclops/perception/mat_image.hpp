#pragma once

// Between OpenCV's cv::Mat and the interfaces' Image, without copying pixels: a camera driver
// shares its cv::Mat as an Image (the Image keeps the Mat's buffer alive), and perception views
// an Image as a cv::Mat header for as long as the Image lives.

#include <opencv2/core/mat.hpp>
#include <utility>

#include "cyclops/interfaces/image.hpp"

namespace cyclops::perception {

// `mat` must be 8-bit with 1 or 3 channels; an empty Mat gives an empty Image.
inline Image ShareMat(cv::Mat mat) {
  Image image;
  if (mat.empty()) {
    return image;
  }
  image.rows = mat.rows;
  image.cols = mat.cols;
  image.channels = mat.channels();
  image.step_bytes = mat.step[0];
  const std::uint8_t* data = mat.data;
  // The deleter owns the Mat's reference: the buffer lives until the last Image copy goes.
  image.pixels = std::shared_ptr<const std::uint8_t>(data, [keep = std::move(mat)](auto*) {});
  return image;
}

// A read-only view: the Mat does not own the pixels, so it must not outlive `image`.
inline cv::Mat MatView(const Image& image) {
  if (image.empty()) {
    return {};
  }
  // cv::Mat has no const view; perception only reads through const cv::Mat&.
  auto* data = const_cast<std::uint8_t*>(image.pixels.get());  // NOLINT(*-const-cast)
  return {image.rows, image.cols, CV_8UC(image.channels), data, image.step_bytes};
}

}  // namespace cyclops::perception
