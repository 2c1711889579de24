// SPDX-License-Identifier: BSD-3-Clause
// URDF text → UrdfTree. urdfdom reads the model; TinyXML (which urdfdom is built on) checks the
// document first, so that malformed input becomes a FileError with a line number instead of a
// message urdfdom logs to the console, and reads Drake's collision filter groups, which
// urdfdom skips.
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <locale>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "urdf_tree.h"
#include "wsm/core/format.h"
#include "wsm/io/file_error.h"
#include "wsm/io/mesh_io.h"

namespace wsm::robot::detail {

namespace fs = std::filesystem;

namespace {

const char* attribute_or_empty(const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

// Numbers in the attributes urdfdom reads as numbers, and the geometry it requires: urdfdom
// logs these errors to the console, so they are found here first.
bool is_number_list(const char* text, int count) {
  std::istringstream in{std::string(text)};
  in.imbue(std::locale::classic());
  int n = 0;
  for (double v; in >> v;) ++n;
  return in.eof() && (count < 0 ? n > 0 : n == count);
}

void check_values(const TiXmlElement* e, const std::string& owner, const std::string& source) {
  static const std::map<std::string, std::vector<std::pair<std::string, int>>> kNumeric = {
      {"origin", {{"xyz", 3}, {"rpy", 3}}},
      {"axis", {{"xyz", 3}}},
      {"limit", {{"lower", 1}, {"upper", 1}, {"effort", 1}, {"velocity", 1}}},
      {"box", {{"size", 3}}},
      {"sphere", {{"radius", 1}}},
      {"cylinder", {{"radius", 1}, {"length", 1}}},
      {"mesh", {{"scale", 3}}},
      {"mass", {{"value", 1}}},
      {"inertia", {{"ixx", 1}, {"ixy", 1}, {"ixz", 1}, {"iyy", 1}, {"iyz", 1}, {"izz", 1}}},
      {"dynamics", {{"damping", 1}, {"friction", 1}}},
      {"mimic", {{"multiplier", 1}, {"offset", 1}}},
      {"color", {{"rgba", 4}}},
  };
  static const std::map<std::string, std::vector<std::string>> kRequired = {
      {"box", {"size"}},
      {"sphere", {"radius"}},
      {"cylinder", {"radius", "length"}},
      {"mesh", {"filename"}}};
  for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (auto it = kNumeric.find(c->ValueStr()); it != kNumeric.end()) {
      for (const auto& [attribute, count] : it->second) {
        const char* v = c->Attribute(attribute.c_str());
        if (v && !is_number_list(v, count)) {
          throw io::FileError(
              source, core::format_message("", owner, ": <", c->ValueStr(), " ", attribute, "=\"",
                                           v, "\"> at line ", c->Row(), " needs ", count,
                                           count == 1 ? " number" : " numbers"));
        }
      }
    }
    if (auto it = kRequired.find(c->ValueStr()); it != kRequired.end()) {
      for (const std::string& attribute : it->second) {
        if (!c->Attribute(attribute.c_str())) {
          throw io::FileError(
              source, core::format_message("", owner, ": <", c->ValueStr(), "> at line ", c->Row(),
                                           " has no ", attribute));
        }
      }
    }
    if (c->ValueStr() == "geometry" &&
        (e->ValueStr() == "collision" || e->ValueStr() == "visual")) {
      const TiXmlElement* shape = c->FirstChildElement();
      if (!shape || !kRequired.count(shape->ValueStr())) {
        throw io::FileError(source,
                            core::format_message("", owner, ": <geometry> at line ", c->Row(),
                                                 " holds no box, sphere, cylinder or mesh"));
      }
    }
    // Down the elements urdfdom reads (not vendor extensions such as Drake's capsules).
    static const std::set<std::string> kContainers = {"inertial", "visual", "collision", "geometry",
                                                      "material"};
    if (kContainers.count(c->ValueStr())) check_values(c, owner, source);
  }
}

// The structure urdfdom only logs about when it rejects a model: names, joint types, the links
// a joint names, single parents, limits of revolute and prismatic joints, numbers, geometry.
void check_structure(const TiXmlElement* robot, const std::string& source) {
  std::set<std::string> links;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const std::string name = attribute_or_empty(l, "name");
    if (name.empty())
      throw io::FileError(source,
                          core::format_message("", "a <link> at line ", l->Row(), " has no name"));
    if (!links.insert(name).second)
      throw io::FileError(source, "link '" + name + "' is defined twice");
    check_values(l, "link '" + name + "'", source);
  }
  if (links.empty()) throw io::FileError(source, "the URDF has no <link>");
  static const std::set<std::string> kTypes = {"fixed",     "revolute", "continuous",
                                               "prismatic", "floating", "planar"};
  std::set<std::string> joints, children;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const std::string name = attribute_or_empty(j, "name");
    if (name.empty())
      throw io::FileError(source,
                          core::format_message("", "a <joint> at line ", j->Row(), " has no name"));
    if (!joints.insert(name).second)
      throw io::FileError(source, "joint '" + name + "' is defined twice");
    check_values(j, "joint '" + name + "'", source);
    const std::string type = attribute_or_empty(j, "type");
    if (!kTypes.count(type))
      throw io::FileError(source, "joint '" + name + "' has unknown type '" + type + "'");
    for (const char* tag : {"parent", "child"}) {
      const TiXmlElement* e = j->FirstChildElement(tag);
      const std::string link = e ? attribute_or_empty(e, "link") : "";
      if (link.empty())
        throw io::FileError(source, "joint '" + name + "' has no <" + tag + " link=...>");
      if (!links.count(link))
        throw io::FileError(source, "joint '" + name + "' names " + tag + " link '" + link +
                                        "', which is not defined");
      if (std::string(tag) == "child" && !children.insert(link).second) {
        throw io::FileError(source, "link '" + link + "' is the child of two joints");
      }
    }
    if (type == "revolute" || type == "prismatic") {
      const TiXmlElement* limit = j->FirstChildElement("limit");
      if (!limit || !limit->Attribute("effort") || !limit->Attribute("velocity")) {
        throw io::FileError(
            source, "joint '" + name + "' (" + type + ") needs <limit> with effort and velocity");
      }
    }
  }
  if (children.size() + 1 != links.size()) {
    throw io::FileError(
        source,
        core::format_message("", "the links do not form one tree (", links.size(), " links, ",
                             links.size() - children.size(), " without a parent joint)"));
  }
}

void read_filter_groups(const TiXmlElement* robot, UrdfTree& tree) {
  std::map<std::string, std::vector<std::string>> members, ignores;
  for (const TiXmlElement* g = robot->FirstChildElement("drake:collision_filter_group"); g;
       g = g->NextSiblingElement("drake:collision_filter_group")) {
    const std::string name = attribute_or_empty(g, "name");
    for (const TiXmlElement* m = g->FirstChildElement("drake:member"); m;
         m = m->NextSiblingElement("drake:member")) {
      members[name].push_back(attribute_or_empty(m, "link"));
    }
    for (const TiXmlElement* i = g->FirstChildElement("drake:ignored_collision_filter_group"); i;
         i = i->NextSiblingElement("drake:ignored_collision_filter_group")) {
      ignores[name].push_back(attribute_or_empty(i, "name"));
    }
  }
  for (const auto& [group, ignored] : ignores) {
    for (const std::string& other : ignored) {
      for (const std::string& a : members[group]) {
        for (const std::string& b : members[other]) {
          if (a != b) tree.ignored_pairs.emplace_back(a, b);
        }
      }
    }
  }
}

core::Pose to_pose(const urdf::Pose& p) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// Where a mesh filename of the URDF points to (see RobotModel::parse_urdf); `tried` lists the
// candidates for the error message.
fs::path resolve_mesh(const std::string& filename, const fs::path& root,
                      std::vector<fs::path>& tried) {
  constexpr std::string_view kFile = "file://", kPackage = "package://";
  if (filename.rfind(kFile, 0) == 0) {
    tried.emplace_back(filename.substr(kFile.size()));
    return fs::exists(tried.back()) ? tried.back() : fs::path{};
  }
  if (filename.rfind(kPackage, 0) == 0) {
    const std::string rest = filename.substr(kPackage.size());  // pkg/rel/path
    const std::size_t slash = rest.find('/');
    const fs::path with_package = rest,
                   relative = slash == std::string::npos ? rest : rest.substr(slash + 1);
    fs::path dir = root;
    for (int level = 0; level < 5; ++level) {
      for (const fs::path& candidate : {dir / with_package, dir / relative}) {
        tried.push_back(candidate);
        if (fs::exists(candidate)) return candidate;
      }
      if (!dir.has_parent_path() || dir.parent_path() == dir) break;
      dir = dir.parent_path();
    }
    return {};
  }
  const fs::path p = fs::path(filename).is_absolute() ? fs::path(filename) : root / filename;
  tried.push_back(p);
  return fs::exists(p) ? p : fs::path{};
}

class MeshCache {
 public:
  MeshCache(fs::path root, const std::string& source) : root_(std::move(root)), source_(source) {}

  std::shared_ptr<const core::Mesh> get(const std::string& link, const urdf::Mesh& m) {
    std::vector<fs::path> tried;
    const fs::path path = resolve_mesh(m.filename, root_, tried);
    if (path.empty()) {
      std::string where;
      for (const fs::path& t : tried) where += (where.empty() ? "" : ", ") + t.string();
      throw io::FileError(source_, "link '" + link + "': collision mesh '" + m.filename +
                                       "' not found (looked for " + where + ")");
    }
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    if (!scale.allFinite() || (scale.array() == 0).any()) {
      throw io::FileError(source_, "link '" + link + "': mesh scale must be finite and non-zero");
    }
    const std::string key =
        core::format_message("", path.string(), '|', scale.x(), ',', scale.y(), ',', scale.z());
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    core::Mesh loaded;
    try {
      loaded = io::load_mesh(path, {.scale = 1.0, .load_texture = false});
    } catch (const io::FileError& e) {
      throw io::FileError(source_, "link '" + link + "': collision mesh: " + e.what());
    }
    auto mesh = std::make_shared<core::Mesh>();
    mesh->triangles = std::move(loaded.triangles);
    mesh->vertices = std::move(loaded.vertices);
    const Eigen::Vector3f s = scale.cast<float>();
    for (Eigen::Vector3f& v : mesh->vertices) v = v.cwiseProduct(s);
    cache_.emplace(key, mesh);
    return mesh;
  }

 private:
  fs::path root_;
  const std::string& source_;
  std::map<std::string, std::shared_ptr<const core::Mesh>> cache_;
};

CollisionShape to_shape(const urdf::Collision& c, const std::string& link, MeshCache& meshes,
                        const std::string& source) {
  if (!c.geometry)
    throw io::FileError(source, "link '" + link + "': a <collision> has no geometry");
  CollisionShape s;
  s.T_link_shape = to_pose(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::SPHERE:
      s.kind = ShapeKind::sphere;
      s.size = {static_cast<const urdf::Sphere&>(*c.geometry).radius, 0, 0};
      break;
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(*c.geometry).dim;
      s.kind = ShapeKind::box;
      s.size = {d.x, d.y, d.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
      s.kind = ShapeKind::cylinder;
      s.size = {cyl.radius, cyl.length, 0};
      break;
    }
    case urdf::Geometry::MESH:
      s.kind = ShapeKind::mesh;
      s.size = Eigen::Vector3d::Zero();
      s.mesh = meshes.get(link, static_cast<const urdf::Mesh&>(*c.geometry));
      return s;
  }
  const int used = s.kind == ShapeKind::sphere ? 1 : s.kind == ShapeKind::cylinder ? 2 : 3;
  for (int i = 0; i < used; ++i) {
    if (!(std::isfinite(s.size[i]) && s.size[i] > 0)) {
      throw io::FileError(
          source, core::format_message("", "link '", link, "': collision shape size ", s.size[i],
                                       " must be finite and > 0"));
    }
  }
  return s;
}

}  // namespace

UrdfTree read_urdf(std::string_view xml, const fs::path& mesh_root, const std::string& source) {
  const std::string text(xml);
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    throw io::FileError(
        source, core::format_message("", "malformed XML at line ", doc.ErrorRow(), ", column ",
                                     doc.ErrorCol(), ": ", doc.ErrorDesc()));
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || robot->ValueStr() != "robot") {
    throw io::FileError(source, "not a URDF: the root element is not <robot>");
  }
  if (!robot->Attribute("name")) throw io::FileError(source, "<robot> has no name");
  check_structure(robot, source);

  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model)
    throw io::FileError(source, "urdfdom rejected the model (an attribute is not a number?)");

  UrdfTree tree;
  tree.source = source;
  tree.name = model->getName();
  std::map<std::string, int> link_index;
  MeshCache meshes(mesh_root, source);
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const std::string name = l->Attribute("name");
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    UrdfLink out;
    out.name = name;
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (c) out.shapes.push_back(to_shape(*c, name, meshes, source));
    }
    link_index[name] = static_cast<int>(tree.links.size());
    tree.links.push_back(std::move(out));
  }
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const urdf::JointConstSharedPtr joint = model->getJoint(j->Attribute("name"));
    UrdfJoint out;
    out.name = joint->name;
    out.parent = link_index.at(joint->parent_link_name);
    out.child = link_index.at(joint->child_link_name);
    out.T_parent_joint = to_pose(joint->parent_to_joint_origin_transform);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
        out.type = UrdfJointType::revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = UrdfJointType::continuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = UrdfJointType::prismatic;
        break;
      case urdf::Joint::FLOATING:
        out.type = UrdfJointType::floating;
        break;
      case urdf::Joint::PLANAR:
        out.type = UrdfJointType::planar;
        break;
      default:
        out.type = UrdfJointType::fixed;
        break;
    }
    const bool movable = out.type == UrdfJointType::revolute ||
                         out.type == UrdfJointType::continuous ||
                         out.type == UrdfJointType::prismatic;
    if (movable) {
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-9)
        throw io::FileError(source, "joint '" + out.name + "' has a zero axis");
      out.axis = axis.normalized();
    }
    if (out.type == UrdfJointType::continuous) {
      out.lower = -std::numbers::pi;
      out.upper = std::numbers::pi;
    } else if (movable && joint->limits) {
      out.lower = joint->limits->lower;
      out.upper = joint->limits->upper;
      if (!(std::isfinite(out.lower) && std::isfinite(out.upper) && out.lower <= out.upper)) {
        throw io::FileError(
            source, core::format_message("", "joint '", out.name, "' has limits [", out.lower, ", ",
                                         out.upper, "] (lower must be <= upper)"));
      }
    }
    const int index = static_cast<int>(tree.joints.size());
    tree.links[out.parent].child_joints.push_back(index);
    tree.links[out.child].parent_joint = index;
    tree.joints.push_back(std::move(out));
  }
  for (int i = 0; i < static_cast<int>(tree.links.size()); ++i) {
    if (tree.links[i].parent_joint < 0) tree.root = i;
  }
  read_filter_groups(robot, tree);
  return tree;
}

}  // namespace wsm::robot::detail
