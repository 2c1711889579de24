// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/object_database.h"

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/ply.h"

namespace wsm::recognize {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr char kMagic[4] = {'W', 'S', 'M', 'F'};
constexpr std::uint32_t kFeatureFileVersion = 1;
constexpr std::size_t kRecordBytes = 9 * sizeof(float) + sizeof(std::uint32_t);

static_assert(std::endian::native == std::endian::little, "features.bin is little-endian");

template <typename T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <typename T>
T get(const std::string& in, std::size_t& at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

json pose_json(const core::Pose& T) {
  json a = json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(T.matrix()(r, c));
  }
  return a;
}

core::Pose pose_of(const json& a, const std::string& file) {
  if (!a.is_array() || a.size() != 16) throw io::FileError(file, "a pose must be 16 numbers (4x4 row-major)");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = a.at(static_cast<std::size_t>(i)).get<double>();
  core::Pose T;
  T.matrix() = m;
  if (!m.allFinite() || (T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
    throw io::FileError(file, "a pose is not a rigid transform");
  }
  return T;
}

std::string encode_features(const ObjectEntry& e) {
  std::string out(kMagic, 4);
  put(out, kFeatureFileVersion);
  put(out, static_cast<std::uint32_t>(e.features.size()));
  put(out, static_cast<std::uint32_t>(features::kDescriptorSize));
  for (std::size_t i = 0; i < e.features.size(); ++i) {
    const features::Keypoint3D& k = e.features.keypoints[i];
    for (int c = 0; c < 3; ++c) put(out, k.position[c]);
    for (int c = 0; c < 3; ++c) put(out, k.normal[c]);
    put(out, k.scale);
    put(out, k.orientation_rad);
    put(out, k.metric_scale);
    put(out, i < e.feature_views.size() ? e.feature_views[i] : 1U);
  }
  out.append(reinterpret_cast<const char*>(e.features.descriptors.data()), e.features.descriptors.size());
  return out;
}

void decode_features(const std::string& in, const std::string& file, std::size_t expected, ObjectEntry& e) {
  if (in.size() < 16 || std::memcmp(in.data(), kMagic, 4) != 0) throw io::FileError(file, "not a wsm feature file");
  std::size_t at = 4;
  const auto version = get<std::uint32_t>(in, at);
  const auto count = get<std::uint32_t>(in, at);
  const auto dsize = get<std::uint32_t>(in, at);
  if (version != kFeatureFileVersion) {
    throw io::FileError(file, core::format_message("", "feature file version ", version, " (this wsm reads ",
                                                   kFeatureFileVersion, ")"));
  }
  if (dsize != static_cast<std::uint32_t>(features::kDescriptorSize)) {
    throw io::FileError(file, core::format_message("", "descriptor size ", dsize, " (expected 128)"));
  }
  if (count != expected) {
    throw io::FileError(file, core::format_message("", "holds ", count, " features, object.json says ", expected));
  }
  const std::size_t need = 16 + static_cast<std::size_t>(count) * (kRecordBytes + features::kDescriptorSize);
  if (in.size() != need) {
    throw io::FileError(file, core::format_message("", "is ", in.size(), " bytes, ", count, " features need ", need));
  }
  e.features.keypoints.resize(count);
  e.feature_views.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    features::Keypoint3D& k = e.features.keypoints[i];
    for (int c = 0; c < 3; ++c) k.position[c] = get<float>(in, at);
    for (int c = 0; c < 3; ++c) k.normal[c] = get<float>(in, at);
    k.scale = get<float>(in, at);
    k.orientation_rad = get<float>(in, at);
    k.metric_scale = get<float>(in, at);
    e.feature_views[i] = get<std::uint32_t>(in, at);
    if (!k.position.allFinite() || !std::isfinite(k.scale) || !std::isfinite(k.orientation_rad) ||
        !std::isfinite(k.metric_scale) || k.metric_scale < 0) {
      throw io::FileError(file, core::format_message("", "feature ", i, " has a non-finite position, scale or orientation"));
    }
  }
  e.features.descriptors.assign(in.begin() + static_cast<std::ptrdiff_t>(at), in.end());
}

bool plain_name(const std::string& n) {
  if (n.empty() || n == "." || n == ".." || n.size() > 200) return false;
  for (const char c : n) {
    if (c == '/' || c == '\\' || c == '\0') return false;
  }
  return true;
}

json read_json(const fs::path& p) {
  const std::string text = io::read_file(p, 64ULL << 20);
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw io::FileError(p.string(), "is not a JSON object");
  return j;
}

}  // namespace

int ObjectDatabase::find(const std::string& name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void save_database(const fs::path& dir, const ObjectDatabase& db) {
  constexpr const char* where = "wsm::recognize::save_database";
  std::set<std::string> names;
  for (const ObjectEntry& e : db.objects) {
    if (!plain_name(e.name) || !names.insert(e.name).second) {
      throw std::invalid_argument(core::format_message(where, "object name '", e.name,
                                                       "' is empty, not a plain file name, or repeated"));
    }
    e.features.check_consistent(where);
    e.mesh.check_consistent(where);
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::FileError(dir.string(), "cannot create the folder: " + ec.message());
  json index = {{"format", "wsm-object-database"}, {"version", kDatabaseVersion}, {"objects", json::array()}};
  for (const ObjectEntry& e : db.objects) {
    const fs::path od = dir / e.name;
    fs::create_directories(od, ec);
    if (ec) throw io::FileError(od.string(), "cannot create the folder: " + ec.message());
    json o = {{"name", e.name},       {"version", kDatabaseVersion}, {"mesh", "mesh.ply"},
              {"height_m", e.height_m}, {"radius_m", e.radius_m},     {"views", e.views},
              {"features", {{"file", "features.bin"}, {"count", e.features.size()}}}};
    io::write_ply(od / "mesh.ply", e.mesh);
    if (e.mesh.has_texture()) {
      io::write_image(od / "texture.png", e.mesh.texture);
      o["texture"] = "texture.png";
    }
    json access = json::array();
    for (const AccessDirection& a : e.access) {
      access.push_back({{"direction", {a.direction.x(), a.direction.y(), a.direction.z()}}, {"quality", a.quality}});
    }
    o["accessible_directions"] = access;
    json grasps = json::array();
    for (const Grasp& g : e.grasps) {
      grasps.push_back({{"T_object_gripper", pose_json(g.T_object_gripper)},
                        {"width_m", g.width_m},
                        {"quality", g.quality},
                        {"epsilon", g.epsilon},
                        {"volume", g.volume},
                        {"force_closure", g.force_closure},
                        {"preshape", g.preshape}});
    }
    o["grasps"] = grasps;
    io::write_file_atomic(od / "features.bin", encode_features(e));
    io::write_file_atomic(od / "object.json", o.dump(2) + "\n");
    index["objects"].push_back(e.name);
  }
  io::write_file_atomic(dir / "database.json", index.dump(2) + "\n");
}

ObjectDatabase load_database(const fs::path& dir) {
  const fs::path index_path = dir / "database.json";
  std::error_code ec;
  if (!fs::exists(index_path, ec)) {
    throw io::FileError(dir.string(), "is not an object database (no database.json; make one with `wsm db build`)");
  }
  const json index = read_json(index_path);
  const std::string ip = index_path.string();
  try {
    if (index.value("format", "") != "wsm-object-database") throw io::FileError(ip, "format is not wsm-object-database");
    const int version = index.at("version").get<int>();
    if (version > kDatabaseVersion || version < 1) {
      throw io::FileError(ip, core::format_message("", "version ", version, " (this wsm reads up to ", kDatabaseVersion,
                                                   ")"));
    }
    ObjectDatabase db;
    std::set<std::string> names;
    // A file named in object.json must lie in the object's folder: a plain file name.
    auto member = [](const json& o, const char* key, const fs::path& op) {
      const std::string n = o.at(key).get<std::string>();
      if (!plain_name(n)) throw io::FileError(op.string(), std::string(key) + " '" + n + "' is not a plain file name");
      return n;
    };
    for (const json& name : index.at("objects")) {
      ObjectEntry e;
      e.name = name.get<std::string>();
      if (!plain_name(e.name)) throw io::FileError(ip, "object name '" + e.name + "' is not a plain file name");
      if (!names.insert(e.name).second) throw io::FileError(ip, "object '" + e.name + "' is listed twice");
      const fs::path od = dir / e.name;
      const fs::path op = od / "object.json";
      const json o = read_json(op);
      try {
        if (o.value("version", 1) > kDatabaseVersion) {
          throw io::FileError(op.string(), core::format_message("", "version ", o.value("version", 1),
                                                                " (this wsm reads up to ", kDatabaseVersion, ")"));
        }
        e.height_m = o.at("height_m").get<double>();
        e.radius_m = o.at("radius_m").get<double>();
        const json& views = o.value("views", json(0));
        if (!views.is_number_integer() || views.get<long long>() < 0 || views.get<long long>() > 1000000) {
          throw io::FileError(op.string(), "views must be a whole number >= 0");
        }
        e.views = views.get<int>();
        e.mesh = io::read_ply_mesh(od / member(o, "mesh", op));
        if (o.contains("texture")) e.mesh.texture = io::read_image(od / member(o, "texture", op));
        try {
          e.mesh.check_consistent("mesh");
        } catch (const std::invalid_argument& ex) {
          throw io::FileError((od / member(o, "mesh", op)).string(), ex.what());
        }
        const json& f = o.at("features");
        const fs::path fp = od / member(f, "file", op);
        const json& count = f.at("count");
        if (!count.is_number_unsigned() || count.get<std::uint64_t>() > (1ULL << 32)) {
          throw io::FileError(op.string(), "features.count must be a whole number of features");
        }
        decode_features(io::read_file(fp, 1ULL << 30), fp.string(), count.get<std::size_t>(), e);
        for (const json& a : o.value("accessible_directions", json::array())) {
          AccessDirection d;
          const auto v = a.at("direction").get<std::vector<double>>();
          if (v.size() != 3) throw io::FileError(op.string(), "a direction must have 3 numbers");
          d.direction = Eigen::Vector3d(v[0], v[1], v[2]);
          if (!(d.direction.norm() > 0.5)) throw io::FileError(op.string(), "a direction must be a unit vector");
          d.direction.normalize();
          d.quality = a.value("quality", 1.0);
          e.access.push_back(d);
        }
        for (const json& g : o.value("grasps", json::array())) {
          Grasp gr;
          gr.T_object_gripper = pose_of(g.at("T_object_gripper"), op.string());
          gr.width_m = g.value("width_m", 0.0);
          gr.quality = g.value("quality", 1.0);
          gr.epsilon = g.value("epsilon", 0.0);
          gr.volume = g.value("volume", 0.0);
          gr.force_closure = g.value("force_closure", false);
          gr.preshape = g.value("preshape", std::string("default"));
          if (!(gr.width_m >= 0) || !(gr.quality >= 0 && gr.quality <= 1) || !(gr.epsilon >= 0) || !(gr.volume >= 0)) {
            throw io::FileError(op.string(), "a grasp needs width_m, epsilon, volume >= 0 and quality in [0, 1]");
          }
          e.grasps.push_back(std::move(gr));
        }
      } catch (const json::exception& ex) {
        throw io::FileError(op.string(), std::string("malformed: ") + ex.what());
      }
      if (!(e.height_m > 0) || !(e.radius_m > 0) || e.mesh.empty()) {
        throw io::FileError(op.string(), "needs height_m > 0, radius_m > 0 and a non-empty mesh");
      }
      db.objects.push_back(std::move(e));
    }
    return db;
  } catch (const json::exception& ex) {
    throw io::FileError(ip, std::string("malformed: ") + ex.what());
  }
}

}  // namespace wsm::recognize
