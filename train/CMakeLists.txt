# train: training runs and evaluation. Uses nn and data.
file(GLOB_RECURSE TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickbot_train STATIC ${TRAIN_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_include_directories(stickbot_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickbot_train PUBLIC stickbot_nn stickbot_data)
