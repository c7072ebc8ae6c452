# data: motion-capture readers, skeletons, keypoints, labels, datasets. Depends on nothing of ours.
file(GLOB_RECURSE DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickbot_data STATIC ${DATA_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_include_directories(stickbot_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickbot_data PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                      hdf5_cpp_iface opencv_core opencv_calib3d opencv_imgproc)
# Named keypoint sets and maps (models/) are found from the binary's location, else here.
target_compile_definitions(stickbot_data PRIVATE STICKBOT_SOURCE_MODELS="${PROJECT_SOURCE_DIR}/models")
