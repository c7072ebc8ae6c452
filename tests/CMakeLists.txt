# Tests: one GoogleTest program per folder (tests/nn -> test_nn, ...), every TEST a CTest entry.
# Tests that need ../shared (real mocap and robots) skip with a message when it is absent.
include(GoogleTest)

add_library(stickbot_test_common STATIC common/paths.cpp common/alloc_counter.cpp common/temp_dir.cpp
            common/cli_run.cpp)
target_include_directories(stickbot_test_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickbot_test_common PUBLIC GTest::gtest)
target_compile_definitions(stickbot_test_common PRIVATE
  STICKBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STICKBOT_BINARY_DIR="${PROJECT_BINARY_DIR}")

function(stickbot_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${folder} ${sources})
  target_link_libraries(test_${folder} PRIVATE stickbot_test_common ${ARGN} GTest::gtest_main hdf5_cpp_iface)
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

stickbot_test_folder(nn stickbot_nn)
stickbot_test_folder(data stickbot_data)
stickbot_test_folder(train stickbot_train)
stickbot_test_folder(infer stickbot_infer)
stickbot_test_folder(cli stickbot_infer)

# The architecture rule: nn and data include nothing of ours outside themselves.
add_test(NAME architecture.dependency_direction
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies.sh ${PROJECT_SOURCE_DIR})
