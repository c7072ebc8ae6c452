#include <Eigen/Core>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "nn/gemm.h"

namespace stickbot::cli {

void add_version_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the version and how this build runs its maths");
  auto* json = cmd->add_flag("--json", "one JSON object on stdout");
  cmd->callback([json] {
    const nlohmann::json j = {{"stickbot", STICKBOT_VERSION},
                              {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                                            "." + std::to_string(EIGEN_MINOR_VERSION)},
                              {"gemm", nn::gemm_backend_name()},
                              {"simd", Eigen::SimdInstructionSetsInUse()},
                              {"threads", nn::default_threads()}};
    if (*json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("stickbot %s\n", STICKBOT_VERSION);
      std::printf("  eigen %s, simd: %s\n", j["eigen"].get<std::string>().c_str(), Eigen::SimdInstructionSetsInUse());
      std::printf("  gemm: %s, threads: %d\n", nn::gemm_backend_name().c_str(), nn::default_threads());
    }
  });
}

}  // namespace stickbot::cli
