// cli/commands.h — each subcommand of `stickbot` lives in its own cli/cmd_*.cpp and registers
// itself on the root app with one of these functions (called from cli/main.cpp).
//
// Conventions for every subcommand: data to stdout, logs and progress to stderr; exit 0 on
// success, 2 on bad input or usage (with a one-line message naming the file and what was
// expected), 1 on an internal error.
#pragma once

#include <CLI/CLI.hpp>

namespace stickbot::cli {

void add_version_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_data_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_retarget_command(CLI::App& app);
void add_data_generate_command(CLI::App& app);  // after add_data_command
void add_train_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_infer_command(CLI::App& app);
void add_render_command(CLI::App& app);

}  // namespace stickbot::cli
