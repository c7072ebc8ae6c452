#include "cli/commands.h"

namespace stickbot::cli {

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "The main job on the embedded default data");
  cmd->callback([] {});
}

}  // namespace stickbot::cli
