# The one command-line program. Each subcommand is a cli/cmd_*.cpp.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(stickbot ${CLI_SOURCES})
target_link_libraries(stickbot PRIVATE stickbot_infer stickbot_train stickbot_data stickbot_nn CLI11::CLI11)
target_compile_definitions(stickbot PRIVATE STICKBOT_VERSION="${PROJECT_VERSION}")
# The binary lands at build/stickbot.
set_target_properties(stickbot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
