#!/usr/bin/python3
"""Parity check: the lifting recipe of a stickbot config, trained in PyTorch on the same data.

Train the Martinez et al. 2017 network (configs/martinez*.json: width, blocks, dropout, max-norm,
BatchNorm, Adam + exponential decay, batch, epochs, early stopping) on arrays exported by
`stickbot data export --format npz`, pick the epoch with the best validation MPJPE, and print the
held-out MPJPE / PA-MPJPE the way `stickbot eval --json` does (mm, root joint left out, means over
frames of every camera). Run the same config with `stickbot train` + `stickbot eval` and compare.

  S=build/stickbot
  $S data generate --out gen.h5 --keypoints h36m17 --cameras 4 --fps 30
  $S data export gen.h5 --format npz --subjects s1,s2 --out train.npz
  $S data export gen.h5 --format npz --subjects s3 --out val.npz
  $S data export gen.h5 --format npz --subjects s4 --out test.npz
  /usr/bin/python3 scripts/parity_torch.py --config configs/martinez_fast.json \\
      --train train.npz --val val.npz --test test.npz --threads 2
  $S train --config configs/martinez_fast.json --data gen.h5 --train-subjects s1,s2 \\
      --val-subjects s3 --out run && $S eval --model run/model.h5 --data gen.h5 --subjects s4 --json

Needs Debian's python3-torch and python3-numpy (`apt-get install -y python3-torch`). Samples are
built as train/samples.cpp builds them: one sample per frame and camera, inputs the camera's 2D
keypoints in pixels, targets the camera-frame 3D keypoints minus the set's origin (pelvis), both
z-scored with training statistics (input spreads floored at a tenth of the median spread).
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import torch
from torch import nn

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def origin_of(names, set_name=None):
    """Index of the keypoint set's origin (models/keypoints/<set>.json "frame"), or hip midpoint."""
    for path in sorted(os.listdir(os.path.join(ROOT, "models", "keypoints"))):
        spec = json.load(open(os.path.join(ROOT, "models", "keypoints", path)))
        kp = [k["name"] if isinstance(k, dict) else k for k in spec.get("keypoints", [])]
        if kp == list(names):
            frame = spec.get("frame", {})
            if frame.get("origin") in kp:
                return kp.index(frame["origin"]), None
            return None, (kp.index(frame["left"]), kp.index(frame["right"]))
    sys.exit("parity_torch.py: the keypoint names match no set in models/keypoints")


def samples(path):
    d = np.load(path)
    if "keypoints2d" not in d.files:
        sys.exit(f"{path}: no keypoints2d (build the dataset with --cameras N)")
    x2 = d["keypoints2d"].astype(np.float64)  # N x C x K x 2
    x3 = d["keypoints3d_cam"].astype(np.float64)  # N x C x K x 3
    origin, hips = origin_of(d["keypoint_names"])
    root = x3[:, :, origin] if origin is not None else 0.5 * (x3[:, :, hips[0]] + x3[:, :, hips[1]])
    y = x3 - root[:, :, None, :]
    if origin is not None:
        y = np.delete(y, origin, axis=2)
    N, C, K = x2.shape[:3]
    X = x2.reshape(N * C, K * 2)
    Y = y.reshape(N * C, -1)
    ok = np.isfinite(X).all(1) & np.isfinite(Y).all(1)
    return X[ok], Y[ok]


class MaxNormLinear(nn.Linear):
    """Linear whose weight is used scaled to Frobenius norm <= max_norm (Martinez's TF code)."""

    def __init__(self, i, o, max_norm):
        super().__init__(i, o)
        self.max_norm = max_norm
        nn.init.kaiming_normal_(self.weight)

    def forward(self, x):
        w = self.weight
        if self.max_norm > 0:
            n = w.norm()
            w = w * torch.clamp(self.max_norm / n, max=1.0)
        return nn.functional.linear(x, w, self.bias)


def block(w, p, mn, bn):
    layers = [MaxNormLinear(w, w, mn)] + ([nn.BatchNorm1d(w)] if bn else []) + [nn.ReLU(), nn.Dropout(p)]
    return nn.Sequential(*layers)


class Residual(nn.Module):
    def __init__(self, body):
        super().__init__()
        self.body = body

    def forward(self, x):
        return x + self.body(x)


def martinez(i, o, spec):
    w, p, mn, bn = spec.get("width", 1024), spec.get("dropout", 0.5), spec.get("max_norm", 1.0), spec.get("batchnorm", True)
    stem = [MaxNormLinear(i, w, mn)] + ([nn.BatchNorm1d(w)] if bn else []) + [nn.ReLU(), nn.Dropout(p)]
    blocks = [Residual(nn.Sequential(block(w, p, mn, bn), block(w, p, mn, bn))) for _ in range(spec.get("blocks", 2))]
    return nn.Sequential(*stem, *blocks, MaxNormLinear(w, o, mn))


def joint_errors_mm(pred, truth, procrustes=False):
    P = pred.reshape(len(pred), -1, 3)
    T = truth.reshape(len(truth), -1, 3)
    if procrustes:  # similarity transform of each predicted frame onto the truth
        out = np.empty_like(P)
        for i in range(len(P)):
            a, b = P[i] - P[i].mean(0), T[i] - T[i].mean(0)
            U, S, Vt = np.linalg.svd(a.T @ b)
            D = np.eye(3)
            D[2, 2] = np.sign(np.linalg.det(U @ Vt))
            R = U @ D @ Vt
            s = (S * np.diag(D)).sum() / max((a * a).sum(), 1e-30)
            out[i] = s * a @ R + T[i].mean(0)
        P = out
    return 1000.0 * np.linalg.norm(P - T, axis=2).mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--train", required=True)
    ap.add_argument("--val", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--epochs", type=int, default=0, help="override the config's epochs")
    a = ap.parse_args()
    cfg = json.load(open(a.config))
    if cfg.get("task") != "lift" or "martinez" not in cfg.get("network", {}):
        sys.exit(f"{a.config}: parity_torch.py runs task lift with a 'martinez' network")
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    rng = np.random.default_rng(a.seed)

    Xtr, Ytr = samples(a.train)
    Xva, Yva = samples(a.val)
    Xte, Yte = samples(a.test)
    mx, sx = Xtr.mean(0), Xtr.std(0)
    sx = np.maximum(sx, 0.1 * np.median(sx))
    my, sy = Ytr.mean(0), np.maximum(Ytr.std(0), 1e-9)
    f32 = lambda v: torch.from_numpy(v.astype(np.float32))
    tx, ty = f32((Xtr - mx) / sx), f32((Ytr - my) / sy)
    vx, ex = f32((Xva - mx) / sx), f32((Xte - mx) / sx)

    net = martinez(tx.shape[1], ty.shape[1], cfg["network"]["martinez"])
    opt_cfg, sch = cfg.get("optimizer", {}), cfg.get("schedule", {})
    opt = torch.optim.Adam(net.parameters(), lr=opt_cfg.get("lr", 1e-3))
    gamma, decay = sch.get("gamma", 1.0), sch.get("decay_steps", 1)
    batch = cfg.get("batch", 64)
    epochs = a.epochs or cfg.get("epochs", 200)
    patience = cfg.get("early_stopping", {}).get("patience", 0)

    def predict(x):
        net.eval()
        with torch.no_grad():
            return net(x).numpy().astype(np.float64) * sy + my

    best, best_state, since, step = math.inf, None, 0, 0
    t0 = time.time()
    for epoch in range(epochs):
        net.train()
        order = rng.permutation(len(tx))
        for b0 in range(0, len(order) - batch + 1, batch):
            for g in opt.param_groups:
                g["lr"] = opt_cfg.get("lr", 1e-3) * gamma ** (step / decay)
            idx = torch.from_numpy(order[b0:b0 + batch])
            loss = ((net(tx[idx]) - ty[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            step += 1
        val = joint_errors_mm(predict(vx), Yva)
        print(f"epoch {epoch + 1}: loss {loss.item():.4f} val mpjpe {val:.1f} mm ({time.time() - t0:.0f} s)", file=sys.stderr)
        if val < best:
            best, since = val, 0
            best_state = {k: v.clone() for k, v in net.state_dict().items()}
        else:
            since += 1
            if patience and since >= patience:
                break
    net.load_state_dict(best_state)
    pred = predict(ex)
    # OLS on the same split (closed form, with an intercept), as stickbot eval's baseline
    A = np.hstack([Xtr, np.ones((len(Xtr), 1))])
    coef, *_ = np.linalg.lstsq(A, Ytr, rcond=None)
    ols = np.hstack([Xte, np.ones((len(Xte), 1))]) @ coef
    print(json.dumps({"impl": f"pytorch-{torch.__version__}", "task": "lift", "config": os.path.basename(a.config),
                      "epochs_run": epoch + 1, "val_mpjpe_mm": best, "frames": len(Xte),
                      "mpjpe_mm": joint_errors_mm(pred, Yte), "pa_mpjpe_mm": joint_errors_mm(pred, Yte, True),
                      "ols_mpjpe_mm": joint_errors_mm(ols, Yte), "train_seconds": time.time() - t0}))


if __name__ == "__main__":
    main()
