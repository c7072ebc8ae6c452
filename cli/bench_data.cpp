// `stickbot bench data`: the data layer's speed goals (issue 4): AMC and BVH parsing in MB/s on one
// core, forward kinematics in frames/s, and `data build` of the 4 HDM05 actors (4 cameras, 30 fps)
// in seconds on all cores. Uses ../shared (or --shared DIR); cases whose data is absent are skipped.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <unistd.h>

#include "cli/bench_json.h"
#include "cli/commands.h"
#include "cli/shared_dir.h"
#include "data/amc.h"
#include "data/asf.h"
#include "data/build.h"
#include "data/bvh.h"
#include "data/error.h"
#include "data/fk.h"
#include "data/keypoint_set.h"

namespace stickbot::cli {

namespace {

namespace fs = std::filesystem;

struct BenchDataOptions {
  std::string shared;
  double seconds = 2;
  bool json = false, skip_build = false;
  int threads = 0;
};


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void bench(const BenchDataOptions& o) {
  const std::string shared = find_shared(o.shared);
  if (shared.empty() || !fs::is_directory(shared + "/data/hdm05")) {
    std::fprintf(stderr, "stickbot bench data: ../shared/data not found (give --shared DIR); nothing to measure\n");
    return;
  }
  const std::string hdm = shared + "/data/hdm05";
  {  // AMC parse, one core: all 232 clips held in memory, parsed back to back
    omp_set_num_threads(1);
    std::vector<std::pair<std::string, std::string>> files;
    size_t bytes = 0;
    for (const auto& e : fs::directory_iterator(hdm + "/amc")) {
      files.push_back({e.path().string(), data::read_file(e.path().string())});
      bytes += files.back().second.size();
    }
    std::sort(files.begin(), files.end());
    std::map<std::string, data::AcclaimSkeleton> asf;
    for (const char* a : {"bd", "bk", "dg", "mm"}) asf[a] = data::read_asf(hdm + "/asf/HDM_" + std::string(a) + ".asf");
    long frames = 0;
    const auto t0 = std::chrono::steady_clock::now();
    int rounds = 0;
    do {
      for (const auto& [path, text] : files)
        frames += data::parse_amc(path, text, asf.at(fs::path(path).filename().string().substr(4, 2)), 120).motion.frames;
      ++rounds;
    } while (seconds_since(t0) < o.seconds);
    const double dt = seconds_since(t0);
    print_bench({"case", "amc_parse", "MB_per_s", long(files.size()), double(bytes) * rounds / dt / 1e6, 1,
                 {{"bytes", bytes}, {"files", files.size()}, {"frames_per_s", frames / dt}}},
                o.json);
  }
  const std::string bandai = shared + "/data/bandai1";
  if (fs::is_directory(bandai)) {
    omp_set_num_threads(1);
    std::vector<std::pair<std::string, std::string>> files;
    size_t bytes = 0;
    for (const auto& e : fs::directory_iterator(bandai))
      if (e.path().extension() == ".bvh") {
        files.push_back({e.path().string(), data::read_file(e.path().string())});
        bytes += files.back().second.size();
      }
    const auto t0 = std::chrono::steady_clock::now();
    int rounds = 0;
    long frames = 0;
    do {
      for (const auto& [path, text] : files) frames += data::parse_bvh(path, text, 0.01).frames;
      ++rounds;
    } while (seconds_since(t0) < o.seconds);
    const double dt = seconds_since(t0);
    print_bench({"case", "bvh_parse", "MB_per_s", long(files.size()), double(bytes) * rounds / dt / 1e6, 1,
                 {{"bytes", bytes}, {"files", files.size()}, {"frames_per_s", frames / dt}}},
                o.json);
  }
  {  // forward kinematics, one core
    omp_set_num_threads(1);
    const data::AcclaimSkeleton asf = data::read_asf(hdm + "/asf/HDM_bd.asf");
    std::string first;
    for (const auto& e : fs::directory_iterator(hdm + "/amc"))
      if (e.path().filename().string().rfind("HDM_bd_", 0) == 0 && (first.empty() || e.path().string() < first)) first = e.path().string();
    const data::SkeletalClip clip = data::read_amc(first, asf, 120);
    data::Poses p;
    const double calls = calls_per_second([&] { data::forward_kinematics(clip.skeleton, clip.motion, p); }, o.seconds, 3);
    print_bench({"case", "fk", "frames_per_s", clip.motion.frames, calls * clip.motion.frames, 1,
                 {{"joints", clip.skeleton.size()}}},
                o.json);
  }
  if (!o.skip_build) {  // data build of the 4 actors, 4 cameras, 30 fps, all cores
    const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    omp_set_num_threads(threads);
    data::BuildOptions b;
    b.sequence.set = data::load_keypoint_set("stick24");
    b.sequence.map = data::load_map("acclaim");
    b.sequence.fps = 30;
    b.sequence.virtual_cameras.count = 4;
    b.progress = false;
    b.threads = threads;
    const std::string out = (fs::temp_directory_path() / ("stickbot-bench-" + std::to_string(::getpid()) + ".h5")).string();
    const auto t0 = std::chrono::steady_clock::now();
    const data::BuildReport r = data::build_dataset({hdm + "/amc"}, out, b);
    const double dt = seconds_since(t0);
    const auto size = fs::file_size(out);
    fs::remove(out);
    print_bench({"case", "data_build_hdm05", "seconds", r.sequences, dt, threads,
                 {{"frames", r.frames}, {"cameras", 4}, {"fps", 30}, {"bytes", size}, {"goal_seconds", 20}}},
                o.json);
  }
}

}  // namespace

void add_bench_data(CLI::App& bench_app) {
  auto o = std::make_shared<BenchDataOptions>();
  auto* cmd = bench_app.add_subcommand("data", "AMC/BVH parse MB/s (1 core), FK frames/s, data build of HDM05 (s)");
  cmd->add_option("--shared", o->shared, "the shared data folder (default: ../shared)");
  cmd->add_option("--seconds", o->seconds, "seconds per measurement")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "threads for the build case (default: all cores)");
  cmd->add_flag("--skip-build", o->skip_build, "skip the data build case");
  cmd->add_flag("--json", o->json, "JSON lines {case, what, batch, value, impl, threads}");
  cmd->callback([o] { bench(*o); });
}

}  // namespace stickbot::cli
