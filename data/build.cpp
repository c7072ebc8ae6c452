#include "data/build.h"

#include <set>
#include <stdexcept>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>

#include "data/dataset.h"
#include "data/error.h"
#include "data/progress.h"
#include "data/text_cursor.h"

namespace fs = std::filesystem;

namespace stickbot::data {

std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::recursive_directory_iterator(in, ec))
        if (e.is_regular_file() && !recording_format(e.path().string()).empty()) {
          const std::string n = lower(e.path().filename().string());
          if (n == "manifest.csv") continue;  // HDM05's and our own manifests are not recordings
          found.push_back(e.path().string());
        }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(in, ec)) {
      if (recording_format(in).empty()) fail(in + ": unsupported file type (expected .amc, .bvh, .c3d, .trc or .csv)");
      files.push_back(in);
    } else {
      fail(in + ": no such file or folder");
    }
  }
  if (files.empty()) fail("no recordings found in the inputs (expected .amc, .bvh, .c3d, .trc or .csv files)");
  return files;
}

namespace {

std::string first_group(const std::string& text, const std::string& re, const char* what) {
  std::regex r;
  try {
    r = std::regex(re);
  } catch (const std::regex_error& e) {
    fail(std::string("--") + what + "-from: invalid regular expression '" + re + "': " + e.what());
  }
  std::smatch m;
  if (!std::regex_search(text, m, r)) return "";
  return m.size() > 1 ? m[1].str() : m[0].str();
}

struct ManifestRow {
  std::string subject, action;
};

std::map<std::string, ManifestRow> read_manifest(const std::string& path) {
  const std::string text = read_file(path);
  TextCursor c(path, text);
  if (!c.next_line()) c.fail("expected a header row (file,subject,action)");
  auto split = [](std::string_view l) {
    std::vector<std::string> v;
    size_t b = 0;
    while (true) {
      const size_t e = l.find(',', b);
      v.emplace_back(trim(l.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b)));
      if (e == std::string_view::npos) break;
      b = e + 1;
    }
    return v;
  };
  const auto head = split(c.line());
  int fi = -1, si = -1, ai = -1;
  for (size_t i = 0; i < head.size(); ++i) {
    const std::string h = lower(head[i]);
    if (h == "file" || h == "filename" || h == "path") fi = int(i);
    if (h == "subject" || h == "actor") si = int(i);
    if (h == "action" || h == "motion_class" || h == "class") ai = int(i);
  }
  if (fi < 0 || (si < 0 && ai < 0)) c.fail("expected columns 'file' and 'subject' (or 'actor') and/or 'action' (or 'motion_class')");
  std::map<std::string, ManifestRow> rows;
  while (c.next_line()) {
    if (trim(c.line()).empty()) continue;
    const auto v = split(c.line());
    if (int(v.size()) <= std::max({fi, si, ai})) c.fail("expected " + std::to_string(head.size()) + " cells");
    rows[fs::path(v[fi]).filename().string()] = {si >= 0 ? v[si] : "", ai >= 0 ? v[ai] : ""};
  }
  return rows;
}

}  // namespace

std::pair<std::string, std::string> subject_action(const std::string& path, const std::string& sre, const std::string& are) {
  const std::string stem = fs::path(path).stem().string();
  std::string subject = sre.empty() ? "" : first_group(stem, sre, "subject");
  std::string action = are.empty() ? "" : first_group(stem, are, "action");
  if (subject.empty() && sre.empty()) {
    subject = first_group(stem, "^HDM_([A-Za-z0-9]+)_", "subject");                   // HDM05
    if (subject.empty()) subject = first_group(stem, "^([0-9]+)_[0-9]+$", "subject");  // CMU 86_01
  }
  if (action.empty() && are.empty()) {
    action = first_group(stem, "^HDM_[A-Za-z0-9]+_(.+?)(_[0-9]+)*$", "action");
    if (action.empty()) action = first_group(stem, "^[0-9]+_([0-9]+)$", "action");
  }
  if (subject.empty()) subject = "unknown";
  if (action.empty()) action = "unknown";
  return {subject, action};
}

BuildReport build_dataset(const std::vector<std::string>& inputs, const std::string& out, const BuildOptions& o,
                          const std::function<void(const std::string&)>& warn) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> files = expand_inputs(inputs);
  std::map<std::string, ManifestRow> manifest;
  if (!o.manifest.empty()) manifest = read_manifest(o.manifest);
  // names and metadata first (cheap, sequential, deterministic)
  std::vector<SequenceMeta> metas(files.size());
  std::map<std::string, int> used;
  for (size_t i = 0; i < files.size(); ++i) {
    SequenceMeta& m = metas[i];
    m.source = files[i];
    m.format = recording_format(files[i]);
    std::string name = fs::path(files[i]).stem().string();
    for (char& ch : name)
      if (ch == '/' || ch == '.') ch = '_';
    if (used[name]++) name += "_" + std::to_string(used[name]);
    m.name = name;
    auto [s, a] = subject_action(files[i], o.subject_regex, o.action_regex);
    auto it = manifest.find(fs::path(files[i]).filename().string());
    if (it != manifest.end()) {
      if (!it->second.subject.empty()) s = it->second.subject;
      if (!it->second.action.empty()) a = it->second.action;
    } else if (!o.manifest.empty()) {
      fail(files[i] + ": not listed in the manifest " + o.manifest);
    }
    m.subject = s;
    m.action = a;
  }
  std::vector<std::optional<Sequence>> seqs(files.size());
  std::vector<std::string> errors(files.size());
  Progress bar("data build", long(files.size()), o.progress);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  // nested OpenMP inside the per-file work would oversubscribe the cores
  const int saved_levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < long(files.size()); ++i) {
    try {
      Recording r = load_recording(files[i], o.recording);
      SequenceMeta meta = metas[i];
      meta.up_axis = r.up_axis;
      SequenceOptions so = o.sequence;
      if (!so.real_cameras.empty() && so.camera_metres_per_unit <= 0) so.camera_metres_per_unit = r.metres_per_unit;
      Sequence s = r.skeletal ? make_sequence(r.clip, so, meta) : make_sequence(r.markers, so, meta);
      s.warnings.insert(s.warnings.begin(), r.warnings.begin(), r.warnings.end());
      seqs[i] = std::move(s);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
    bar.tick();
  }
  omp_set_max_active_levels(saved_levels);
  for (const auto& e : errors)
    if (!e.empty()) {
      bar.abandon();
      fail(e);
    }
  bar.finish();
  BuildReport rep;
  DatasetWriter w(out);
  for (auto& s : seqs) {
    for (const auto& m : s->warnings) {
      rep.warnings.push_back(m);
      if (warn) warn(m);
    }
    w.add(*s);
    ++rep.sequences;
    rep.frames += s->frames;
    s.reset();
  }
  w.close();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string default_map_name(const std::vector<std::string>& files) {
  std::set<std::string> kinds;
  for (const auto& f : files) {
    const std::string e = recording_format(f);
    kinds.insert(e == "amc" ? "acclaim" : e == "bvh" ? "bandai" : "none");
  }
  if (kinds.size() != 1)
    throw std::invalid_argument("inputs mix skeleton kinds (Acclaim, BVH, marker tables): choose the map with --map");
  return *kinds.begin();
}

}  // namespace stickbot::data
