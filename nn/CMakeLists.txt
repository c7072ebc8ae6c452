# nn: the neural-network library. Depends on nothing of ours.
file(GLOB NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickbot_nn STATIC ${NN_SOURCES})
target_include_directories(stickbot_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickbot_nn PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                      PRIVATE hdf5_cpp_iface)
if(STICKBOT_HAVE_BLAS)
  target_compile_definitions(stickbot_nn PRIVATE STICKBOT_HAVE_BLAS)
  target_include_directories(stickbot_nn PRIVATE ${OPENBLAS_INCLUDE_DIR})
  target_link_libraries(stickbot_nn PRIVATE ${OPENBLAS_LIBRARY})
endif()
