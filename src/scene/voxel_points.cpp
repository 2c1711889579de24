// SPDX-License-Identifier: BSD-3-Clause
// The voxels are one vector sorted by key: each batch of points is keyed, sorted, reduced to its
// voxels and merged into the vector in one pass. Sorting and merging stream through memory,
// where a hash map of the same voxels spends its time in cache misses (measured: three sim
// views of 300 000 points, 0.4 s through std::unordered_map), and the order is the output's.
#include "wsm/scene/voxel_points.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::scene {

namespace {

constexpr const char* kWhere = "wsm::scene::VoxelPoints";
// 21 bits per axis: cells [-2^20, 2^20) packed as z | y | x, so that ascending keys run in z,
// then y, then x.
constexpr std::int64_t kHalfRange = std::int64_t{1} << 20;

struct Voxel {
  std::uint64_t key = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::uint32_t count = 0;
  std::uint64_t views = 0;
};

std::uint64_t view_bit(int view) { return std::uint64_t{1} << std::min(view, 63); }

}  // namespace

struct VoxelPoints::Impl {
  VoxelPointsParams params;
  double inverse = 0;
  std::vector<Voxel> voxels;  ///< ascending keys
  std::size_t added = 0, skipped = 0, dropped = 0;

  // The voxel key of `p`, or false for a point that is not finite or outside the grid.
  bool key_of(const Eigen::Vector3f& p, std::uint64_t& key) const {
    if (!p.allFinite()) return false;
    key = 0;
    for (int a = 2; a >= 0; --a) {
      const double c = std::floor(static_cast<double>(p[a]) * inverse);
      if (!(c >= -static_cast<double>(kHalfRange) && c < static_cast<double>(kHalfRange)))
        return false;
      key = (key << 21) | static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + kHalfRange);
    }
    return true;
  }

  template <typename ViewsOf>
  void add(std::span<const Eigen::Vector3f> points, const ViewsOf& views_of) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    keyed.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::uint64_t key = 0;
      if (key_of(points[i], key)) {
        keyed.emplace_back(key, static_cast<std::uint32_t>(i));
      } else {
        ++skipped;
      }
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<Voxel> fresh;
    for (const auto& [key, i] : keyed) {
      if (fresh.empty() || fresh.back().key != key)
        fresh.push_back({key, Eigen::Vector3d::Zero(), 0, 0});
      Voxel& v = fresh.back();
      v.sum += points[i].template cast<double>();
      ++v.count;
      v.views |= views_of(i);
    }
    // Merge; a voxel new to the grid once it holds max_voxels is dropped.
    std::vector<Voxel> merged;
    merged.reserve(
        std::min(voxels.size() + fresh.size(), std::max(params.max_voxels, voxels.size())));
    std::size_t a = 0, b = 0;
    while (a < voxels.size() || b < fresh.size()) {
      if (b == fresh.size() || (a < voxels.size() && voxels[a].key < fresh[b].key)) {
        merged.push_back(voxels[a++]);
      } else if (a < voxels.size() && voxels[a].key == fresh[b].key) {
        Voxel v = voxels[a++];
        v.sum += fresh[b].sum;
        v.count += fresh[b].count;
        v.views |= fresh[b].views;
        added += fresh[b++].count;
        merged.push_back(v);
      } else if (merged.size() + (voxels.size() - a) >= params.max_voxels) {
        dropped += fresh[b++].count;
      } else {
        added += fresh[b].count;
        merged.push_back(fresh[b++]);
      }
    }
    voxels = std::move(merged);
  }
};

VoxelPoints::VoxelPoints(const VoxelPointsParams& params) : impl_(std::make_unique<Impl>()) {
  core::require_finite_positive(kWhere, "voxel_m", params.voxel_m);
  if (params.max_voxels == 0)
    throw std::invalid_argument(core::format_message(kWhere, "max_voxels must be > 0"));
  impl_->params = params;
  impl_->inverse = 1.0 / params.voxel_m;
}

VoxelPoints::~VoxelPoints() = default;
VoxelPoints::VoxelPoints(VoxelPoints&&) noexcept = default;
VoxelPoints& VoxelPoints::operator=(VoxelPoints&&) noexcept = default;

void VoxelPoints::add(std::span<const Eigen::Vector3f> points, int view) {
  if (view < 0)
    throw std::invalid_argument(core::format_message(kWhere, "add: view=", view, " must be >= 0"));
  const std::uint64_t bit = view_bit(view);
  impl_->add(points, [bit](std::size_t) { return bit; });
}

void VoxelPoints::add(const ViewPoints& points) {
  if (!points.views.empty() && points.views.size() != points.positions.size()) {
    throw std::invalid_argument(core::format_message(kWhere, "add: ", points.views.size(),
                                                     " view masks for ", points.positions.size(),
                                                     " points"));
  }
  if (points.views.empty()) {
    impl_->add(points.positions, [](std::size_t) { return view_bit(0); });
  } else {
    impl_->add(points.positions, [&](std::size_t i) { return points.views[i]; });
  }
}

ViewPoints VoxelPoints::points() const {
  ViewPoints out;
  out.positions.reserve(impl_->voxels.size());
  out.views.reserve(impl_->voxels.size());
  for (const Voxel& v : impl_->voxels) {
    out.positions.push_back((v.sum / static_cast<double>(v.count)).cast<float>());
    out.views.push_back(v.views);
  }
  return out;
}

std::size_t VoxelPoints::voxels() const { return impl_->voxels.size(); }
std::size_t VoxelPoints::added() const { return impl_->added; }
std::size_t VoxelPoints::skipped() const { return impl_->skipped; }
std::size_t VoxelPoints::dropped() const { return impl_->dropped; }
const VoxelPointsParams& VoxelPoints::params() const { return impl_->params; }

ViewPoints voxel_downsample(const ViewPoints& points, const VoxelPointsParams& params) {
  VoxelPoints grid(params);
  grid.add(points);
  return grid.points();
}

}  // namespace wsm::scene
