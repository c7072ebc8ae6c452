#include "infer/runtime/model_files.h"

#include <stdexcept>

#include "data/keypoint_set.h"
#include "nn/model_io.h"
#include "nn/network.h"
#include "train/config.h"
#include "train/model_runtime.h"

namespace stickbot::infer {

long write_untrained_model(const std::string& path, const UntrainedModelSpec& s) {
  const train::RunConfig cfg = train::load_run_config(s.config);
  const data::KeypointSet set = data::load_keypoint_set(s.keypoint_set);
  const long K = long(set.keypoints.size());
  const bool lift = cfg.task == train::Task::Lift;
  const long dim = K * (cfg.task == train::Task::Rot ? 3 : 2);
  const long in = train::features_per_frame(cfg, dim);
  const long out = lift ? (set.origin >= 0 ? K - 1 : K) * 3 : (cfg.sincos ? 16 : 8);
  nn::Network<float> net(train::resolve_network(cfg, in, out), s.seed);
  nlohmann::json meta = train::model_metadata(cfg, set.name, set.names(), set.origin, s.mirror_cx, in, out);
  meta.update({{"config_source", s.config}, {"untrained", true}, {"seed", s.seed}});
  nn::ArrayMap a;
  a["input_mean"] = nn::Mat<double>::Zero(in, 1);
  a["input_std"] = nn::Mat<double>::Constant(in, 1, s.input_std);
  a["input_keep"] = nn::Mat<double>::Ones(in, 1);
  if (lift && cfg.normalise_outputs) {
    nn::Mat<double> mean = nn::Mat<double>::Zero(out, 1);
    if (!s.output_mean.empty()) {
      if (long(s.output_mean.size()) != out)
        throw std::invalid_argument("write_untrained_model: output_mean has " + std::to_string(s.output_mean.size()) +
                                    " values, the lift model " + std::to_string(out));
      for (long i = 0; i < out; ++i) mean(i, 0) = s.output_mean[size_t(i)];
    }
    a["output_mean"] = mean;
    a["output_std"] = nn::Mat<double>::Constant(out, 1, s.output_std);
  }
  nn::save_model(path, net, meta, a);
  return long(net.num_params());
}

}  // namespace stickbot::infer
