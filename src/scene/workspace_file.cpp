// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/scene/workspace_file.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/ply.h"
#include "wsm/octree/octomap_file.h"

namespace wsm::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "wsm-workspace";
constexpr const char* kModelFile = "workspace.json";
constexpr const char* kSimFile = "scene.json";
constexpr const char* kObstacleFile = "obstacles.bt";

// The room of every `wsm sim` scene. scene.json records the planes (normal, d) and the table's
// size and height, but not the extent of the floor and wall: those are constants of
// sim::generate_scene (src/sim/scene.cpp), so they are repeated here. The floor is
// make_rectangle(6, 6) left at the origin: x, y in [-3, 3] m at z = 0. The wall is
// make_rectangle(6, 3) turned upright about x and centred at (0, wall_y, 1.5): x in [-3, 3] m,
// z in [0, 3] m, at y = wall_y. The table top is make_box(size_x, size_y, 0.04) centred at
// (0, 0, height - 0.02): its upper face spans x in ±size_x / 2, y in ±size_y / 2 at z = height.
constexpr double kSimFloorSide_m = 6.0;
constexpr double kSimWallWidth_m = 6.0;
constexpr double kSimWallHeight_m = 3.0;

// Poses and directions in the files are written with round-trip precision, so a tolerance far
// below any real error only lets through the rounding of other writers (numpy, hand edits).
constexpr double kRigidTolerance = 1e-6;
constexpr double kUnitTolerance = 1e-6;
// How far a sim plane may lie from where the generator puts it and still get its rectangle.
constexpr double kSimPlaceTolerance_m = 1e-6;

// ---- JSON writing -----------------------------------------------------------------------

json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json rows_json(const core::Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

json plane_json(const ModelPlane& p) {
  json j = {{"name", p.name}, {"normal", vector_json(p.plane.normal)}, {"d", p.plane.offset}};
  if (p.plane.has_bounds) {
    const core::PlaneBounds& b = p.plane.bounds;
    json hull = json::array();
    for (const Eigen::Vector3d& q : b.hull) hull.push_back(vector_json(q));
    j["hull"] = std::move(hull);
    j["box"] = {{"T_frame_box", rows_json(b.T_frame_box)},
                {"half_extents_m", {b.half_extents_m.x(), b.half_extents_m.y()}}};
    j["area_m2"] = b.area_m2;
  }
  return j;
}

json grasps_json(const std::vector<recognize::Grasp>& grasps) {
  json out = json::array();
  for (const recognize::Grasp& g : grasps) {
    out.push_back({{"T_object_gripper", rows_json(g.T_object_gripper)},
                   {"width_m", g.width_m},
                   {"quality", g.quality},
                   {"epsilon", g.epsilon},
                   {"volume", g.volume},
                   {"force_closure", g.force_closure},
                   {"preshape", g.preshape}});
  }
  return out;
}

// An unknown cluster's volume or surface; `pose_key` names its pose in the object frame.
json primitive_json(const grasp::Primitive& v, const char* pose_key) {
  return {{"type", std::string(grasp::to_string(v.type))},
          {pose_key, rows_json(v.T_frame_primitive)},
          {"size_m", vector_json(v.size)},
          {"rms_m", v.rms_m},
          {"points", v.points}};
}

std::string mesh_file_name(const ModelObject& o) {
  return std::to_string(o.id) + "_" + o.name + ".ply";
}

// ---- validation of a model to save ----------------------------------------------------------

bool plain_name(const std::string& n) {
  if (n.empty() || n == "." || n == ".." || n.size() > 200) return false;
  for (const char c : n) {
    if (c == '/' || c == '\\' || c == '\0') return false;
  }
  return true;
}

bool unit(const Eigen::Vector3d& v) {
  return v.allFinite() && std::abs(v.norm() - 1.0) <= kUnitTolerance;
}

void validate(const WorkspaceModel& m) {
  constexpr const char* where = "wsm::scene::save_workspace";
  std::set<int> ids;
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    const ModelObject& o = m.objects[i];
    auto fail = [&](const auto&... parts) {
      throw std::invalid_argument(core::format_message(where, "objects[", i, "] (id ", o.id, ", '",
                                                       o.name, "'): ", parts...));
    };
    if (!ids.insert(o.id).second)
      fail("id ", o.id, " is used by an earlier object; ids must be unique");
    if (!plain_name(o.name)) fail("name must be a plain file name (it names the mesh file)");
    if (!core::is_rigid(o.T_world_object, kRigidTolerance) ||
        o.T_world_object.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
      fail("T_world_object is not a finite rigid transform");
    }
    if (o.mesh.empty()) fail("mesh is empty");
    try {
      o.mesh.check_consistent("");
    } catch (const std::invalid_argument& e) {
      fail("mesh: ", e.what());
    }
    for (std::size_t k = 0; k < o.access.size(); ++k) {
      const recognize::AccessDirection& a = o.access[k];
      if (!unit(a.direction)) fail("access[", k, "].direction is not a finite unit vector");
      if (!(a.quality >= 0 && a.quality <= 1))
        fail("access[", k, "].quality=", a.quality, " must be in [0, 1]");
    }
    for (std::size_t k = 0; k < o.grasps.size(); ++k) {
      const recognize::Grasp& g = o.grasps[k];
      if (!core::is_rigid(g.T_object_gripper, kRigidTolerance)) fail("grasps[", k, "].T_object_gripper is not a finite rigid transform");
      if (!(g.width_m >= 0) || !(g.quality >= 0 && g.quality <= 1) || !(g.epsilon >= 0) || !(g.volume >= 0)) {
        fail("grasps[", k, "] needs width_m, epsilon, volume >= 0 and quality in [0, 1]");
      }
    }
    for (const auto& [v, what] : {std::pair{&o.volume, "volume"}, std::pair{&o.surface, "surface"}}) {
      if (!v->has_value()) continue;
      if (!core::is_rigid((*v)->T_frame_primitive, kRigidTolerance)) fail(what, "'s pose is not a finite rigid transform");
      if (!(*v)->size.allFinite() || !((*v)->size.minCoeff() > 0)) fail(what, "'s size must be finite and > 0");
    }
  }
  for (std::size_t i = 0; i < m.planes.size(); ++i) {
    const ModelPlane& p = m.planes[i];
    auto fail = [&](const auto&... parts) {
      throw std::invalid_argument(
          core::format_message(where, "planes[", i, "] ('", p.name, "'): ", parts...));
    };
    if (!unit(p.plane.normal)) fail("normal is not a finite unit vector");
    if (!std::isfinite(p.plane.offset)) fail("d=", p.plane.offset, " is not finite");
    if (!p.plane.has_bounds) continue;
    const core::PlaneBounds& b = p.plane.bounds;
    for (const Eigen::Vector3d& q : b.hull) {
      if (!q.allFinite()) fail("a hull point is not finite");
    }
    if (!core::is_rigid(b.T_frame_box, kRigidTolerance)) {
      fail("bounds.T_frame_box is not a finite rigid transform");
    }
    if (!b.half_extents_m.allFinite() || b.half_extents_m.minCoeff() < 0) {
      fail("bounds.half_extents_m must be finite and >= 0");
    }
    if (!(std::isfinite(b.area_m2) && b.area_m2 >= 0))
      fail("bounds.area_m2=", b.area_m2, " must be finite and >= 0");
  }
  if (m.locality) m.locality->validate(where);
}

// ---- JSON reading ------------------------------------------------------------------------------
// Every reader names the file and the entry ("objects[2].T_world_object") in its errors.

json read_json(const fs::path& p) {
  const std::string text = io::read_file(p, 256ULL << 20);
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw io::FileError(p.string(), "is not valid JSON");
  if (!j.is_object()) throw io::FileError(p.string(), "is not a JSON object");
  return j;
}

// The member `key` of `j`; a missing member is a FileError rather than nlohmann's exception,
// so that the message says which entry lacks it.
const json& member(const json& j, const char* key, const std::string& file,
                   const std::string& what) {
  if (!j.is_object()) throw io::FileError(file, what + " is not a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) throw io::FileError(file, what + " has no \"" + key + "\"");
  return *it;
}

double number_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_number()) throw io::FileError(file, what + " is not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw io::FileError(file, what + " is not finite");
  return v;
}

int int_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_number_integer()) throw io::FileError(file, what + " is not a whole number");
  constexpr std::int64_t lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  const bool in_range = j.is_number_unsigned()
                            ? j.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                            : j.get<std::int64_t>() >= lo && j.get<std::int64_t>() <= hi;
  if (!in_range) throw io::FileError(file, what + " is out of range");
  return j.get<int>();
}

bool bool_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_boolean()) throw io::FileError(file, what + " is not true or false");
  return j.get<bool>();
}

std::string string_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_string()) throw io::FileError(file, what + " is not a string");
  return j.get<std::string>();
}

const json& array_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_array()) throw io::FileError(file, what + " is not an array");
  return j;
}

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const json& j, const std::string& file,
                                      const std::string& what) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) {
    throw io::FileError(file,
                        core::format_message("", what, " must be an array of ", N, " numbers"));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number_of(j[static_cast<std::size_t>(i)], file, what);
  return v;
}

Eigen::Vector3d unit_of(const json& j, const std::string& file, const std::string& what) {
  const Eigen::Vector3d v = vector_of<3>(j, file, what);
  if (!unit(v)) throw io::FileError(file, what + " is not a unit vector");
  return v;
}

// A 4 × 4 row-major pose, kept as written (no re-orthonormalisation: a saved model reads back
// bit for bit); one that is not a rigid motion is an error, not something to repair.
core::Pose pose_of(const json& j, const std::string& file, const std::string& what) {
  if (!j.is_array() || j.size() != 4)
    throw io::FileError(file, what + " must be 4 rows of 4 numbers");
  Eigen::Matrix4d m;
  for (std::size_t r = 0; r < 4; ++r) {
    m.row(static_cast<Eigen::Index>(r)) = vector_of<4>(j[r], file, what).transpose();
  }
  core::Pose T;
  T.matrix() = m;
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1) || !core::is_rigid(T, kRigidTolerance)) {
    throw io::FileError(file, what + " is not a rigid transform");
  }
  return T;
}

// A file named inside a model or sim folder: relative and not climbing out of it, so that a
// crafted file cannot make the reader open files elsewhere.
fs::path inside(const fs::path& dir, const json& j, const std::string& file,
                const std::string& what) {
  const fs::path rel(string_of(j, file, what));
  bool ok = !rel.empty() && rel.is_relative();
  for (const fs::path& part : rel) ok = ok && part != "..";
  if (!ok)
    throw io::FileError(file, what + " '" + rel.string() + "' is not a path inside the folder");
  return dir / rel;
}

core::Mesh mesh_of(const fs::path& path, const std::string& file, const std::string& what) {
  if (!fs::exists(path))
    throw io::FileError(path.string(), "is missing (named by " + what + " of " + file + ")");
  core::Mesh mesh = io::read_ply_mesh(path);
  if (mesh.empty()) throw io::FileError(path.string(), "holds no vertices");
  try {
    mesh.check_consistent("");
  } catch (const std::invalid_argument& e) {
    throw io::FileError(path.string(), e.what());
  }
  return mesh;
}

grasp::Primitive primitive_of(const json& j, const std::string& file, const std::string& what,
                              const char* pose_key) {
  grasp::Primitive v;
  const std::string type = string_of(member(j, "type", file, what), file, what + ".type");
  if (type == "box") v.type = grasp::PrimitiveType::box;
  else if (type == "cylinder") v.type = grasp::PrimitiveType::cylinder;
  else if (type == "sphere") v.type = grasp::PrimitiveType::sphere;
  else throw io::FileError(file, what + ".type must be box, cylinder or sphere, not '" + type + "'");
  v.T_frame_primitive = pose_of(member(j, pose_key, file, what), file, what + "." + pose_key);
  v.size = vector_of<3>(member(j, "size_m", file, what), file, what + ".size_m");
  if (!(v.size.minCoeff() > 0)) throw io::FileError(file, what + ".size_m must be > 0");
  if (const auto r = j.find("rms_m"); r != j.end()) v.rms_m = number_of(*r, file, what + ".rms_m");
  if (const auto n = j.find("points"); n != j.end()) {
    const int points = int_of(*n, file, what + ".points");
    if (points < 0) throw io::FileError(file, what + ".points must be >= 0");
    v.points = static_cast<std::size_t>(points);
  }
  return v;
}

core::Plane plane_of(const json& j, const std::string& file, const std::string& what) {
  core::Plane p;
  p.normal = unit_of(member(j, "normal", file, what), file, what + ".normal");
  p.offset = number_of(member(j, "d", file, what), file, what + ".d");
  return p;
}

void check_unique(std::set<int>& ids, int id, const std::string& file, const std::string& what) {
  if (!ids.insert(id).second)
    throw io::FileError(file, core::format_message("", what, ".id ", id, " is listed twice"));
}

std::string item(const char* list, std::size_t i) {
  return core::format_message("", list, "[", i, "]");
}

// The fields an object has in both files (the name under `name_key`: "name" in workspace.json,
// "model" in a sim's scene.json), its mesh read from `dir`.
ModelObject object_of(const json& oj, const char* name_key, const fs::path& dir, const std::string& file,
                      const std::string& what, std::set<int>& ids) {
  ModelObject o;
  o.id = int_of(member(oj, "id", file, what), file, what + ".id");
  check_unique(ids, o.id, file, what);
  o.name = string_of(member(oj, name_key, file, what), file, what + "." + name_key);
  o.known = bool_of(member(oj, "known", file, what), file, what + ".known");
  o.target = bool_of(member(oj, "target", file, what), file, what + ".target");
  o.T_world_object = pose_of(member(oj, "T_world_object", file, what), file, what + ".T_world_object");
  o.mesh = mesh_of(inside(dir, member(oj, "mesh", file, what), file, what + ".mesh"), file, what + ".mesh");
  return o;
}

// ---- the sim's planes as rectangles ------------------------------------------------------------

// The bounds of the rectangle centred at `centre` on a plane with unit `normal`, with half
// extents `half` along `x_axis` (unit, in the plane) and along normal × x_axis. The hull runs
// counter-clockwise seen from the normal side, since x × (n × x) = n.
core::PlaneBounds rectangle(const Eigen::Vector3d& centre, const Eigen::Vector3d& x_axis,
                            const Eigen::Vector3d& normal, const Eigen::Vector2d& half) {
  core::PlaneBounds b;
  const Eigen::Vector3d y_axis = normal.cross(x_axis);
  b.T_frame_box.linear().col(0) = x_axis;
  b.T_frame_box.linear().col(1) = y_axis;
  b.T_frame_box.linear().col(2) = normal;
  b.T_frame_box.translation() = centre;
  b.half_extents_m = half;
  for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    b.hull.push_back(centre + sx * half.x() * x_axis + sy * half.y() * y_axis);
  }
  b.area_m2 = 4 * half.x() * half.y();
  return b;
}

// The box's x axis is the rectangle's longer side (PlaneBounds: x along the major axis).
core::PlaneBounds rectangle_major_first(const Eigen::Vector3d& centre,
                                        const Eigen::Vector3d& side_a, double length_a,
                                        const Eigen::Vector3d& normal, double length_b) {
  if (length_a >= length_b) return rectangle(centre, side_a, normal, {length_a / 2, length_b / 2});
  return rectangle(centre, normal.cross(side_a), normal, {length_b / 2, length_a / 2});
}

bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() <= kUnitTolerance;
}

// Bounds for the sim plane `name` when the file says where it is and it lies where
// sim::generate_scene puts it; nothing otherwise (the plane stays unbounded).
void bound_sim_plane(ModelPlane& p, const std::optional<Eigen::Vector3d>& table) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  core::Plane& q = p.plane;
  if (p.name == "table" && table && near(q.normal, up) &&
      std::abs(-q.offset - table->z()) <= kSimPlaceTolerance_m) {
    q.bounds = rectangle_major_first({0, 0, table->z()}, Eigen::Vector3d::UnitX(), table->x(), up,
                                     table->y());
  } else if (p.name == "floor" && near(q.normal, up) &&
             std::abs(q.offset) <= kSimPlaceTolerance_m) {
    q.bounds = rectangle({0, 0, 0}, Eigen::Vector3d::UnitX(), up,
                         {kSimFloorSide_m / 2, kSimFloorSide_m / 2});
  } else if (p.name == "wall" && near(q.normal, -Eigen::Vector3d::UnitY())) {
    // n·x + d = 0 with n = −y: the wall stands at y = d. Its longer side (6 m) runs along x.
    q.bounds = rectangle_major_first({0, q.offset, kSimWallHeight_m / 2}, Eigen::Vector3d::UnitX(),
                                     kSimWallWidth_m, q.normal, kSimWallHeight_m);
  } else {
    return;
  }
  q.has_bounds = true;
}

json provenance_json(const Provenance& p) {
  return {{"source", p.source}, {"first_view", p.first_view}, {"last_view", p.last_view}, {"views", p.views},
          {"confidence", p.confidence}, {"matches", p.matches}, {"rmse_m", p.rmse_m}, {"points", p.points}};
}

// Provenance is optional in a file (version 1 files written before it have none).
Provenance provenance_of(const json& owner, const std::string& file, const std::string& what) {
  Provenance p;
  const auto it = owner.find("provenance");
  if (it == owner.end()) return p;
  const std::string w = what + ".provenance";
  p.source = string_of(member(*it, "source", file, w), file, w + ".source");
  p.first_view = int_of(member(*it, "first_view", file, w), file, w + ".first_view");
  p.last_view = int_of(member(*it, "last_view", file, w), file, w + ".last_view");
  p.views = int_of(member(*it, "views", file, w), file, w + ".views");
  p.confidence = number_of(member(*it, "confidence", file, w), file, w + ".confidence");
  if (!(p.confidence >= 0 && p.confidence <= 1)) throw io::FileError(file, w + ".confidence must be in [0, 1]");
  if (const auto m = it->find("matches"); m != it->end()) p.matches = int_of(*m, file, w + ".matches");
  if (const auto r = it->find("rmse_m"); r != it->end()) p.rmse_m = number_of(*r, file, w + ".rmse_m");
  if (const auto n = it->find("points"); n != it->end()) {
    const int points = int_of(*n, file, w + ".points");
    if (points < 0) throw io::FileError(file, w + ".points must be >= 0");
    p.points = static_cast<std::size_t>(points);
  }
  return p;
}

// ---- workspace.json ----------------------------------------------------------------------------

WorkspaceModel read_workspace_json(const fs::path& dir) {
  const fs::path path = dir / kModelFile;
  const std::string file = path.string();
  const json j = read_json(path);
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || format->get<std::string>() != kFormat) {
    throw io::FileError(file, std::string("format is not \"") + kFormat + "\"");
  }
  const int version = int_of(member(j, "version", file, "the file"), file, "version");
  if (version > kWorkspaceVersion) {
    throw io::FileError(
        file, core::format_message("", "version ", version, " is newer than this wsm reads (",
                                   kWorkspaceVersion, ")"));
  }
  if (version < 1)
    throw io::FileError(file, core::format_message("", "version ", version, " is not valid"));

  WorkspaceModel m;
  const json& planes = array_of(member(j, "planes", file, "the file"), file, "planes");
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const std::string what = item("planes", i);
    const json& pj = planes[i];
    ModelPlane p;
    p.name = string_of(member(pj, "name", file, what), file, what + ".name");
    p.plane = plane_of(pj, file, what);
    if (pj.is_object() && pj.contains("hull")) {
      core::PlaneBounds& b = p.plane.bounds;
      const json& hull = array_of(pj["hull"], file, what + ".hull");
      for (std::size_t k = 0; k < hull.size(); ++k)
        b.hull.push_back(vector_of<3>(hull[k], file, what + ".hull"));
      const json& box = member(pj, "box", file, what);
      b.T_frame_box =
          pose_of(member(box, "T_frame_box", file, what + ".box"), file, what + ".box.T_frame_box");
      b.half_extents_m = vector_of<2>(member(box, "half_extents_m", file, what + ".box"), file,
                                      what + ".box.half_extents_m");
      if (b.half_extents_m.minCoeff() < 0)
        throw io::FileError(file, what + ".box.half_extents_m must be >= 0");
      b.area_m2 = number_of(member(pj, "area_m2", file, what), file, what + ".area_m2");
      if (b.area_m2 < 0) throw io::FileError(file, what + ".area_m2 must be >= 0");
      p.plane.has_bounds = true;
    }
    p.provenance = provenance_of(pj, file, what);
    m.planes.push_back(std::move(p));
  }

  std::set<int> ids;
  const json& objects = array_of(member(j, "objects", file, "the file"), file, "objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string what = item("objects", i);
    const json& oj = objects[i];
    ModelObject o = object_of(oj, "name", dir, file, what, ids);
    const json& access = array_of(member(oj, "accessible_directions", file, what), file,
                                  what + ".accessible_directions");
    for (std::size_t k = 0; k < access.size(); ++k) {
      const std::string wa = what + item(".accessible_directions", k);
      recognize::AccessDirection a;
      a.direction = unit_of(member(access[k], "direction", file, wa), file, wa + ".direction");
      a.quality = number_of(member(access[k], "quality", file, wa), file, wa + ".quality");
      if (!(a.quality >= 0 && a.quality <= 1))
        throw io::FileError(file, wa + ".quality must be in [0, 1]");
      o.access.push_back(a);
    }
    // Grasps and the bounding volume are optional (files written before them have none).
    if (const auto it = oj.find("grasps"); it != oj.end()) {
      const json& grasps = array_of(*it, file, what + ".grasps");
      for (std::size_t k = 0; k < grasps.size(); ++k) {
        const std::string wg = what + item(".grasps", k);
        const json& gj = grasps[k];
        recognize::Grasp g;
        g.T_object_gripper = pose_of(member(gj, "T_object_gripper", file, wg), file, wg + ".T_object_gripper");
        g.width_m = number_of(member(gj, "width_m", file, wg), file, wg + ".width_m");
        g.quality = number_of(member(gj, "quality", file, wg), file, wg + ".quality");
        if (const auto e = gj.find("epsilon"); e != gj.end()) g.epsilon = number_of(*e, file, wg + ".epsilon");
        if (const auto v = gj.find("volume"); v != gj.end()) g.volume = number_of(*v, file, wg + ".volume");
        if (const auto f = gj.find("force_closure"); f != gj.end()) g.force_closure = bool_of(*f, file, wg + ".force_closure");
        if (const auto ps = gj.find("preshape"); ps != gj.end()) g.preshape = string_of(*ps, file, wg + ".preshape");
        if (!(g.width_m >= 0) || !(g.quality >= 0 && g.quality <= 1) || !(g.epsilon >= 0) || !(g.volume >= 0)) {
          throw io::FileError(file, wg + " needs width_m, epsilon, volume >= 0 and quality in [0, 1]");
        }
        o.grasps.push_back(std::move(g));
      }
    }
    if (const auto it = oj.find("volume"); it != oj.end()) {
      o.volume = primitive_of(*it, file, what + ".volume", "T_object_volume");
    }
    if (const auto it = oj.find("surface"); it != oj.end()) {
      o.surface = primitive_of(*it, file, what + ".surface", "T_object_surface");
    }
    o.provenance = provenance_of(oj, file, what);
    m.objects.push_back(std::move(o));
  }
  if (const auto it = j.find("views"); it != j.end()) {
    const json& views = array_of(*it, file, "views");
    for (std::size_t i = 0; i < views.size(); ++i) {
      const std::string what = item("views", i);
      ModelView v;
      v.name = string_of(member(views[i], "name", file, what), file, what + ".name");
      v.T_world_camera = pose_of(member(views[i], "T_world_camera", file, what), file, what + ".T_world_camera");
      v.registered = bool_of(member(views[i], "registered", file, what), file, what + ".registered");
      v.status = string_of(member(views[i], "status", file, what), file, what + ".status");
      m.views.push_back(std::move(v));
    }
  }
  m.obstacles_provenance = provenance_of(j.contains("obstacles_provenance") ? json{{"provenance", j["obstacles_provenance"]}} : json::object(), file, "obstacles");

  if (const auto it = j.find("locality"); it != j.end()) {
    octree::LocalitySphere s;
    s.centre = vector_of<3>(member(*it, "centre", file, "locality"), file, "locality.centre");
    s.radius_m = number_of(member(*it, "radius_m", file, "locality"), file, "locality.radius_m");
    if (!(s.radius_m > 0)) throw io::FileError(file, "locality.radius_m must be > 0");
    m.locality = s;
  }
  if (const auto it = j.find("obstacles"); it != j.end()) {
    const fs::path bt = inside(dir, *it, file, "obstacles");
    if (!fs::exists(bt))
      throw io::FileError(bt.string(), "is missing (named by obstacles of " + file + ")");
    try {
      m.obstacles = octree::read_octomap_bt(bt);
    } catch (const std::invalid_argument& e) {  // a tree the octree rejects is a malformed file
      throw io::FileError(bt.string(), e.what());
    }
  }
  return m;
}

}  // namespace

WorkspaceModel load_sim_ground_truth(const fs::path& sim_folder) {
  if (!fs::is_directory(sim_folder)) {
    throw io::FileError(sim_folder.string(),
                        fs::exists(sim_folder) ? "is not a folder" : "does not exist");
  }
  const fs::path path = sim_folder / kSimFile;
  const std::string file = path.string();
  if (!fs::exists(path))
    throw io::FileError(sim_folder.string(), "is not a wsm sim folder (it has no scene.json)");
  const json j = read_json(path);

  WorkspaceModel m;
  std::set<int> ids;
  const json& objects = array_of(member(j, "objects", file, "the file"), file, "objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string what = item("objects", i);
    const json& oj = objects[i];
    m.objects.push_back(object_of(oj, "model", sim_folder, file, what, ids));
    m.objects.back().provenance.source = "ground_truth";
  }

  // The table's size and height (x, y, height), when the file has them.
  std::optional<Eigen::Vector3d> table;
  if (const auto it = j.find("table"); it != j.end()) {
    const Eigen::Vector2d size =
        vector_of<2>(member(*it, "size_m", file, "table"), file, "table.size_m");
    const double height = number_of(member(*it, "height_m", file, "table"), file, "table.height_m");
    if (!(size.minCoeff() > 0)) throw io::FileError(file, "table.size_m must be > 0");
    table = Eigen::Vector3d(size.x(), size.y(), height);
  }
  const json& planes = array_of(member(j, "planes", file, "the file"), file, "planes");
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const std::string what = item("planes", i);
    ModelPlane p;
    p.name = string_of(member(planes[i], "name", file, what), file, what + ".name");
    p.plane = plane_of(planes[i], file, what);
    bound_sim_plane(p, table);
    m.planes.push_back(std::move(p));
  }
  return m;
}

void save_workspace(const fs::path& dir, const WorkspaceModel& model) {
  validate(model);
  std::error_code ec;
  fs::create_directories(dir / "models", ec);
  if (ec)
    throw io::FileError((dir / "models").string(), "cannot create the folder: " + ec.message());

  json j = {{"format", kFormat},
            {"version", kWorkspaceVersion},
            {"planes", json::array()},
            {"objects", json::array()}};
  for (const ModelPlane& p : model.planes) {
    json pj = plane_json(p);
    pj["provenance"] = provenance_json(p.provenance);
    j["planes"].push_back(std::move(pj));
  }
  for (const ModelObject& o : model.objects) {
    const std::string mesh = "models/" + mesh_file_name(o);
    io::write_ply(dir / mesh, o.mesh);
    json access = json::array();
    for (const recognize::AccessDirection& a : o.access) {
      access.push_back({{"direction", vector_json(a.direction)}, {"quality", a.quality}});
    }
    j["objects"].push_back({{"id", o.id},
                            {"name", o.name},
                            {"known", o.known},
                            {"target", o.target},
                            {"T_world_object", rows_json(o.T_world_object)},
                            {"mesh", mesh},
                            {"accessible_directions", std::move(access)},
                            {"provenance", provenance_json(o.provenance)}});
    if (!o.grasps.empty()) j["objects"].back()["grasps"] = grasps_json(o.grasps);
    if (o.volume) j["objects"].back()["volume"] = primitive_json(*o.volume, "T_object_volume");
    if (o.surface) j["objects"].back()["surface"] = primitive_json(*o.surface, "T_object_surface");
  }
  if (!model.views.empty()) {
    j["views"] = json::array();
    for (const ModelView& v : model.views) {
      j["views"].push_back({{"name", v.name}, {"T_world_camera", rows_json(v.T_world_camera)},
                            {"registered", v.registered}, {"status", v.status}, {"inliers", v.inliers},
                            {"rmse_m", v.rmse_m}});
    }
  }
  if (model.locality) {
    j["locality"] = {{"centre", vector_json(model.locality->centre)},
                     {"radius_m", model.locality->radius_m}};
  }
  if (model.obstacles) {
    octree::write_octomap_bt(*model.obstacles, dir / kObstacleFile);
    j["obstacles"] = kObstacleFile;
    j["obstacles_provenance"] = provenance_json(model.obstacles_provenance);
  }
  io::write_file_atomic(dir / kModelFile, j.dump(2) + "\n");
}

WorkspaceModel load_workspace(const fs::path& path) {
  // The path of either JSON file stands for its folder.
  fs::path dir = path;
  if (fs::is_regular_file(path) && (path.filename() == kModelFile || path.filename() == kSimFile)) {
    dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  }
  if (!fs::exists(dir)) throw io::FileError(path.string(), "does not exist");
  if (!fs::is_directory(dir)) throw io::FileError(path.string(), "is not a folder");
  if (fs::exists(dir / kModelFile)) return read_workspace_json(dir);
  if (fs::exists(dir / kSimFile)) return load_sim_ground_truth(dir);
  throw io::FileError(
      dir.string(),
      "holds neither workspace.json (a saved workspace model) nor scene.json (a wsm sim folder)");
}

}  // namespace wsm::scene
