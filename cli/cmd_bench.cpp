#include "cli/commands.h"

namespace stickbot::cli {

void add_bench_nn(CLI::App& bench);
void add_bench_data(CLI::App& bench);
void add_bench_ik(CLI::App& bench);
void add_bench_infer(CLI::App& bench);

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Measure speed; --json lines compare with ../shared/bench peers");
  bench->require_subcommand(1);
  add_bench_nn(*bench);
  add_bench_data(*bench);
  add_bench_ik(*bench);
  add_bench_infer(*bench);
}

}  // namespace stickbot::cli
