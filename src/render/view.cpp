// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/render/view.h"

#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::render {

void OrthographicCamera::validate(const char* where) const {
  if (width <= 0 || height <= 0 || !(width_m > 0) || !(height_m > 0) || !std::isfinite(width_m) ||
      !std::isfinite(height_m) || !(near_m >= 0) || !(far_m > near_m) || !std::isfinite(far_m)) {
    throw std::invalid_argument(core::format_message(
        where, "orthographic camera ", width, "x", height, " px, ", width_m, "x", height_m,
        " m, near ", near_m, " far ", far_m, " needs sizes > 0 and 0 <= near < far"));
  }
}

namespace {
struct Dims {
  int w, h;
  double n, f;
};
Dims dims(const View& v) {
  return std::visit([](const auto& c) { return Dims{c.width, c.height, c.near_m, c.far_m}; }, v.camera);
}
}  // namespace

int View::width() const { return dims(*this).w; }
int View::height() const { return dims(*this).h; }
double View::near_m() const { return dims(*this).n; }
double View::far_m() const { return dims(*this).f; }

Eigen::Matrix4d clip_from_camera(const View& view) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  if (const auto* pin = std::get_if<core::PinholeCamera>(&view.camera)) {
    pin->validate("wsm::render::clip_from_camera");
    const double W = pin->width, H = pin->height, n = pin->near_m, f = pin->far_m;
    // u = fx·x/z + cx and NDC = (u + 0.5)·2/W − 1  ⇒  NDC·z = (2fx/W)·x + (2(cx + 0.5)/W − 1)·z.
    P(0, 0) = 2 * pin->fx / W;
    P(0, 2) = 2 * (pin->cx + 0.5) / W - 1;
    P(1, 1) = 2 * pin->fy / H;
    P(1, 2) = 2 * (pin->cy + 0.5) / H - 1;
    P(2, 2) = (f + n) / (f - n);
    P(2, 3) = -2 * f * n / (f - n);
    P(3, 2) = 1;
  } else {
    const auto& o = std::get<OrthographicCamera>(view.camera);
    o.validate("wsm::render::clip_from_camera");
    P(0, 0) = 2 / o.width_m;
    P(1, 1) = 2 / o.height_m;
    P(2, 2) = 2 / (o.far_m - o.near_m);
    P(2, 3) = -(o.far_m + o.near_m) / (o.far_m - o.near_m);
    P(3, 3) = 1;
  }
  return P;
}

}  // namespace wsm::render
