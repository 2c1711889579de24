# SPDX-License-Identifier: BSD-3-Clause
add_executable(wsm main.cpp load_input.cpp json_out.cpp plane_options.cpp info_command.cpp convert_command.cpp
                   sim_command.cpp planes_command.cpp segment_command.cpp stereo_command.cpp db_command.cpp
                   recognize_command.cpp recognize_cad.cpp octree_command.cpp view_keypoints.cpp register_command.cpp registration_view.cpp model_command.cpp
                   access_command.cpp plan_command.cpp robot_command.cpp workspace_target.cpp config_command.cpp
                   cycle_run.cpp demo_command.cpp calibrate_common.cpp calibrate_command.cpp calibrate_extrinsics.cpp info_calibration.cpp
                   depth_command.cpp depth_register.cpp grasps_command.cpp grasp_subjects.cpp)
target_link_libraries(wsm PRIVATE wsm::io wsm::sim wsm::segment wsm::sensing wsm::grasp wsm::features wsm::recognize wsm::octree wsm::scene wsm::registration wsm::access wsm::plan wsm::robot wsm::cycle
                                  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(wsm PRIVATE WSM_VERSION="${PROJECT_VERSION}")
wsm_set_warnings(wsm)
wsm_set_sanitizers(wsm)
# wsm view: the static file server of an export's report (one thread per connection)
target_sources(wsm PRIVATE view_command.cpp viewer_assets.cpp)
target_link_libraries(wsm PRIVATE Threads::Threads)
