// data/dataset.h — the HDF5 dataset file (layout: docs/formats-dataset.md).
//
// Contract
//   DatasetWriter writes to a temp file beside `path`; close() finishes and renames it into place.
//   If close() is never reached (an exception), the destructor deletes the temp file, so a failed
//   build leaves nothing behind. add() may be called with any Sequence (from files or a generator);
//   names must be unique (add() fails otherwise). Arrays are stored as the Sequence holds them.
//   Reader: list_sequences / read_sequence / read_dataset_attrs; a file that is not a stickbot
//   dataset fails with a DataError naming it. HDF5's own error printing is silenced.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "data/sequence.h"

namespace stickbot::data {

class DatasetWriter {
 public:
  explicit DatasetWriter(const std::string& path);
  ~DatasetWriter();
  void add(const Sequence& s);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DatasetAttrs {
  std::string format, keypoint_set, map, twist_method;
  int version = 0;
  std::vector<std::string> keypoint_names, limb_names;
};

DatasetAttrs read_dataset_attrs(const std::string& path);
std::vector<std::string> list_sequences(const std::string& path);
// with_cameras/with_motion false skips those (faster for statistics).
Sequence read_sequence(const std::string& path, const std::string& name, bool with_cameras = true, bool with_motion = true);
bool is_hdf5(const std::string& path);

}  // namespace stickbot::data
