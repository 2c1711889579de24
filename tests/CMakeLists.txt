# SPDX-License-Identifier: BSD-3-Clause
include(GoogleTest)

# The shared data lives beside the checkout (../shared/data); tests that need it skip when it
# is absent. WSM_DATA_DIR in the environment overrides this at run time.
get_filename_component(WSM_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

function(wsm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE WSM_TEST_DATA_DIR="${WSM_TEST_DATA_DIR}")
  wsm_set_warnings(${name})
  # Error-path tests call [[nodiscard]] functions only to see them throw.
  target_compile_options(${name} PRIVATE -Wno-unused-result)
  wsm_set_sanitizers(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ${ARG_PROPERTIES})
endfunction()

wsm_add_test(test_core
  SOURCES core/test_cloud.cpp core/test_camera_pose_plane.cpp core/test_mesh.cpp
          core/test_stage_timer.cpp core/test_depth_to_cloud.cpp core/test_parallel.cpp core/test_pose_fit.cpp
          core/test_convex_hull_2d.cpp
  LIBS wsm::core)

wsm_add_test(test_io
  SOURCES io/test_pcd.cpp io/test_ply.cpp io/test_mesh_io.cpp io/test_image_io.cpp
          io/test_intrinsics.cpp io/test_dataset.cpp io/test_file_access.cpp io/test_lzf_decode.cpp
          io/test_gltf.cpp io/test_pose_list.cpp
  LIBS wsm::io liblzf::liblzf assimp::assimp nlohmann_json::nlohmann_json)
# White-box tests of the io module's private helpers (the LZF decoder).
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/src)

wsm_add_test(test_render
  SOURCES render/test_renderer.cpp render/test_depth_span.cpp core/test_mesh_primitives.cpp
  LIBS wsm::render)
wsm_add_test(test_sim SOURCES sim/test_sim.cpp sim/test_calibration_target.cpp sim/test_calibration_dataset.cpp
                               sim/test_charuco_target.cpp
             LIBS wsm::sim nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_calib3d opencv_aruco)
wsm_add_test(test_features SOURCES features/test_keypoints.cpp LIBS wsm::features wsm::sim)
wsm_add_test(test_planes SOURCES planes/test_extract_planes.cpp planes/test_plane_bounds.cpp planes/test_update_planes.cpp LIBS wsm::planes wsm::sim)

# The renderer must work with no display and a bare environment, as CI runs it.
add_test(NAME render_with_bare_environment
  COMMAND env -i PATH=/usr/bin:/bin $<TARGET_FILE:test_render>
          --gtest_filter=Renderer.FrontoParallelPlane*:Renderer.LinePass*)

if(WSM_BUILD_CLI)
  # The issue's example: the PCL mug scene is 640 x 480 with 209280 finite points.
  set(mug "${WSM_TEST_DATA_DIR}/pcl_table_scenes/table_scene_mug_stereo_textured.pcd")
  add_test(NAME cli_info_mug_scene
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" info \"$1\" --json"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_info_mug_scene PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"finite_points\": 209280,.*\"height\": 480,.*\"width\": 640")
  add_test(NAME cli_missing_file_fails COMMAND wsm info does-not-exist.pcd)
  set_tests_properties(cli_missing_file_fails PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: does-not-exist.pcd: cannot open")
  # wsm sim with no display and a bare environment, as CI runs it; its output reads back.
  add_test(NAME cli_sim_bare_environment
    COMMAND sh -c "d=$(mktemp -d) && env -i PATH=/usr/bin:/bin \"$0\" sim --out \"$d\" --views 2 --objects 1 --clutter 1 && \"$0\" info \"$d\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_sim_bare_environment PROPERTIES
    PASS_REGULAR_EXPRESSION "frames:  2; first view_00: colour 640x480, depth 640x480, camera pose yes, 2 ground-truth objects")
  # wsm sim --textureless: exit 0 and the flag in scene.json; the known objects' PLY files carry
  # their colours, so only the clutter object has a texture PNG (ok is echoed only on success).
  add_test(NAME cli_sim_textureless
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --objects 2 --clutter 1 --textureless && grep -q '\"textureless\": true' \"$d/scene.json\" && test $(ls \"$d\"/models/*.ply | wc -l) -eq 3 && test $(ls \"$d\"/models/*.png | wc -l) -eq 1 && echo textureless-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_sim_textureless PROPERTIES
    PASS_REGULAR_EXPRESSION "wrote [^\n]*: 3 objects \\(target [a-z_0-9]+\\), 1 rgbd views, known objects textureless.*textureless-ok")
  # wsm sim --calibration camera: three chessboard views and their ground truth (ok is echoed
  # only when the three images and truth.json with the camera and the poses exist).
  add_test(NAME cli_sim_calibration_camera
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --calibration camera --views 3 --out \"$d\" && test -s \"$d/view_000.png\" && test -s \"$d/view_002.png\" && test ! -e \"$d/view_003.png\" && grep -q '\"distortion_model\": \"plumb_bob\"' \"$d/truth.json\" && grep -q '\"T_board_camera\"' \"$d/truth.json\" && echo calibration-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_sim_calibration_camera PROPERTIES
    PASS_REGULAR_EXPRESSION "wrote [^\n]*: camera calibration data set \\(chessboard\\), 3 views, 4 files \\(view_000.png ... view_002.png, truth.json\\).*calibration-ok")
  add_test(NAME cli_sim_calibration_charuco_stereo
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --calibration stereo --pattern charuco --views 2 --out \"$d\" && test -s \"$d/left_001.png\" && test -s \"$d/right_001.png\" && grep -q '\"type\": \"charuco\"' \"$d/truth.json\" && grep -q '\"baseline_m\"' \"$d/truth.json\" && echo charuco-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_sim_calibration_charuco_stereo PROPERTIES
    PASS_REGULAR_EXPRESSION "stereo calibration data set \\(charuco\\), 2 views, 5 files.*charuco-ok")
  add_test(NAME cli_planes_mug_scene
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" planes \"$1\" --json"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_planes_mug_scene PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"planes\": \\[.*\"area_m2\".*\"hull\".*\"inliers\": [0-9]+.*\"normal\".*\"obb\".*\"timing_ms\"")
  set(milk "${WSM_TEST_DATA_DIR}/pcl_table_scenes/milk_cartoon_all_small_clorox.pcd")
  add_test(NAME cli_segment_milk_scene
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" segment \"$1\""
            $<TARGET_FILE:wsm> ${milk})
  set_tests_properties(cli_segment_milk_scene PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "table: +plane 0.*clusters: [0-9]+.*0: 1[0-9][0-9][0-9][0-9] points")
  # Search-space reduction: every point of the milk carton (25 cm tall, on the floor) is within
  # 30 cm above the support plane.
  set(milk_model "${WSM_TEST_DATA_DIR}/pcl_table_scenes/milk.pcd")
  add_test(NAME cli_segment_search_space
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" segment \"$1\" --keypoints \"$2\" --object-height 0.3"
            $<TARGET_FILE:wsm> ${milk} ${milk_model})
  set_tests_properties(cli_segment_search_space PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "search: +13704 of 13704 keypoints within 0.30 m above the table")
  # A simulated view in the world frame: the table (z = 0.74 m, not the floor around it) is found
  # with up = +z and objects stand on it.
  add_test(NAME cli_segment_sim_world
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 -q && \"$0\" segment \"$d\" --world --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_segment_sim_world PROPERTIES
    PASS_REGULAR_EXPRESSION "\"clusters\": \\[.*\"roi\": \\[.*\"frame\": \"world\".*\"table\": {[^}]*\"d\": -0\\.7[34].*\"up\": \\[[^]]*1.0")
  add_test(NAME cli_planes_world_needs_a_pose
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" planes \"$1\" --world"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_planes_world_needs_a_pose PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "has no camera pose; drop --world")
  add_test(NAME cli_help COMMAND wsm info --help)
  set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "--intrinsics")
  # wsm stereo on a simulated stereo view: a cloud written, most pixels matched.
  add_test(NAME cli_stereo_sim_view
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --sensor stereo --views 1 --objects 2 --clutter 1 -q && \"$0\" stereo \"$d/view_00\" --out \"$d/cloud.pcd\" --json && \"$0\" info \"$d/cloud.pcd\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_stereo_sim_view PROPERTIES
    PASS_REGULAR_EXPRESSION "\"baseline_m\": 0\\.12,.*\"depth_m\": {.*\"out\": [^\n]*cloud\\.pcd\".*\"points\": [0-9]+,.*\"timing_ms\".*\"valid_fraction\": 0\\.[6-9].*size: +640 x 480 \\(organized\\)")
  add_test(NAME cli_stereo_needs_a_stereo_view
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --objects 1 --clutter 0 -q && \"$0\" stereo \"$d/view_00\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_stereo_needs_a_stereo_view PROPERTIES PASS_REGULAR_EXPRESSION "is not a stereo view")
  # An uncalibrated pair (the Middlebury cones, TIFF files named .png): disparity only.
  set(cones "${WSM_TEST_DATA_DIR}/middlebury_cones_stereo")
  add_test(NAME cli_stereo_cones_disparity
    COMMAND sh -c "test -f \"$1/left.png\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" stereo \"$1/left.png\" \"$1/right.png\" --num-disparities 64"
            $<TARGET_FILE:wsm> ${cones})
  set_tests_properties(cli_stereo_cones_disparity PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "450x375x1.*disparities 0 \\.\\.\\. 63 px.*disparity: 8[0-9]\\.[0-9] % of pixels valid")
  # wsm depth filter on a simulated time-of-flight view: about 1 % of the pixels flying (the
  # simulator's jump edges), most smoothed; the depth and the class mask written.
  add_test(NAME cli_depth_filter_sim_tof
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --sensor tof --views 1 -q && \"$0\" depth filter \"$d/view_00\" --out \"$d/f.png\" --json && test -s \"$d/f.png\" && test -s \"$d/f.classes.png\" && echo filter-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_depth_filter_sim_tof PROPERTIES
    PASS_REGULAR_EXPRESSION "\"flying_fraction\": 0\\.0[0-2][0-9]*,.*\"input_valid\": [0-9]+,.*\"smoothed_fraction\": 0\\.9.*filter-ok")
  # A real Kinect frame (organized PCD, depth = z): a few flying pixels along the outlines.
  set(kinect_frame "${WSM_TEST_DATA_DIR}/pcl_kinect_grabber_frames/frame_20121214T142255.814212.pcd")
  add_test(NAME cli_depth_filter_kinect_frame
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" depth filter \"$1\" --sensor kinect"
            $<TARGET_FILE:wsm> ${kinect_frame})
  set_tests_properties(cli_depth_filter_kinect_frame PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "valid: +2[0-9][0-9][0-9][0-9][0-9] pixels.*flying: +[0-9]+ \\([0-2]\\.[0-9]+ % of valid\\), removed")
  # wsm depth correct with the sim folder's known planes (table, floor, wall) and the views'
  # poses: fitted on one view, applied to the other. The simulator's depth has no bias, so the
  # correction stays below a centimetre everywhere.
  add_test(NAME cli_depth_correct_sim_planes
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --sensor tof --views 2 -q && \"$0\" depth correct --workspace \"$d\" --fit \"$d/view_00\" --apply \"$d/view_01\" --out \"$d/c\" --json && test -s \"$d/c/view_01.depth.png\" && \"$0\" depth correct --model \"$d/c/correction.json\" --apply \"$d/view_00\" --out \"$d/c2\" -q && test -s \"$d/c2/view_00.depth.png\" && echo correct-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_depth_correct_sim_planes PROPERTIES
    PASS_REGULAR_EXPRESSION "\"max_abs_correction_mm\": [0-9]\\.[0-9]*,.*\"name\": \"table\".*\"name\": \"floor\".*\"name\": \"wall\".*\"status\": \"ok\".*\"model\": {.*\"degree\": 1.*correct-ok")
  # Bad input exits 2 with the reason: an undecodable depth image, and a fit without planes.
  add_test(NAME cli_depth_filter_bad_image
    COMMAND sh -c "d=$(mktemp -d) && printf 'not an image' > \"$d/bad.png\" && \"$0\" depth filter \"$d/bad.png\"; rc=$?; rm -rf \"$d\"; echo \"exit $rc\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_depth_filter_bad_image PROPERTIES
    PASS_REGULAR_EXPRESSION "bad\\.png: cannot be decoded as an image.*exit 2")
  add_test(NAME cli_depth_correct_needs_planes
    COMMAND sh -c "\"$0\" depth correct --fit depth.png; echo \"exit $?\"" $<TARGET_FILE:wsm>)
  set_tests_properties(cli_depth_correct_needs_planes PROPERTIES
    PASS_REGULAR_EXPRESSION "--fit needs the known planes: --plane A B C D \\(camera frame\\) or --workspace DIR.*exit 2")
  # wsm calibrate on simulated data sets (the accuracy against truth is tested in
  # test_calibration): each calibration runs, reports sub-pixel residuals and writes a file that
  # wsm info reads back; bad input (a wrong pattern size, a pose list without an image) exits 2.
  set(cli_dir ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  add_test(NAME cli_calibrate_camera COMMAND sh ${cli_dir}/calibrate_camera.sh $<TARGET_FILE:wsm>)
  set_tests_properties(cli_calibrate_camera PROPERTIES
    PASS_REGULAR_EXPRESSION "\"rms_px\": 0\\.[0-2][0-9]*,.*kind: +camera intrinsics.*fx 53[0-9]\\.[0-9]+ +fy 52[0-9]\\..*plumb_bob.*not found in: view_000\\.png.*exit status 2")
  add_test(NAME cli_calibrate_stereo COMMAND sh ${cli_dir}/calibrate_stereo.sh $<TARGET_FILE:wsm>)
  set_tests_properties(cli_calibrate_stereo PROPERTIES
    PASS_REGULAR_EXPRESSION "kind: +stereo rig.*baseline: 0\\.1[12][0-9]* m.*\"baseline_m\": 0\\.1[12][0-9]*,.*\"valid_fraction\": 0\\.[2-9]")
  add_test(NAME cli_calibrate_hand_eye COMMAND sh ${cli_dir}/calibrate_hand_eye.sh $<TARGET_FILE:wsm>)
  set_tests_properties(cli_calibrate_hand_eye PROPERTIES
    PASS_REGULAR_EXPRESSION "reprojection 0\\.[0-9]+ px \\(park\\).*frames: +gripper -> camera.*has no pose for image view_003\\.png.*exit status 2")
  # wsm grasps on YCB meshes (skipped without the shared data): the cracker box is a box and
  # grasped across its 6.6 cm side only (12 candidates, all in force closure); the soup can is a
  # cylinder; the mustard bottle decomposes into a box body and a sphere cap, and the
  # three-finger hand finds force-closure grasps on it. A missing file exits 2.
  set(ycb "${WSM_TEST_DATA_DIR}/ycb_meshes_untextured")
  add_test(NAME cli_grasps_ycb
    COMMAND sh -c "test -f \"$1/003_cracker_box_textured.obj\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" grasps \"$1/003_cracker_box_textured.obj\" --json && \"$0\" grasps \"$1/005_tomato_soup_can_textured.obj\" --top 1 && \"$0\" grasps \"$1/006_mustard_bottle_textured.obj\" --hand three-finger --top 1"
            $<TARGET_FILE:wsm> ${ycb})
  set_tests_properties(cli_grasps_ycb PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"candidates\": 12,.*\"force_closure_candidates\": 12,.*\"force_closure\": true,.*\"primitives\": \\[[^{]*{[^}]*\"type\": \"box\".*primitive: +cylinder size 0\\.06[0-9]+ x 0\\.06[0-9]+ x 0\\.09[0-9]+ m.*in force closure.*primitive: +box.*primitive: +sphere.*candidates \\(simulated\\), [1-9][0-9]* in force closure")
  # The Panda's own gripper from its URDF grasps the soup can (66 mm between its 70 mm collision pads).
  add_test(NAME cli_grasps_urdf_hand
    COMMAND sh -c "test -f \"$1/ycb_meshes_untextured/005_tomato_soup_can_textured.obj\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" grasps \"$1/ycb_meshes_untextured/005_tomato_soup_can_textured.obj\" --hand-urdf \"$1/robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf\" --json --top 1"
            $<TARGET_FILE:wsm> ${WSM_TEST_DATA_DIR})
  set_tests_properties(cli_grasps_urdf_hand PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"force_closure_candidates\": [1-9][0-9]*,.*\"force_closure\": true,.*\"opening_m\": 0\\.06[5-7].*\"type\": \"urdf\"")
  add_test(NAME cli_grasps_missing_file
    COMMAND sh -c "\"$0\" grasps no_such_object.obj; echo \"exit status $?\"" $<TARGET_FILE:wsm>)
  set_tests_properties(cli_grasps_missing_file PROPERTIES PASS_REGULAR_EXPRESSION "no_such_object\\.obj.*exit status 2")
  add_test(NAME cli_grasps_clusters COMMAND sh ${cli_dir}/grasps_clusters.sh $<TARGET_FILE:wsm> ${WSM_TEST_DATA_DIR})
  set_tests_properties(cli_grasps_clusters PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"clusters\": \\[.*\"subject\": \"cluster 0\".*\"surface\": {.*\"subject\": \"cluster 1\".*the table has 2 clusters.*exit status 2")
  add_test(NAME cli_calibrate_depth_color COMMAND sh ${cli_dir}/calibrate_depth_color.sh $<TARGET_FILE:wsm>)
  set_tests_properties(cli_calibrate_depth_color PROPERTIES
    PASS_REGULAR_EXPRESSION "residual: +rms 0\\.[0-9]+ px in the colour image.*frames: +color_camera -> depth_camera.*registered: 640x480, 9[0-9]\\.[0-9] % of the colour pixels have depth.*X\\.yaml.*exit status 2")
endif()
wsm_add_test(test_segment SOURCES segment/test_euclidean_clusters.cpp segment/test_table_scene.cpp
             segment/test_view_search_space.cpp
             LIBS wsm::segment wsm::io wsm::sim)
wsm_add_test(test_sensing SOURCES sensing/test_stereo.cpp LIBS wsm::sensing wsm::io wsm::sim)
wsm_add_test(test_grasp SOURCES grasp/test_primitives.cpp grasp/test_wrench_space.cpp grasp/test_parallel_jaw.cpp
             grasp/test_surface_samples.cpp grasp/test_primitive_mesh.cpp
             LIBS wsm::grasp)
# Hands and grasps simulated against meshes (analytic boxes, cans, balls; YCB meshes when
# ../shared/data is there).
wsm_add_test(test_grasp_mesh SOURCES grasp/test_approaches.cpp grasp/test_hand.cpp grasp/test_mesh_grasp.cpp
             LIBS wsm::grasp wsm::io)
# Decomposition of the simulator's objects and bounding volumes of one-sided views (issue 13).
wsm_add_test(test_grasp_volumes SOURCES grasp/test_decomposition.cpp grasp/test_cluster_volume.cpp
             LIBS wsm::grasp wsm::sim wsm::core)
wsm_add_test(test_sensing_depth SOURCES sensing/test_depth_filter.cpp sensing/test_plane_depth_correction.cpp LIBS wsm::sensing wsm::io wsm::sim)
wsm_add_test(test_calibration SOURCES sensing/test_calibration.cpp sensing/test_calibration_sim.cpp
             LIBS wsm::sensing wsm::io wsm::sim opencv_core opencv_calib3d)

# Recognition: the simulator catalog's database is rendered once by a fixture and loaded by
# every test process (WSM_TEST_CATALOG_DB), instead of once per test.
add_executable(build_catalog_db recognize/build_catalog_db.cpp)
target_link_libraries(build_catalog_db PRIVATE wsm::recognize wsm::sim)
wsm_set_warnings(build_catalog_db)
wsm_set_sanitizers(build_catalog_db)
set(WSM_TEST_CATALOG_DB "${CMAKE_CURRENT_BINARY_DIR}/catalog-db")
add_test(NAME recognize_catalog_db COMMAND build_catalog_db ${WSM_TEST_CATALOG_DB})
set_tests_properties(recognize_catalog_db PROPERTIES FIXTURES_SETUP catalog_db TIMEOUT 600)
wsm_add_test(test_recognize
  SOURCES recognize/test_object_database.cpp recognize/test_planned_grasps.cpp recognize/test_recognizer.cpp recognize/test_edge_templates.cpp
          recognize/test_cad_matcher.cpp
          recognize/test_recognition_real.cpp
  LIBS wsm::recognize wsm::segment wsm::sensing wsm::sim wsm::io
  PROPERTIES FIXTURES_REQUIRED catalog_db ENVIRONMENT "WSM_TEST_CATALOG_DB=${WSM_TEST_CATALOG_DB}")

if(WSM_BUILD_CLI)
  # wsm grasps on a database entry's stored (planned) grasps, and bad object names.
  add_test(NAME cli_grasps_db COMMAND sh ${cli_dir}/grasps_db.sh $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_grasps_db PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "\"grasp_source\": \"database\".*\"force_closure\": true,.*\"preshape\": \"pinch-box-face\".*no_such_box: not in the database .*cereal_box_0.*exit status 2.*give INPUT.*exit status 2")
  # wsm db build / info: the catalog with few views (fast), listed back with its view count.
  add_test(NAME cli_db_build_and_info
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" db build --sim-catalog --views 6 --out \"$d/db\" -q && \"$0\" db info \"$d/db\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_db_build_and_info PROPERTIES
    PASS_REGULAR_EXPRESSION "6 objects.*cereal_box_0 +[0-9]+ +6 +0\\.2[0-9]+.*mug_5")
  # wsm recognize on simulated RGB-D and stereo views with the fixture's database: detections in
  # the issue's JSON form, with their errors against the scene's ground truth.
  add_test(NAME cli_recognize_sim_rgbd
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --objects 3 --clutter 2 -q && \"$0\" recognize \"$d\" --db \"$1\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_recognize_sim_rgbd PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "\"detections\": \\[.*\"T\": \\[.*\"matches\": [0-9]+.*\"model\": .*\"rmse_m\".*\"score\".*\"truth_error\".*\"timing_ms\": {.*\"keypoints\".*\"match\".*\"pose\".*\"verify\"")
  add_test(NAME cli_recognize_sim_stereo
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --objects 3 --clutter 2 --sensor stereo -q && \"$0\" recognize \"$d\" --db \"$1\" --world; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_recognize_sim_stereo PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "world frame.*detections: [1-9].*truth: [0-9.]+ mm")
  # A real rectified stereo pair (KITTI street, no known object): stereo-sis keypoints, no detection.
  set(kitti "${WSM_TEST_DATA_DIR}/kitti_stereo_pair")
  add_test(NAME cli_recognize_real_stereo_pair
    COMMAND sh -c "test -d \"$2\" || { echo \"shared data absent: $2\"; exit 77; }; d=$(mktemp -d) && printf '718.856 0 607.1928\\n0 718.856 185.2157\\n0 0 1\\n' > \"$d/K.txt\" && \"$0\" recognize \"$2/left.png\" --right \"$2/right.png\" --intrinsics \"$d/K.txt\" --baseline 0.573 --max-depth 40 --db \"$1\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB} ${kitti})
  set_tests_properties(cli_recognize_real_stereo_pair PROPERTIES FIXTURES_REQUIRED catalog_db SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "keypoints: +[1-9][0-9][0-9]+.*detections: 0 ")
  add_test(NAME cli_recognize_needs_a_database COMMAND wsm recognize . --db does-not-exist)
  set_tests_properties(cli_recognize_needs_a_database PROPERTIES
    PASS_REGULAR_EXPRESSION "is not an object database .*wsm db build")
  # The textureless catalog: the same six names; --textureless alone is refused.
  add_test(NAME cli_db_build_textureless
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" db build --sim-catalog --textureless --views 6 --out \"$d/db\" -q && \"$0\" db info \"$d/db\" && echo textureless-ok; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_db_build_textureless PROPERTIES
    PASS_REGULAR_EXPRESSION "6 objects.*cereal_box_0 +[0-9]+ +6 .*mug_5.*textureless-ok")
  # wsm recognize --method cad on a simulated textureless table: the target (0.8 m ahead) found
  # by its CAD edges within 3 cm of the truth.
  add_test(NAME cli_recognize_cad
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" db build --sim-catalog --textureless --views 6 --out \"$d/db\" -q && \"$0\" sim --textureless --seed 3 --views 1 --out \"$d/s\" -q && \"$0\" recognize \"$d/s\" --db \"$d/db\" --method cad --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_recognize_cad PROPERTIES
    PASS_REGULAR_EXPRESSION "\"cad\": {.*\"search\": \"clusters\".*\"detections\": \\[.*\"method\": \"cad\".*\"translation_m\": 0\\.0[0-2][0-9]*")
  add_test(NAME cli_recognize_cad_needs_intrinsics
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; d=$(mktemp -d) && \"$0\" db build --sim-catalog --textureless --views 2 --out \"$d/db\" -q && \"$0\" recognize \"$1\" --db \"$d/db\" --method cad; rc=$?; rm -rf \"$d\"; test $rc -eq 2"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_recognize_cad_needs_intrinsics PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "CAD matching needs the camera's intrinsics")
  add_test(NAME cli_db_build_textureless_needs_catalog COMMAND wsm db build --textureless --out x)
  set_tests_properties(cli_db_build_textureless_needs_catalog PROPERTIES PASS_REGULAR_EXPRESSION "--textureless requires --sim-catalog")
  add_test(NAME cli_db_build_needs_models COMMAND wsm db build --out x)
  set_tests_properties(cli_db_build_needs_models PROPERTIES PASS_REGULAR_EXPRESSION "name mesh files to add, or --sim-catalog")
endif()

# Obstacle octree: queries against brute force, the subdivision against analytic and simulated
# ground truth, and the .bt file read back by OctoMap itself when it is installed.
find_package(octomap QUIET)
wsm_add_test(test_octree
  SOURCES octree/test_octree_queries.cpp octree/test_octree_build.cpp octree/test_octomap_file.cpp
          octree/test_octree_real.cpp
  LIBS wsm::octree wsm::segment wsm::sim wsm::io)
if(octomap_FOUND)
  target_include_directories(test_octree SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(test_octree PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(test_octree PRIVATE WSM_HAVE_OCTOMAP)
endif()

# Self filter (masking, seed 002 §V-B): the rules on analytic cases, bad inputs, and known
# objects / robot links / detections in free space against the simulator's ground truth; the
# workspace model's files (a sim folder's ground truth, save / load round trip, bad files).
# The modelling pipeline (scene::ModelBuilder) on sim scenes against their ground truth
# (PipelineSim.*, slow under the sanitizers) and its bad inputs (PipelineInputs.*); it loads the
# catalog database the recognition fixture writes.
wsm_add_test(test_scene
  SOURCES scene/test_self_filter.cpp scene/test_self_filter_sim.cpp scene/test_object_fusion.cpp
          scene/test_workspace_file.cpp scene/test_pipeline.cpp scene/test_cluster_objects.cpp
  LIBS wsm::scene wsm::sim wsm::sensing nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED catalog_db ENVIRONMENT "WSM_TEST_CATALOG_DB=${WSM_TEST_CATALOG_DB}")

# Accessibility by visibility tests (seed 000 §4): walls, thin poles, neighbours, unknown
# space and the ranking of eq. (1) on scenes with known answers; planned grasps (seed 002 §IV-C)
# filtered by neighbours at run time, and a bounding volume's on-the-fly grasps.
wsm_add_test(test_access
  SOURCES access/test_accessibility.cpp access/test_gripper.cpp access/test_access_sim.cpp
          access/test_planned_grasps.cpp
  LIBS wsm::access wsm::sim)

# Robot model (issue 9): the built-in arm, the Panda and the iiwa 14 against their URDFs (FK at
# known configurations, limits, TCP), IK round trips and success rates, FCL geometry and
# self-collision on folded configurations, and bad files and parameters.
wsm_add_test(test_robot
  SOURCES robot/test_robot_model.cpp robot/test_kinematics.cpp robot/test_collision.cpp robot/test_grasp_hand.cpp
  LIBS wsm::robot)
# The planner (issue 9): collision world, arm checks, joint-space planning, the pick plan on sim
# scenes checked against their ground truth.
wsm_add_test(test_plan
  SOURCES plan/test_pick_plan.cpp plan/test_collision_world.cpp plan/test_arm_checker.cpp plan/test_motion_check.cpp plan/test_joint_planner.cpp plan/test_plan_bad_inputs.cpp
  LIBS wsm::plan wsm::sim)

# The cycle's configuration file (every stage's parameters): defaults, overrides, bad files; and
# `wsm config`: the printed defaults pass --check, a bad file exits 2 naming the key.
# The cycle's stage table, outputs and evaluation on hand-made models and records, and the
# whole cycle on a sim scene (CycleSim.*, slow under the sanitizers; the catalog database of the
# recognition fixture).
wsm_add_test(test_cycle SOURCES cycle/test_config.cpp cycle/test_cycle_outputs.cpp
  LIBS wsm::cycle wsm::sim wsm::sensing nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED catalog_db ENVIRONMENT "WSM_TEST_CATALOG_DB=${WSM_TEST_CATALOG_DB}")
if(WSM_BUILD_CLI)
  add_test(NAME cli_config_defaults_check
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" config --print-defaults > \"$d/cycle.json\" && \"$0\" config --check \"$d/cycle.json\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_config_defaults_check PROPERTIES PASS_REGULAR_EXPRESSION "cycle\\.json: ok")
  add_test(NAME cli_config_bad_file
    COMMAND sh -c "d=$(mktemp -d) && echo '{\"model\": {\"octree\": {\"finest_leaf_mm\": 1}}}' > \"$d/bad.json\" && \"$0\" config --check \"$d/bad.json\"; echo \"exit status $?\"; rm -rf \"$d\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_config_bad_file PROPERTIES
    PASS_REGULAR_EXPRESSION "bad\\.json: unknown key model\\.octree\\.finest_leaf_mm \\(known keys here: finest_leaf_m,.*exit status 2")
endif()

if(WSM_BUILD_CLI)
  # wsm octree: a simulated scene fused from two views with the known objects masked by truth,
  # written as .bt; real PCL mug scene; bad target and radius.
  add_test(NAME cli_octree_sim_masked
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 2 -q && \"$0\" octree \"$d/s\" --mask-truth --out \"$d/t.bt\" --json && test -s \"$d/t.bt\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_octree_sim_masked PROPERTIES
    PASS_REGULAR_EXPRESSION "\"cells\": {[^}]*\"empty\": [1-9][0-9]*,[^}]*\"occupied\": [1-9][0-9]*,[^}]*\"unknown\": [1-9][0-9]*.*\"leaf_size_m\": {[^}]*\"max\": 0\\.[0-9]+,[^}]*\"min\": 0\\.01.*\"memory_bytes\": [0-9]+.*\"masked_objects\": [1-9][0-9]*.*\"source\": \"the ground truth's target.*\"timing_ms\": {.*\"octree_build\"")
  add_test(NAME cli_octree_negative_radius
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 1 -q && \"$0\" octree \"$d/s\" --radius -0.1; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_octree_negative_radius PROPERTIES PASS_REGULAR_EXPRESSION "radius must be > 0 \\(or 0 to estimate it\\)")
  add_test(NAME cli_octree_target_outside
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 1 -q && \"$0\" octree \"$d/s\" --target 20 0 1; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_octree_target_outside PROPERTIES PASS_REGULAR_EXPRESSION "lies outside the measured points")
  set(mug "${WSM_TEST_DATA_DIR}/pcl_table_scenes/table_scene_mug_stereo_textured.pcd")
  add_test(NAME cli_octree_mug_scene
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" octree \"$1\" --radius 0.3"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_octree_mug_scene PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "cells: +[1-9][0-9]* occupied, [1-9][0-9]* empty, [1-9][0-9]* unknown; leaves 0\\.010")
endif()
if(WSM_BUILD_CLI)
  # wsm octree --db: the known objects recognized in each view and masked (the catalog fixture).
  add_test(NAME cli_octree_sim_db_masked
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 1 --objects 2 --clutter 2 -q && \"$0\" octree \"$d/s\" --db \"$1\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_octree_sim_db_masked PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "\"detections\": [1-9].*\"masked_objects\": [1-9][0-9]*")

  # wsm register and wsm model (issue 7). In their JSON a pose is 16 numbers, row-major; an error
  # below 2 cm (1 cm) is matched as text (nlohmann/json writes numbers below 1e-4 with an exponent).
  set(json_number "[ \n]*-?[0-9][-+.e0-9]*")
  string(REPEAT "${json_number}," 15 json_pose)
  set(json_pose "\\[${json_pose}${json_number}[ \n]*\\]")
  set(below_2cm "(0\\.0([01][0-9]*)?|[0-9.]+e-(0[5-9]|[1-9][0-9]))[,\n]")
  set(below_1cm "(0\\.0(0[0-9]*)?|[0-9.]+e-(0[5-9]|[1-9][0-9]))[,\n]")
  # A laser scan with no image: a 3-point PLY cloud written by the test.
  set(write_scan "printf 'ply\\nformat ascii 1.0\\nelement vertex 3\\nproperty float x\\nproperty float y\\nproperty float z\\nend_header\\n0 0 1\\n1 0 1\\n0 1 1\\n' > \"$d/scan.ply\"")
  # 7-Scenes frames 0 and 10 by features + ICP, against the dataset's poses.
  set(kitchen "${WSM_TEST_DATA_DIR}/sevenscenes_redkitchen")
  add_test(NAME cli_register_sevenscenes
    COMMAND sh -c "test -f \"$1/frame-000010.pose.txt\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" register \"$1\" \"$1\" --frame-a 0 --frame-b 10 --json"
            $<TARGET_FILE:wsm> ${kitchen})
  set_tests_properties(cli_register_sevenscenes PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"T_a_b\": ${json_pose},.*\"ground_truth\": {[^}]*\"translation_error_m\": ${below_2cm}.*\"method\": \"features\\+icp\",.*\"status\": \"ok\"")
  # The bunny's scans by ICP from identity: no poses in the files, so no ground truth.
  set(bunny "${WSM_TEST_DATA_DIR}/stanford_bunny/data")
  add_test(NAME cli_register_bunny_icp
    COMMAND sh -c "test -f \"$1/bun045.ply\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" register \"$1/bun000.ply\" \"$1/bun045.ply\" --method icp --json"
            $<TARGET_FILE:wsm> ${bunny})
  set_tests_properties(cli_register_bunny_icp PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"T_a_b\": ${json_pose},.*\"ground_truth\": null,.*\"inliers\": [1-9][0-9]*,.*\"method\": \"icp\",.*\"status\": \"(ok|not_converged)\"")
  add_test(NAME cli_register_features_without_image_fails
    COMMAND sh -c "d=$(mktemp -d) && ${write_scan} && \"$0\" register \"$d/scan.ply\" \"$d/scan.ply\" --method features; echo \"exit status $?\"; rm -rf \"$d\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_register_features_without_image_fails PROPERTIES
    PASS_REGULAR_EXPRESSION "scan\\.ply has no image registered with its points, so it has no SIFT features: use --method icp.*exit status 2")
  add_test(NAME cli_register_missing_file_fails
    COMMAND sh -c "\"$0\" register does-not-exist.pcd does-not-exist-either.pcd --method icp; echo \"exit status $?\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_register_missing_file_fails PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: does-not-exist\\.pcd: cannot open.*exit status 2")
  add_test(NAME cli_model_not_a_dataset_fails
    COMMAND sh -c "d=$(mktemp -d) && ${write_scan} && \"$0\" model \"$d/scan.ply\" --out \"$d/out\"; echo \"exit status $?\"; test -e \"$d/out\" && echo 'partial output left'; rm -rf \"$d\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_model_not_a_dataset_fails PROPERTIES
    PASS_REGULAR_EXPRESSION "scan\\.ply is not an organized camera-frame cloud.*exit status 2"
    FAIL_REGULAR_EXPRESSION "partial output left")
  # A simulated scene, no database: every view registered, near the scene's camera poses (the
  # median includes the first view, whose error is 0 by definition, so the worst is checked too).
  add_test(NAME cli_model_sim
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 3 --objects 1 --clutter 1 --seed 5 -q && \"$0\" model \"$d\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_model_sim PROPERTIES
    PASS_REGULAR_EXPRESSION "\"registration\": {[^}]*\"max_m\": ${below_2cm}[^}]*\"median_m\": ${below_1cm}[^}]*\"views\": 3"
    FAIL_REGULAR_EXPRESSION "\"registered\": false")
  # An eye-in-hand camera: the views start at arm pose x hand-eye (an identity calibration on the
  # simulator's camera poses), so the model stays near the true poses; a short pose list is refused.
  add_test(NAME cli_model_arm_poses COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/model_arm_poses.sh $<TARGET_FILE:wsm>)
  set_tests_properties(cli_model_arm_poses PROPERTIES
    PASS_REGULAR_EXPRESSION "\"registration\": {[^}]*\"max_m\": ${below_2cm}[^}]*\"views\": 2.*1 gripper poses for 2 views.*exit status 2")
  # Repeated texture: the table's print is tiled 4 x 4 (a ~0.3 m period) and these views are 60
  # degrees apart; the transform one tile off has more keypoint matches than the true one, and
  # the points must choose (it was registered 0.36 m off before sequential RANSAC kept all
  # hypotheses of at least min_inliers).
  add_test(NAME cli_model_sim_repeated_print
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 3 --objects 1 --clutter 1 --seed 6 -q && \"$0\" model \"$d\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_model_sim_repeated_print PROPERTIES
    PASS_REGULAR_EXPRESSION "\"registration\": {[^}]*\"max_m\": ${below_2cm}[^}]*\"median_m\": ${below_1cm}[^}]*\"views\": 3"
    FAIL_REGULAR_EXPRESSION "\"registered\": false")
  # 7-Scenes frames 0, 10, 20, 30 into one model: all four registered, within 2 cm of the poses.
  add_test(NAME cli_model_sevenscenes
    COMMAND sh -c "test -f \"$1/frame-000030.pose.txt\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" model \"$1\" --frames 0:40:10 --no-plan --json"
            $<TARGET_FILE:wsm> ${kitchen})
  set_tests_properties(cli_model_sevenscenes PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"registration\": {[^}]*\"max_m\": ${below_2cm}[^}]*\"views\": 4.*\"name\": \"frame-000030\""
    FAIL_REGULAR_EXPRESSION "\"registered\": false")

  # wsm access (issue 8): a sim scene's ground truth (seed 4: its can is reachable along four of
  # its five directions, and some grasps are found), bad target ids and folders.
  add_test(NAME cli_access_sim
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" access \"$d\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_access_sim PROPERTIES
    PASS_REGULAR_EXPRESSION "\"directions\": \\[.*\"accessible\": true,.*\"grasps\": \\[.*\"T_access\": \\[.*\"T_grasp\": \\[.*\"T_removal\": \\[.*\"score\": 0\\.[0-9]+.*\"locality_radius_m\": 0\\.[0-9]+.*\"status\": \"ok\".*\"timing_ms\": {")
  # With the catalog database the target's planned grasps (seed 002 §IV-C) are tested along their
  # own lines: the can's come from the database, some are accepted, each keeps its epsilon.
  add_test(NAME cli_access_planned
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" access \"$d\" --db \"$1\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_access_planned PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "\"grasp_source\": \"planned\",.*\"grasps\": \\[.*\"epsilon\": 0\\.[0-9]+,.*\"force_closure\": true,.*\"planned_index\": [0-9]+,.*\"preshape\": \"pinch-[a-z-]+\".*\"planned_grasps\": {.*\"accepted\": [1-9]")
  add_test(NAME cli_access_bad_target
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" access \"$d\" --target 99; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_access_bad_target PROPERTIES
    PASS_REGULAR_EXPRESSION "--target 99: no object with that id in .* \\(ids: 0, 1, 2, 3, 4, 5\\)")
  add_test(NAME cli_access_not_a_model
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" access \"$d\"; rc=$?; rm -rf \"$d\"; exit $rc" $<TARGET_FILE:wsm>)
  set_tests_properties(cli_access_not_a_model PROPERTIES
    PASS_REGULAR_EXPRESSION "holds neither workspace.json \\(a saved workspace model\\) nor scene.json")
  # wsm plan (issue 9): the pick plan on a sim scene's ground truth with the built-in arm (access,
  # straight grasp and removal, back to the start), the baseline, the Panda, and bad inputs.
  add_test(NAME cli_plan_sim
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" plan \"$d\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_plan_sim PROPERTIES
    PASS_REGULAR_EXPRESSION "\"planner_calls\": [0-9]+,.*\"segments\": \\[.*\"kind\": \"free\",.*\"name\": \"start-access\".*\"kind\": \"linear\",.*\"name\": \"access-grasp\".*\"name\": \"grasp-removal\".*\"name\": \"removal-goal\".*\"status\": \"ok\",.*\"success\": true")
  add_test(NAME cli_plan_no_access
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" plan \"$d\" --no-access --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_plan_no_access PROPERTIES
    PASS_REGULAR_EXPRESSION "\"mode\": \"no-access\".*\"name\": \"start-grasp\".*\"name\": \"grasp-lift\".*\"success\": true")
  set(panda "${WSM_TEST_DATA_DIR}/robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf")
  add_test(NAME cli_plan_panda
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" plan \"$d\" --robot \"$1\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${panda})
  set_tests_properties(cli_plan_panda PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"name\": \"panda\".*\"name\": \"access-grasp\".*\"success\": true")
  add_test(NAME cli_plan_unreachable
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" plan \"$d\" --base 3,3,0.74,0; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_plan_unreachable PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: no plan: unreachable: .* out of the arm's reach")
  add_test(NAME cli_plan_goal_out_of_limits
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d\" --views 1 --seed 4 -q && \"$0\" plan \"$d\" --goal 0,0,0,0,0,0,9; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_plan_goal_out_of_limits PROPERTIES
    PASS_REGULAR_EXPRESSION "--goal violates the joint limits: wsm_joint_7=9")
  # wsm model --out writes the workspace model that wsm access reads (the recognized box with
  # its database directions).
  add_test(NAME cli_model_sim_out_access
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 2 --objects 1 --clutter 1 --seed 5 -q && \"$0\" model \"$d/s\" --db \"$1\" --guess --out \"$d/w\" -q && test -s \"$d/w/workspace.json\" && \"$0\" access \"$d/w\" --target 0 --allow-unknown --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_model_sim_out_access PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "\"accessible\": true,.*\"grasps\": \\[.*\"T_grasp\".*\"name\": \"cereal_box_3\"")
  # wsm demo (issue 10): the whole cycle on the default cluttered table with three views: the
  # target recognized, a plan found, every output written; bad options exit 2.
  add_test(NAME cli_demo
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" demo --out \"$d/demo\" --views 3 --db \"$1\" && for f in workspace.json scene.glb obstacles.bt plan.json timings.csv summary.json; do test -s \"$d/demo/$f\" || { echo \"missing $f\"; exit 1; }; done; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_demo PROPERTIES FIXTURES_REQUIRED catalog_db TIMEOUT 600
    PASS_REGULAR_EXPRESSION "target pose: [0-9.]+ mm.*plan: found"
    FAIL_REGULAR_EXPRESSION "missing ")
  add_test(NAME cli_demo_bad_sensor COMMAND sh -c "\"$0\" demo --sensor sonar; echo \"exit status $?\"" $<TARGET_FILE:wsm>)
  set_tests_properties(cli_demo_bad_sensor PROPERTIES PASS_REGULAR_EXPRESSION "sonar.*exit status 2")
  # wsm model on the PCL mug scan: the table among its planes, the mug an obstacle in the octree.
  add_test(NAME cli_model_mug
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; d=$(mktemp -d) && \"$0\" model \"$1\" --out \"$d/mug\" --json && test -s \"$d/mug/scene.glb\"; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm> ${mug})
  set_tests_properties(cli_model_mug PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"octree\": {[^}]*\"locality\": {[^}]*}[^\"]*\"occupied\": [1-9][0-9]*,.*\"name\": \"table\"")
  # Bad input: a target the database does not hold, a missing input; one error line, exit 2,
  # no output folder.
  add_test(NAME cli_model_bad_target
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" sim --out \"$d/s\" --views 1 --objects 1 --clutter 0 -q && \"$0\" model \"$d/s\" --db \"$1\" --target no_such_object --out \"$d/out\"; echo \"exit status $?\"; test -e \"$d/out\" && echo 'partial output left'; rm -rf \"$d\""
            $<TARGET_FILE:wsm> ${WSM_TEST_CATALOG_DB})
  set_tests_properties(cli_model_bad_target PROPERTIES FIXTURES_REQUIRED catalog_db
    PASS_REGULAR_EXPRESSION "the target no_such_object is not in the object database.*exit status 2"
    FAIL_REGULAR_EXPRESSION "partial output left")
  add_test(NAME cli_model_missing_input
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" model \"$d/nothing\" --out \"$d/out\"; echo \"exit status $?\"; test -e \"$d/out\" && echo 'partial output left'; rm -rf \"$d\""
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_model_missing_input PROPERTIES
    PASS_REGULAR_EXPRESSION "nothing: does not exist.*exit status 2" FAIL_REGULAR_EXPRESSION "partial output left")
  # wsm robot: the built-in arm and the Panda described, forward kinematics (the built-in arm
  # stands straight up at q = 0: TCP at z = 1.496 m), an IK round trip from a bent
  # configuration's pose, the exported URDF read back, and bad inputs.
  add_test(NAME cli_robot_builtin COMMAND wsm robot --json)
  set_tests_properties(cli_robot_builtin PROPERTIES
    PASS_REGULAR_EXPRESSION "\"dof\": 7,.*\"max_opening_m\": 0\\.085.*\"present\": true.*\"name\": \"wsm_arm\",.*\"self_collision_pairs\": [1-9][0-9]*,.*\"tip_link\": \"wsm_hand\"")
  add_test(NAME cli_robot_fk_zero COMMAND wsm robot --fk 0,0,0,0,0,0,0 --json)
  set_tests_properties(cli_robot_fk_zero PROPERTIES
    PASS_REGULAR_EXPRESSION "\"fk\": {.*\"position\": \\[[^a-z]*1\\.49[0-9]*[^a-z]*\\],.*\"collides\": false.*\"within_limits\": true")
  add_test(NAME cli_robot_ik_round_trip
    COMMAND sh -c "p=$(\"$0\" robot --fk 0.3,0.5,-0.2,-1.0,0.4,0.8,0.1 | sed -n 's/^as --ik: *//p') && test -n \"$p\" && \"$0\" robot --ik=\"$p\" --json"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_robot_ik_round_trip PROPERTIES PASS_REGULAR_EXPRESSION "\"ik\": {.*\"status\": \"ok\"")
  add_test(NAME cli_robot_ik_unreachable
    COMMAND sh -c "\"$0\" robot --ik 2,0,0,0,0,0 --json 2>/dev/null; echo \"rc=$?\"" $<TARGET_FILE:wsm>)
  set_tests_properties(cli_robot_ik_unreachable PROPERTIES PASS_REGULAR_EXPRESSION "\"status\": \"unreachable\".*rc=1")
  add_test(NAME cli_robot_ik_unreachable_message COMMAND wsm robot --ik 2,0,0,0,0,0)
  set_tests_properties(cli_robot_ik_unreachable_message PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: --ik: no solution: unreachable: no start converged to the pose")
  set(robot_panda "${WSM_TEST_DATA_DIR}/robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf")
  add_test(NAME cli_robot_panda
    COMMAND sh -c "test -f \"$1\" || { echo \"shared data absent: $1\"; exit 77; }; \"$0\" robot \"$1\" --json"
            $<TARGET_FILE:wsm> ${robot_panda})
  set_tests_properties(cli_robot_panda PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "\"dof\": 7,.*\"present\": true.*\"name\": \"panda\",.*\"tip_link\": \"panda_hand\"")
  add_test(NAME cli_robot_urdf_out
    COMMAND sh -c "d=$(mktemp -d) && \"$0\" robot --urdf-out \"$d/arm.urdf\" -q && \"$0\" robot \"$d/arm.urdf\" --json; rc=$?; rm -rf \"$d\"; exit $rc"
            $<TARGET_FILE:wsm>)
  set_tests_properties(cli_robot_urdf_out PROPERTIES PASS_REGULAR_EXPRESSION "\"dof\": 7,.*\"name\": \"wsm_arm\",.*\"source\": \"[^\"]*arm\\.urdf\"")
  add_test(NAME cli_robot_urdf_out_needs_builtin COMMAND wsm robot some.urdf --urdf-out x.urdf)
  set_tests_properties(cli_robot_urdf_out_needs_builtin PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: --urdf-out exports the built-in arm only")
  add_test(NAME cli_robot_fk_wrong_size COMMAND wsm robot --fk 1,2)
  set_tests_properties(cli_robot_fk_wrong_size PROPERTIES
    PASS_REGULAR_EXPRESSION "wsm: error: --fk needs 7 joint values for wsm_arm \\(got 2\\)")
  add_test(NAME cli_robot_fk_nan COMMAND wsm robot --fk nan,0,0,0,0,0,0)
  set_tests_properties(cli_robot_fk_nan PROPERTIES PASS_REGULAR_EXPRESSION "wsm: error: --fk values must be finite numbers")
  add_test(NAME cli_robot_missing_urdf COMMAND wsm robot does-not-exist.urdf)
  set_tests_properties(cli_robot_missing_urdf PROPERTIES PASS_REGULAR_EXPRESSION "wsm: error: does-not-exist\\.urdf: cannot open")
endif()

# Registration (issue 7): ICP against analytic motions; feature + plane registration and the
# growing-model registrar against the simulator's camera poses (RGB-D and stereo); bad inputs.
wsm_add_test(test_registration SOURCES registration/test_icp.cpp registration/test_register_views.cpp
  LIBS wsm::registration wsm::recognize wsm::segment wsm::sensing wsm::sim)

# Registration on real data (7-Scenes, Stanford bunny; skipped without ../shared/data) against
# ground truth, and bad inputs through the public API.
wsm_add_test(test_registration_real SOURCES registration/test_registration_real.cpp
             LIBS wsm::registration wsm::features wsm::planes wsm::io)
