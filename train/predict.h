// train/predict.h — a trained network's predictions over a sample set, in the targets' units.
//
// predict(): Eval-mode forward over the samples idx (all samples when empty), in batches of
// `batch`; outputs de-normalised; averaged with the mirrored input's when s.test_flip. For rot tasks the result is 8 x N angles (radians, decoded
// from sin/cos when the model predicts those); for lift it is (K-1)*3 x N root-relative metres.
// validation_metric(): rot -> mean RMSE (deg) over non-constant limbs on unmasked labels;
// lift -> MPJPE (mm).
#pragma once

#include <string>
#include <vector>

#include "nn/network.h"
#include "train/metrics.h"
#include "train/samples.h"

namespace stickbot::train {

nn::Mat<float> predict(nn::Network<float>& net, const SampleSet& s, const Normaliser& norm,
                       const std::vector<int64_t>& idx, nn::Index batch = 4096);

// Targets of the same samples in the same units (angles: the raw twist labels, 8 x N).
nn::Mat<float> targets(const SampleSet& s, const std::vector<int64_t>& idx);
// Label weights of the samples (8 x N for angles, from W), empty for lift.
nn::Mat<float> label_weights(const SampleSet& s, const std::vector<int64_t>& idx);

double validation_metric(const SampleSet& s, const nn::Mat<float>& pred, const std::vector<int64_t>& idx);
std::string metric_name(Task t);  // "rmse_deg_mean" or "mpjpe_mm"

// Flattened, normalised window features of the samples (features*window x N) for OLS.
nn::Mat<float> flat_features(const SampleSet& s, const Normaliser& norm, const std::vector<int64_t>& idx);

}  // namespace stickbot::train
