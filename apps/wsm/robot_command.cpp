// SPDX-License-Identifier: BSD-3-Clause
// `wsm robot`: what the planner sees of an arm (the built-in wsm_arm or a URDF): its joints and
// limits, the tip, TCP and gripper, the self-collision pairs; forward kinematics of a
// configuration with its limit and self-collision checks, inverse kinematics of a TCP pose; and
// the built-in arm's URDF, to inspect or edit and pass back with `wsm plan --robot`.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "json_out.h"
#include "wsm/io/file_error.h"
#include "wsm/robot/builtin_arm.h"
#include "wsm/robot/kinematics.h"
#include "wsm/robot/robot_model.h"
#include "wsm/robot/self_collision.h"

namespace wsm::cli {

namespace {

struct RobotOptions {
  std::string urdf;  ///< empty: the built-in arm
  std::string tip;
  std::vector<double> fk;
  std::vector<double> ik;  ///< x, y, z, roll, pitch, yaw
  std::vector<double> seed_q;
  std::string urdf_out;
};

const char* joint_type_name(robot::JointType t) {
  switch (t) {
    case robot::JointType::fixed: return "fixed";
    case robot::JointType::revolute: return "revolute";
    case robot::JointType::continuous: return "continuous";
    case robot::JointType::prismatic: return "prismatic";
  }
  return "?";
}

/// Roll, pitch, yaw with R = Rz(yaw)·Ry(pitch)·Rx(roll); pitch in [−π/2, π/2], roll = 0 at the
/// singularity (pitch = ±π/2).
Eigen::Vector3d rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) > 1 - 1e-12) return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void require_finite(const std::vector<double>& v, const char* option) {
  for (double x : v) {
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(option) + " values must be finite numbers");
  }
}

/// A configuration of dof() finite values (limits are not checked).
Eigen::VectorXd joints(const std::vector<double>& v, const robot::RobotModel& r, const char* option) {
  if (static_cast<int>(v.size()) != r.dof()) {
    throw std::invalid_argument(std::string(option) + " needs " + std::to_string(r.dof()) + " joint values for " +
                                r.name() + " (got " + std::to_string(v.size()) + ")");
  }
  require_finite(v, option);
  Eigen::VectorXd q(r.dof());
  for (int i = 0; i < r.dof(); ++i) q[i] = v[static_cast<std::size_t>(i)];
  return q;
}

nlohmann::json q_json(const Eigen::VectorXd& q) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < q.size(); ++i) j.push_back(q[i]);
  return j;
}

/// Rounding noise (|x| < 1e-12, −0) as 0, so that a straight arm prints 0 rather than -0.000.
double clean(double x) { return std::abs(x) < 1e-12 ? 0.0 : x; }

/// {"T_base_tcp" (16 numbers, row-major), "position", "rpy"}.
nlohmann::json tcp_json(const core::Pose& T_in) {
  core::Pose T = T_in;
  T.matrix() = T_in.matrix().unaryExpr(&clean);
  const Eigen::Vector3d a = rpy(T.linear()).unaryExpr(&clean);
  return {{"T_base_tcp", pose_row_major(T)}, {"position", vec3(T.translation())}, {"rpy", vec3(a)}};
}

/// The joints outside their limits, as " name=value not in [lower, upper]" each.
std::string limit_violations(const robot::RobotModel& r, const Eigen::VectorXd& q) {
  std::string out;
  char buf[160];
  for (int i = 0; i < r.dof(); ++i) {
    if (q[i] < r.lower()[i] - 1e-9 || q[i] > r.upper()[i] + 1e-9) {
      std::snprintf(buf, sizeof buf, "%s=%.6g not in [%.6g, %.6g]", r.joint_names()[static_cast<std::size_t>(i)].c_str(),
                    q[i], r.lower()[i], r.upper()[i]);
      out += (out.empty() ? "" : ", ") + std::string(buf);
    }
  }
  return out;
}

nlohmann::json self_collision_json(const robot::SelfCollisionChecker& checker, const robot::RobotModel& r,
                                   const Eigen::VectorXd& q) {
  std::vector<core::Pose> poses;
  r.link_poses(q, poses);
  const robot::SelfCollision c = checker.first_collision(poses);
  nlohmann::json j = {{"collides", c.collides}};
  if (c.collides) j["links"] = {c.name_a, c.name_b};
  return j;
}

nlohmann::json description_json(const robot::RobotModel& r) {
  nlohmann::json j;
  j["base_link"] = r.links().front().name;
  j["joints"] = nlohmann::json::array();
  for (int i = 0; i < r.dof(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    j["joints"].push_back({{"name", r.joint_names()[k]}, {"type", joint_type_name(r.joint_types()[k])},
                           {"lower", r.lower()[i]}, {"upper", r.upper()[i]}});
  }
  j["tip_link"] = r.links()[static_cast<std::size_t>(r.tip_link())].name;
  j["T_tip_tcp"] = {{"translation", vec3(r.T_tip_tcp().translation().unaryExpr(&clean))},
                    {"rpy", vec3(rpy(r.T_tip_tcp().linear()).unaryExpr(&clean))}};
  const robot::GripperInfo& g = r.gripper();
  nlohmann::json fingers = nlohmann::json::array();
  for (int f : g.finger_links) fingers.push_back(r.links()[static_cast<std::size_t>(f)].name);
  j["gripper"] = {{"present", g.present}, {"max_opening_m", g.max_opening_m}, {"opening_m", g.opening_m},
                  {"finger_length_m", g.finger_length_m}, {"finger_links", std::move(fingers)}};
  j["links"] = r.links().size();
  j["collision_links"] = std::count_if(r.links().begin(), r.links().end(),
                                       [](const robot::RobotLink& l) { return !l.shapes.empty(); });
  j["self_collision_pairs"] = r.self_collision_pairs().size();
  j["reference_configuration"] = q_json(r.reference_configuration());
  j["reference_tcp"] = tcp_json(r.tcp_pose(r.reference_configuration()));
  return j;
}

std::string numbers(const nlohmann::json& a, const char* format = "%.3f") {
  std::string out;
  char buf[64];
  for (const auto& v : a) {
    const double x = v.get<double>();
    std::snprintf(buf, sizeof buf, format, std::abs(x) < 5e-7 ? 0.0 : x);  // no "-0.000"
    out += (out.empty() ? "" : ", ") + std::string(buf);
  }
  return out;
}

std::string pose_text(const nlohmann::json& tcp) {
  return "(" + numbers(tcp["position"]) + ") m, rpy (" + numbers(tcp["rpy"]) + ") rad";
}

/// The pose as `--ik` takes it: x,y,z,roll,pitch,yaw at full precision.
std::string ik_argument(const nlohmann::json& tcp) {
  std::string out;
  char buf[64];
  for (const auto* key : {"position", "rpy"}) {
    for (const auto& v : tcp[key]) {
      std::snprintf(buf, sizeof buf, "%.10g", v.get<double>());
      out += (out.empty() ? "" : ",") + std::string(buf);
    }
  }
  return out;
}

void print_rotation(const nlohmann::json& T) {
  for (int row = 0; row < 3; ++row) {
    std::printf("%s [%+.4f %+.4f %+.4f]\n", row == 0 ? "rotation:" : "         ", T[4 * row].get<double>(),
                T[4 * row + 1].get<double>(), T[4 * row + 2].get<double>());
  }
}

void print_description(const nlohmann::json& j) {
  std::printf("base:     %s\n", j["base_link"].get<std::string>().c_str());
  std::printf("joints:\n");
  for (const auto& jt : j["joints"]) {
    const std::string type = jt["type"].get<std::string>();
    std::printf("  %-24s %-10s [%+.4f, %+.4f] %s\n", jt["name"].get<std::string>().c_str(), type.c_str(),
                jt["lower"].get<double>(), jt["upper"].get<double>(), type == "prismatic" ? "m" : "rad");
  }
  std::printf("tip:      %s, TCP at (%s) m, rpy (%s) rad in it\n", j["tip_link"].get<std::string>().c_str(),
              numbers(j["T_tip_tcp"]["translation"]).c_str(), numbers(j["T_tip_tcp"]["rpy"]).c_str());
  const auto& g = j["gripper"];
  if (g["present"].get<bool>()) {
    std::string fingers;
    for (const auto& f : g["finger_links"]) fingers += (fingers.empty() ? "" : ", ") + f.get<std::string>();
    std::printf("gripper:  parallel jaws (%s), max opening %.4f m, finger length %.4f m, collision shapes at %.4f m\n",
                fingers.c_str(), g["max_opening_m"].get<double>(), g["finger_length_m"].get<double>(),
                g["opening_m"].get<double>());
  } else {
    std::printf("gripper:  none\n");
  }
  std::printf("collision: %d of %zu links have shapes, %zu self-collision pairs\n", j["collision_links"].get<int>(),
              j["links"].get<std::size_t>(), j["self_collision_pairs"].get<std::size_t>());
  std::printf("reference: q = (%s)\n", numbers(j["reference_configuration"], "%.4g").c_str());
  std::printf("           TCP at %s\n", pose_text(j["reference_tcp"]).c_str());
}

void print_fk(const nlohmann::json& fk) {
  std::printf("q:        (%s)\n", numbers(fk["q"], "%.6g").c_str());
  std::printf("TCP:      %s\n", pose_text(fk).c_str());
  print_rotation(fk["T_base_tcp"]);
  std::printf("as --ik:  %s\n", ik_argument(fk).c_str());
  std::printf("limits:   %s\n", fk["within_limits"].get<bool>()
                                    ? "within"
                                    : ("outside: " + fk["limit_violations"].get<std::string>()).c_str());
  const auto& sc = fk["self_collision"];
  std::printf("self-collision: %s\n", sc["collides"].get<bool>() ? (sc["links"][0].get<std::string>() + " and " +
                                                                   sc["links"][1].get<std::string>() + " collide")
                                                                      .c_str()
                                                                : "free");
}

void print_ik(const nlohmann::json& ik) {
  std::printf("target:   (%s) m, rpy (%s) rad\n", numbers(ik["target"]["position"], "%.4f").c_str(),
              numbers(ik["target"]["rpy"], "%.4f").c_str());
  std::printf("seed:     (%s)\n", numbers(ik["seed_q"], "%.4g").c_str());
  std::printf("status:   %s\n", ik["status"].get<std::string>().c_str());
  std::printf("q:        (%s)\n", numbers(ik["q"], "%.6g").c_str());
  std::printf("error:    position %.3g m, rotation %.3g rad\n", ik["position_error_m"].get<double>(),
              ik["rotation_error_rad"].get<double>());
  std::printf("attempts: %d (%d solutions)\n", ik["attempts"].get<int>(), ik["solutions"].get<int>());
  if (ik.contains("self_collision")) {
    const auto& sc = ik["self_collision"];
    std::printf("self-collision: %s\n", sc["collides"].get<bool>() ? (sc["links"][0].get<std::string>() + " and " +
                                                                     sc["links"][1].get<std::string>() + " collide")
                                                                        .c_str()
                                                                  : "free");
  }
}

void run(const RobotOptions& o, const GlobalOptions& global) {
  if (!o.urdf_out.empty() && !o.urdf.empty()) {
    throw std::invalid_argument("--urdf-out exports the built-in arm only; leave out the URDF (" + o.urdf + ")");
  }
  robot::RobotLoadParams lp;
  lp.tip_link = o.tip;
  const robot::RobotModel r = o.urdf.empty() ? robot::RobotModel::builtin(lp) : robot::RobotModel::load_urdf(o.urdf, lp);

  nlohmann::json j;
  j["name"] = r.name();
  j["dof"] = r.dof();
  j["source"] = o.urdf.empty() ? std::string("built-in") : o.urdf;
  j["joint_names"] = r.joint_names();
  if (!o.urdf_out.empty()) {
    std::ofstream out(o.urdf_out, std::ios::binary);
    const std::string_view text = robot::builtin_urdf();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw io::FileError(o.urdf_out, "cannot be written");
    j["urdf_out"] = o.urdf_out;
  }

  const bool describe = o.fk.empty() && o.ik.empty();
  if (describe) j.update(description_json(r));

  std::unique_ptr<robot::SelfCollisionChecker> checker;
  if (!describe) checker = std::make_unique<robot::SelfCollisionChecker>(r);
  if (!o.fk.empty()) {
    const Eigen::VectorXd q = joints(o.fk, r, "--fk");
    nlohmann::json fk = tcp_json(r.tcp_pose(q));
    fk["q"] = q_json(q);
    fk["within_limits"] = r.within_limits(q);
    if (!r.within_limits(q)) fk["limit_violations"] = limit_violations(r, q);
    fk["self_collision"] = self_collision_json(*checker, r, q);
    j["fk"] = std::move(fk);
  }
  robot::IkResult ik_result;
  if (!o.ik.empty()) {
    require_finite(o.ik, "--ik");
    core::Pose T = core::Pose::Identity();
    T.translation() = Eigen::Vector3d(o.ik[0], o.ik[1], o.ik[2]);
    T.linear() = rotation_rpy(o.ik[3], o.ik[4], o.ik[5]);
    const Eigen::VectorXd seed = o.seed_q.empty() ? r.reference_configuration() : joints(o.seed_q, r, "--seed-q");
    robot::Kinematics kin(r);
    ik_result = kin.solve(T, seed);
    nlohmann::json ik;
    ik["target"] = tcp_json(T);
    ik["seed_q"] = q_json(seed);
    ik["status"] = std::string(robot::to_string(ik_result.status));
    ik["q"] = q_json(ik_result.q);
    ik["position_error_m"] = ik_result.position_error_m;
    ik["rotation_error_rad"] = ik_result.rotation_error_rad;
    ik["attempts"] = ik_result.attempts;
    ik["solutions"] = ik_result.solutions;
    if (ik_result.q.size() == r.dof() && ik_result.q.allFinite()) {
      ik["reached"] = tcp_json(r.tcp_pose(ik_result.q));
      ik["self_collision"] = self_collision_json(*checker, r, ik_result.q);
    }
    j["ik"] = std::move(ik);
  }

  if (global.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!global.quiet) {
    std::printf("robot:    %s (%d joints), %s\n", r.name().c_str(), r.dof(), j["source"].get<std::string>().c_str());
    if (j.contains("urdf_out")) std::printf("urdf:     written to %s\n", o.urdf_out.c_str());
    if (describe) print_description(j);
    if (j.contains("fk")) print_fk(j["fk"]);
    if (j.contains("ik")) print_ik(j["ik"]);
  }
  if (!o.ik.empty() && ik_result.status != robot::IkStatus::ok) {
    std::fflush(stdout);  // the result before the error line
    char buf[96];
    std::snprintf(buf, sizeof buf, " (best of %d starts: position error %.3g m, rotation error %.3g rad)",
                  ik_result.attempts, ik_result.position_error_m, ik_result.rotation_error_rad);
    throw std::runtime_error(
        "--ik: no solution: " + std::string(robot::to_string(ik_result.status)) +
        (ik_result.status == robot::IkStatus::invalid ? ": the pose is reached only outside the joint limits"
                                                      : ": no start converged to the pose") +
        buf);
  }
}

}  // namespace

void add_robot_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand(
      "robot", "Show an arm (built-in or URDF): joints, limits, TCP, gripper; forward and inverse kinematics");
  auto opt = std::make_shared<RobotOptions>();
  cmd->add_option("urdf", opt->urdf, "Robot URDF (default: the built-in 7-DOF arm wsm_arm)");
  cmd->add_option("--tip", opt->tip, "URDF link the gripper hangs from (default: found from the finger joints)");
  cmd->add_option("--fk", opt->fk, "Forward kinematics of q1,...,qn: the TCP pose, limits and self-collision")
      ->delimiter(',');
  auto* ik = cmd->add_option("--ik", opt->ik,
                             "Inverse kinematics of the TCP pose x,y,z,roll,pitch,yaw (metres, radians; "
                             "R = Rz(yaw) Ry(pitch) Rx(roll)) in the base frame")
                 ->expected(6)
                 ->delimiter(',');
  cmd->add_option("--seed-q", opt->seed_q, "IK seed q1,...,qn (default: the centre of the joint limits)")
      ->delimiter(',')
      ->needs(ik);
  cmd->add_option("--urdf-out", opt->urdf_out,
                  "Write the built-in arm's URDF to FILE (to inspect or edit it; wsm plan --robot FILE reads it back)");
  cmd->callback([opt, &global] { run(*opt, global); });
}

}  // namespace wsm::cli
