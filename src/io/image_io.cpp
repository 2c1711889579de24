// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/io/image_io.h"

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "wsm/core/format.h"
#include "io/scratch.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::io {

namespace {

// (A per-thread output Mat cannot be reused here: on a decoding failure OpenCV 4.6 leaves the
// previous image in it and returns that, so a corrupt file would read as the last good one.)
cv::Mat decode(std::string_view content, int flags, const std::string& source) {
  cv::Mat img;
  if (content.empty()) throw FileError(source, "is empty, not an image");
  const cv::Mat buf(1, static_cast<int>(content.size()), CV_8UC1,
                    const_cast<char*>(content.data()));  // imdecode only reads the buffer
  try {
    img = cv::imdecode(buf, flags);
  } catch (const cv::Exception& e) {
    throw FileError(source, std::string("cannot be decoded as an image: ") + e.what());
  }
  if (img.empty()) {
    throw FileError(source, "cannot be decoded as an image (unknown format or corrupt data)");
  }
  return img;
}

}  // namespace

core::ImageU8 decode_image(std::string_view content, const std::string& source) {
  const cv::Mat img = decode(content, cv::IMREAD_ANYCOLOR, source);
  if (img.depth() != CV_8U) {
    throw FileError(source, "is not an 8-bit image (depth images are read with read_depth_image)");
  }
  const int channels = img.channels() == 1 ? 1 : 3;
  if (img.channels() != 1 && img.channels() != 3 && img.channels() != 4) {
    throw FileError(source, "has " + std::to_string(img.channels()) + " channels");
  }
  core::ImageU8 out(img.cols, img.rows, channels);
  // Convert straight into the output's buffer (OpenCV decodes BGR; wsm images are RGB).
  cv::Mat dst(img.rows, img.cols, channels == 1 ? CV_8UC1 : CV_8UC3, out.data.data());
  if (img.channels() == 4) cv::cvtColor(img, dst, cv::COLOR_BGRA2RGB);
  else if (img.channels() == 3) cv::cvtColor(img, dst, cv::COLOR_BGR2RGB);
  else img.copyTo(dst);
  return out;
}

core::ImageU8 read_image(const std::filesystem::path& path) {
  return with_file_bytes(path, [&](std::string_view b) { return decode_image(b, path.string()); });
}

void write_image(const std::filesystem::path& path, const core::ImageU8& image) {
  if (image.empty() || (image.channels != 1 && image.channels != 3)) {
    throw FileError(path.string(), "image to write must be non-empty grey or RGB");
  }
  cv::Mat m(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
            const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  if (image.channels == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else bgr = m;
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(path.extension().string(), bgr, bytes)) throw cv::Exception();
  } catch (const cv::Exception&) {
    throw FileError(path.string(), "cannot encode an image with extension '" +
                                       path.extension().string() + "' (use .png, .jpg, .ppm)");
  }
  write_file_atomic(path, {reinterpret_cast<const char*>(bytes.data()), bytes.size()});
}

core::ImageF32 decode_depth_image(std::string_view content, const std::string& source,
                                  const DepthReadParams& params) {
  if (!(std::isfinite(params.metres_per_unit) && params.metres_per_unit > 0)) {
    throw std::invalid_argument(core::format_message("wsm::io::decode_depth_image",
                                                     "metres_per_unit=", params.metres_per_unit,
                                                     " must be finite and > 0"));
  }
  const cv::Mat img = decode(content, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE, source);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  core::ImageF32 out(img.cols, img.rows, 1);
  if (img.type() == CV_16UC1) {
    const auto s = static_cast<float>(params.metres_per_unit);
    for (int v = 0; v < img.rows; ++v) {
      const std::uint16_t* row = img.ptr<std::uint16_t>(v);
      float* dst = &out.at(0, v);
      for (int u = 0; u < img.cols; ++u) dst[u] = row[u] == 0 ? nan : static_cast<float>(row[u]) * s;
    }
  } else if (img.type() == CV_32FC1) {
    const float s = params.scale_float_images ? static_cast<float>(params.metres_per_unit) : 1.0f;
    for (int v = 0; v < img.rows; ++v) {
      const float* row = img.ptr<float>(v);
      float* dst = &out.at(0, v);
      for (int u = 0; u < img.cols; ++u) dst[u] = (std::isfinite(row[u]) && row[u] > 0) ? row[u] * s : nan;
    }
  } else {
    throw FileError(source, "is not a 16-bit or float single-channel depth image (an 8-bit image "
                            "cannot hold metric depth)");
  }
  return out;
}

core::ImageF32 read_depth_image(const std::filesystem::path& path, const DepthReadParams& params) {
  return with_file_bytes(path, [&](std::string_view b) {
    return decode_depth_image(b, path.string(), params);
  });
}

std::size_t write_depth_png(const std::filesystem::path& path, const core::ImageF32& depth,
                            double metres_per_unit) {
  if (!(std::isfinite(metres_per_unit) && metres_per_unit > 0) || depth.channels != 1 || depth.empty()) {
    throw std::invalid_argument(core::format_message(
        "wsm::io::write_depth_png", "needs a non-empty 1-channel depth and metres_per_unit > 0 (got ",
        metres_per_unit, ")"));
  }
  cv::Mat raw(depth.height, depth.width, CV_16UC1);
  std::size_t clipped = 0;
  for (int v = 0; v < depth.height; ++v) {
    std::uint16_t* row = raw.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v);
      const double r = std::isfinite(z) ? std::round(z / metres_per_unit) : 0.0;
      if (r < 0 || r > 65535) ++clipped;
      row[u] = (r < 0 || r > 65535) ? 0 : static_cast<std::uint16_t>(r);
    }
  }
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", raw, bytes);
  write_file_atomic(path, {reinterpret_cast<const char*>(bytes.data()), bytes.size()});
  return clipped;
}

}  // namespace wsm::io
