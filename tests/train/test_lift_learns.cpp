// The full-size Martinez et al. 2017 network (4.29M parameters) learns the generated 2D -> 3D
// lifting task: after 2 epochs over 9,600 samples (300 Adam steps of 64, max-norm 1, dropout
// 0.5, BatchNorm) the validation MSE in z-scored units is below 0.35 (0.24 measured), where the mean
// predicts 1.0. Fixed step count, so the result does not depend on the machine's speed; about
// 10 s on 2 cores.
#include <gtest/gtest.h>

#include "nn/builder.h"
#include "nn/trainer.h"
#include "train/synthetic_lift.h"

using namespace stickbot;

TEST(MartinezLearns, GeneratedLiftingTaskSlow) {
  train::LiftSamples tr = train::synthetic_lift(9600, 1), va = train::synthetic_lift(2000, 2);
  const train::ZScore xz = train::ZScore::fit(tr.x), yz = train::ZScore::fit(tr.y);
  xz.apply(tr.x); yz.apply(tr.y); xz.apply(va.x); yz.apply(va.y);

  nn::Network<float> net(nn::martinez_architecture(), 3);
  ASSERT_EQ(net.num_params(), 4296755);
  nn::TrainConfig cfg;
  cfg.optim.lr = 1e-3;
  cfg.schedule = nn::schedule_from_json({{"kind", "exponential"}, {"decay_steps", 100000}}, 1e-3);
  nn::Trainer<float> trainer(net, std::make_unique<nn::MSELoss<float>>(), cfg);
  const double before = trainer.evaluate(va.x, va.y, 500);
  nn::FitConfig fc;
  fc.batch = 64;
  fc.epochs = 2;
  fc.shuffle_seed = 4;
  const auto reports = nn::fit(trainer, tr.x, tr.y, &va.x, &va.y, fc);
  ASSERT_EQ(reports.size(), 2u);
  for (const auto& r : reports)
    std::printf("epoch %d: train %.4f val %.4f (%.0f samples/s)\n", r.epoch, r.train_loss, r.val_loss, r.samples_per_s);
  EXPECT_GT(before, 0.9);
  EXPECT_LT(reports.back().val_loss, 0.35);
  EXPECT_LT(reports.back().val_loss, reports.front().val_loss);
}
