# infer: robots, retargeting IK and the real-time runtime. Uses nn, data and train.
file(GLOB_RECURSE INFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickbot_infer STATIC ${INFER_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_include_directories(stickbot_infer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickbot_infer PUBLIC stickbot_nn stickbot_data stickbot_train urdfdom::urdfdom_model
                      suitesparse_cholmod opencv_core opencv_video)
