// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/wrench_space.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace wsm::grasp {

std::string_view to_string(ContactModel model) {
  switch (model) {
    case ContactModel::frictionless: return "frictionless";
    case ContactModel::hard_finger: return "hard_finger";
    case ContactModel::soft_finger: return "soft_finger";
  }
  return "unknown";
}

std::vector<Eigen::Matrix<double, 6, 1>> contact_wrenches(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceParams& params) {
  if (!(params.friction >= 0) || !std::isfinite(params.friction) || params.cone_edges < 3 ||
      !(params.torsion_per_force_m >= 0) || !(params.torque_scale_m >= 0) || !params.center.allFinite()) {
    throw std::invalid_argument(
        "[wsm::grasp::contact_wrenches] friction must be finite and >= 0, cone_edges >= 3, torsion_per_force_m and "
        "torque_scale_m >= 0, center finite");
  }
  double scale = params.torque_scale_m;
  for (const Contact& c : contacts) {
    if (!c.point.allFinite() || !c.normal.allFinite() || !(c.normal.norm() > 1e-9)) {
      throw std::invalid_argument("[wsm::grasp::contact_wrenches] a contact has a non-finite point or a zero normal");
    }
    if (params.torque_scale_m == 0) scale = std::max(scale, (c.point - params.center).norm());
  }
  if (!(scale > 0)) scale = 1.0;  // every contact at the centre: torques are zero anyway
  std::vector<Eigen::Matrix<double, 6, 1>> wrenches;
  const auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& f, const Eigen::Vector3d& extra_torque) {
    Eigen::Matrix<double, 6, 1> w;
    w.head<3>() = f;
    w.tail<3>() = ((p - params.center).cross(f) + extra_torque) / scale;
    wrenches.push_back(w);
  };
  for (const Contact& c : contacts) {
    const Eigen::Vector3d n = c.normal.normalized();
    if (params.model == ContactModel::frictionless || params.friction == 0) {
      add(c.point, n, Eigen::Vector3d::Zero());
      if (params.model != ContactModel::soft_finger) continue;
    }
    // Edges of the pyramid inscribed in the cone |f_t| <= μ f_n, unit normal component.
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < params.cone_edges && params.model != ContactModel::frictionless && params.friction > 0; ++k) {
      const double a = 2 * M_PI * k / params.cone_edges;
      add(c.point, n + params.friction * (std::cos(a) * t1 + std::sin(a) * t2), Eigen::Vector3d::Zero());
    }
    if (params.model == ContactModel::soft_finger && params.torsion_per_force_m > 0) {
      // The pad's torsional friction: the normal force with its largest twist either way.
      add(c.point, n, params.torsion_per_force_m * n);
      add(c.point, n, -params.torsion_per_force_m * n);
    }
  }
  return wrenches;
}

GraspQuality wrench_hull_quality(const std::vector<Eigen::Matrix<double, 6, 1>>& wrenches) {
  GraspQuality q;
  q.wrenches = wrenches.size();
  for (const auto& w : wrenches) {
    if (!w.allFinite()) throw std::invalid_argument("[wsm::grasp::wrench_hull_quality] a wrench is not finite");
  }
  if (wrenches.size() < 7) {
    // A 6D hull needs 7 points; fewer cannot hold the origin inside.
    if (!wrenches.empty()) {
      Eigen::MatrixXd W(6, static_cast<Eigen::Index>(wrenches.size()));
      for (std::size_t k = 0; k < wrenches.size(); ++k) W.col(static_cast<Eigen::Index>(k)) = wrenches[k];
      q.rank = static_cast<int>(Eigen::JacobiSVD<Eigen::MatrixXd>(W).setThreshold(1e-9).rank());
    }
    return q;
  }
  // The hull of the wrenches is 6D only when the differences between them span 6 dimensions.
  Eigen::MatrixXd D(6, static_cast<Eigen::Index>(wrenches.size() - 1));
  for (std::size_t k = 1; k < wrenches.size(); ++k) D.col(static_cast<Eigen::Index>(k - 1)) = wrenches[k] - wrenches[0];
  Eigen::MatrixXd W(6, static_cast<Eigen::Index>(wrenches.size()));
  for (std::size_t k = 0; k < wrenches.size(); ++k) W.col(static_cast<Eigen::Index>(k)) = wrenches[k];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_w(W);
  svd_w.setThreshold(1e-9);
  q.rank = static_cast<int>(svd_w.rank());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_d(D);
  svd_d.setThreshold(1e-9);
  if (svd_d.rank() < 6) return q;

  std::vector<coordT> coords;
  coords.reserve(wrenches.size() * 6);
  for (const auto& w : wrenches) {
    for (int k = 0; k < 6; ++k) coords.push_back(w[k]);
  }
  qhT qh_qh;
  qhT* qh = &qh_qh;
  FILE* sink = std::fopen("/dev/null", "w");
  qh_zero(qh, sink);
  char options[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(wrenches.size()), coords.data(), False, options, nullptr, sink);
  if (exitcode == 0) {
    bool inside = true;
    double nearest = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets {
      // Qhull's facets: normal · x + offset = 0, the hull on the side where it is negative.
      if (!(facet->offset < -1e-12)) inside = false;
      if (-facet->offset < nearest) {
        nearest = -facet->offset;
        for (int k = 0; k < 6; ++k) q.weakest_direction[k] = facet->normal[k];
      }
    }
    qh_getarea(qh, qh->facet_list);
    q.volume = qh->totvol;
    q.force_closure = inside;
    q.epsilon = inside ? nearest : 0.0;
    if (!inside) q.weakest_direction.setZero();
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink) std::fclose(sink);
  if (exitcode != 0) {
    throw std::runtime_error("[wsm::grasp::wrench_hull_quality] Qhull failed (exit code " + std::to_string(exitcode) +
                             ") on " + std::to_string(wrenches.size()) + " wrenches");
  }
  return q;
}

GraspQuality grasp_quality(const std::vector<Contact>& contacts, const WrenchSpaceParams& params) {
  return wrench_hull_quality(contact_wrenches(contacts, params));
}

}  // namespace wsm::grasp
