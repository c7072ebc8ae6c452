// stickbot — human motion in, robot motion out. See README.md for the tour.
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"stickbot: turns human motion (mocap, stick figures, 2D keypoints) into robot motion"};
  app.require_subcommand(1);
  app.set_version_flag("--version", STICKBOT_VERSION);
  stickbot::cli::add_version_command(app);
  stickbot::cli::add_bench_command(app);
  stickbot::cli::add_demo_command(app);
  stickbot::cli::add_data_command(app);
  stickbot::cli::add_robot_command(app);
  stickbot::cli::add_retarget_command(app);
  stickbot::cli::add_data_generate_command(app);
  stickbot::cli::add_train_command(app);
  stickbot::cli::add_eval_command(app);
  stickbot::cli::add_infer_command(app);
  stickbot::cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stickbot: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "stickbot: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickbot: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
