// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/io/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"

namespace wsm::io {

namespace {

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 core::Mesh& out, bool& any_colors, bool& any_uvs, int depth) {
  if (depth > 256) return;  // pathological node graphs
  const aiMatrix4x4 T = parent * node.mTransformation;
  aiMatrix3x3 N(T);
  N.Inverse().Transpose();  // normals transform with the inverse transpose
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = T * mesh.mVertices[i];
      out.vertices.emplace_back(p.x, p.y, p.z);
      if (mesh.HasNormals()) {
        aiVector3D n = N * mesh.mNormals[i];
        n.Normalize();
        out.normals.emplace_back(n.x, n.y, n.z);
      } else {
        out.normals.emplace_back(0.f, 0.f, 0.f);
      }
      if (mesh.HasVertexColors(0)) {
        const aiColor4D& c = mesh.mColors[0][i];
        auto byte = [](float v) {
          return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255.f));
        };
        out.colors.push_back({byte(c.r), byte(c.g), byte(c.b)});
        any_colors = true;
      } else {
        out.colors.push_back({200, 200, 200});
      }
      if (mesh.HasTextureCoords(0)) {
        out.uvs.emplace_back(mesh.mTextureCoords[0][i].x, mesh.mTextureCoords[0][i].y);
        any_uvs = true;
      } else {
        out.uvs.emplace_back(0.f, 0.f);
      }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    append_node(scene, *node.mChildren[c], T, out, any_colors, any_uvs, depth + 1);
  }
}

}  // namespace

core::Mesh load_mesh(const std::filesystem::path& path, const MeshLoadParams& params) {
  if (!(std::isfinite(params.scale) && params.scale > 0)) {
    throw std::invalid_argument(core::format_message("wsm::io::load_mesh", "scale=", params.scale,
                                                     " must be finite and > 0"));
  }
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileError(name, "does not exist or is not a file");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw FileError(name, std::string("cannot be read as a mesh: ") + importer.GetErrorString());
  }
  core::Mesh mesh;
  bool any_colors = false, any_uvs = false;
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), mesh, any_colors, any_uvs, 0);
  if (mesh.triangles.empty()) throw FileError(name, "holds no triangles");
  const bool all_normals = std::all_of(mesh.normals.begin(), mesh.normals.end(),
                                       [](const Eigen::Vector3f& n) { return n.squaredNorm() > 0; });
  if (!all_normals) mesh.compute_vertex_normals();
  if (!any_colors) mesh.colors.clear();
  if (!any_uvs) mesh.uvs.clear();
  if (any_uvs && params.load_texture) {
    for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
      aiString tex;
      if (scene->mMaterials[m]->GetTexture(aiTextureType_DIFFUSE, 0, &tex) != AI_SUCCESS) continue;
      const std::filesystem::path file = path.parent_path() / tex.C_Str();
      try {
        core::ImageU8 img = read_image(file);
        if (img.channels == 3) mesh.texture = std::move(img);
      } catch (const FileError&) {
        // A missing or unreadable texture leaves the mesh untextured (e.g. the YCB copies).
      }
      break;
    }
  }
  if (params.scale != 1.0) mesh.scale(static_cast<float>(params.scale));
  return mesh;
}

}  // namespace wsm::io
