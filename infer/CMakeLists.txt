# infer: robots, retargeting IK and the real-time runtime. Uses nn, data and train.
#   infer/robot       RobotModel (immutable) + RobotData (per-thread), URDF loading, robot files
#   infer/kinematics  forward kinematics, Jacobians, centre of mass
#   infer/ik          whole-body IK (per frame) and the offline sequence solve
#   infer/retarget    maps, scaling, auto-map, metrics, trajectory files
#   infer/render      MP4/PNG pictures of clips and trajectories (OpenCV imgcodecs, videoio)
file(GLOB_RECURSE INFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickbot_infer STATIC ${INFER_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_include_directories(stickbot_infer PUBLIC ${PROJECT_SOURCE_DIR})
# TinyXML (public: the tests read URDF XML with it too; a dependency of liburdfdom-dev, the XML library urdfdom parses with) only gives the
# URDF document order of joints, which urdfdom's name-sorted maps lose.
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
target_include_directories(stickbot_infer PRIVATE ${TINYXML_INCLUDE_DIR})
target_link_libraries(stickbot_infer PUBLIC stickbot_nn stickbot_data stickbot_train urdfdom::urdfdom_model
                      suitesparse_cholmod opencv_core opencv_video opencv_imgcodecs opencv_videoio hdf5_cpp_iface ${TINYXML_LIBRARY})
# Robot files and maps authored in models/ are found from the source tree (STICKBOT_MODELS
# overrides at run time).
target_compile_definitions(stickbot_infer PRIVATE STICKBOT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
