// nn/loss.h — regression losses over (outputs x N) batches, PyTorch 'mean' reductions.
//
//   MSE           L = 1/(R N) sum (p - t)^2
//   WeightedMSE   L = 1/(R N) sum_r w_r sum_n (p - t)^2        (w = 1 gives MSE)
//   L1            L = 1/(R N) sum |p - t|                       (gradient 0 where p == t)
//   AngularMSE    L = 1/(R N) sum wrap(p - t)^2, wrap to (-pi, pi]: angles in radians, so a
//                 prediction of 179 deg for a target of -179 deg costs 2 deg, not 358
//   MPJPE         rows are J joints of D coordinates (x,y,z consecutive, D = 3 by default):
//                 L = 1/(J N) sum_j,n ||p_j - t_j||              (gradient 0 where p_j == t_j)
// forward(pred, target, weights) returns L and keeps dL/dpred for grad(). Optional weights
// (>= 0) are either 1 x N (one per sample: e.g. a mask of unreliable frames) or R x N (one per
// element: e.g. a per-limb label mask; MPJPE reads a joint's weight from its first row); the
// mean then divides by the total weight instead of R N (J N). Targets with NaN are the caller's
// problem: validate data before training.
#pragma once

#include <memory>
#include <string>

#include "nn/tensor.h"

namespace stickbot::nn {

template <class T>
class Loss {
 public:
  virtual ~Loss() = default;
  virtual T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* weights = nullptr) = 0;
  const Mat<T>& grad() const { return grad_; }
  virtual std::string name() const = 0;

 protected:
  Mat<T> grad_;
};

template <class T>
class MSELoss : public Loss<T> {
 public:
  T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* w = nullptr) override;
  std::string name() const override { return "mse"; }
};

template <class T>
class WeightedMSELoss : public Loss<T> {
 public:
  explicit WeightedMSELoss(Vec<T> output_weights) : w_(std::move(output_weights)) {}
  T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* w = nullptr) override;
  std::string name() const override { return "weighted_mse"; }
  const Vec<T>& output_weights() const { return w_; }

 private:
  Vec<T> w_;
};

template <class T>
class L1Loss : public Loss<T> {
 public:
  T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* w = nullptr) override;
  std::string name() const override { return "l1"; }
};

template <class T>
class AngularMSELoss : public Loss<T> {
 public:
  T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* w = nullptr) override;
  std::string name() const override { return "angular_mse"; }
};

template <class T>
class MPJPELoss : public Loss<T> {
 public:
  explicit MPJPELoss(Index dims = 3) : d_(dims) {}
  T forward(const Mat<T>& pred, const Mat<T>& target, const Mat<T>* w = nullptr) override;
  std::string name() const override { return "mpjpe"; }

 private:
  Index d_;
};

// Wraps angles (radians) into (-pi, pi].
template <class T>
T wrap_angle(T a);

// "mse", "l1", "angular_mse", "mpjpe", "weighted_mse" (needs weights). Throws std::invalid_argument.
template <class T>
std::unique_ptr<Loss<T>> make_loss(const std::string& name, const Vec<T>& output_weights = Vec<T>());

}  // namespace stickbot::nn
