// nn/model_io.h — model files (HDF5) and PyTorch state-dict import.
//
// File layout (format "stickbot-model", format_version 1):
//   /                attributes: format, format_version, architecture (JSON text, nn/builder.h),
//                    metadata (JSON text: task, keypoint set, window, ... — owned by the caller),
//                    scalar ("float32" | "float64")
//   /state_dict/NAME every parameter and buffer by its PyTorch-style name; matrices as row-major
//                    (rows x cols) datasets = PyTorch's (out x in) weights; vectors rank 1;
//                    num_batches_tracked as an int64 scalar. Loadable in Python with h5py and
//                    torch.from_numpy, and written back by scripts/export_torch_state_dict.py.
//   /arrays/NAME     extra named float64 arrays (normalisation statistics), rank 1 or 2.
// Writes go to a temporary file renamed into place: a crash leaves the old file or none.
// Loading checks the format version, that every tensor exists, and every shape; errors throw
// ModelFileError naming the file, the tensor and both shapes.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nn/network.h"

namespace stickbot::nn {

constexpr int kModelFormatVersion = 1;

class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ArrayMap = std::map<std::string, Mat<double>>;

template <class T>
void save_model(const std::string& path, const Network<T>& net, const nlohmann::json& metadata = {},
                const ArrayMap& arrays = {});

struct LoadedModelInfo {
  nlohmann::json architecture, metadata;
  ArrayMap arrays;
};

// Reads the architecture, builds the network, loads its tensors.
template <class T>
std::unique_ptr<Network<T>> load_model(const std::string& path, LoadedModelInfo* info = nullptr);

// Reads only the attributes and arrays (cheap: no tensors).
LoadedModelInfo read_model_info(const std::string& path);

// Prefix renames applied to the file's names before matching: {"inp.0.", "input.linear."}.
using Renames = std::vector<std::pair<std::string, std::string>>;

// Loads tensors named like the network's from `group` of an HDF5 file: a model file's
// /state_dict, or a PyTorch state dict exported with h5py (group "/"). strict: every network
// tensor must be present and no file tensor left unused.
template <class T>
void load_state_dict(Network<T>& net, const std::string& path, const std::string& group = "/state_dict",
                     const Renames& renames = {}, bool strict = true);

}  // namespace stickbot::nn
