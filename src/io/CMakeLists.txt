# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(io
  SOURCES dataset.cpp file_access.cpp gltf_write.cpp image_io.cpp intrinsics.cpp lzf_decode.cpp
          mesh_io.cpp pcd_header.cpp pcd_read.cpp pcd_write.cpp ply_read.cpp ply_write.cpp pose_list.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS liblzf::liblzf assimp::assimp nlohmann_json::nlohmann_json opencv_core
               opencv_imgproc opencv_imgcodecs)
