#!/usr/bin/python3
"""Generates tests/fixtures/torch_ff.h5: PyTorch reference values for the feed-forward nn/ tests.

Run once with Debian's PyTorch (apt-get install python3-torch python3-h5py):
    /usr/bin/python3 scripts/make_torch_fixtures.py
The tests read the committed file and need no PyTorch. Everything is float64.

Contents
  /net/state_dict/NAME   a small Linear+BatchNorm+ReLU+residual network (names as nn/builder.h's
                         martinez_architecture(in=6, out=5, width=8, blocks=1, dropout=0) gives)
  /net/x                 input (N=7, 6)  (row-major (N, F) = stickbot's column-major F x N)
  /net/R                 loss weights: L = sum(R * y)
  /net/{train,eval}/y, /grad_x, /grad/NAME, /buffers/NAME (after the pass)
  /act/NAME/{x,y,grad_x}  activations with the upstream gradient /act/g
  /loss/{mse,l1}/{pred,target,loss,grad}
  /optim/CASE/{p0,grads,expected}  attrs: config (JSON for nn::optim_config_from_json)
"""
import json, os, sys
from collections import OrderedDict
import h5py, numpy as np, torch, torch.nn as nn

torch.manual_seed(1234)
torch.set_default_dtype(torch.float64)
here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "..", "tests", "fixtures", "torch_ff.h5")


class Block(nn.Module):
    def __init__(self, w):
        super().__init__()
        self.linear1 = nn.Linear(w, w); self.bn1 = nn.BatchNorm1d(w); self.relu1 = nn.ReLU()
        self.linear2 = nn.Linear(w, w); self.bn2 = nn.BatchNorm1d(w); self.relu2 = nn.ReLU()
    def forward(self, x):
        return x + self.relu2(self.bn2(self.linear2(self.relu1(self.bn1(self.linear1(x))))))


class Net(nn.Module):
    def __init__(self, i=6, w=8, o=5):
        super().__init__()
        self.input = nn.Sequential(OrderedDict(linear=nn.Linear(i, w), bn=nn.BatchNorm1d(w), relu=nn.ReLU()))
        self.blocks = nn.Sequential(Block(w))
        self.output = nn.Linear(w, o)
    def forward(self, x):
        return self.output(self.blocks(self.input(x)))


def put(g, name, t):
    g.create_dataset(name, data=t.detach().numpy() if torch.is_tensor(t) else t)


with h5py.File(out, "w") as f:
    net = Net()
    with torch.no_grad():  # non-trivial BatchNorm state
        for m in net.modules():
            if isinstance(m, nn.BatchNorm1d):
                m.weight.uniform_(0.5, 1.5); m.bias.uniform_(-0.5, 0.5)
                m.running_mean.uniform_(-0.3, 0.3); m.running_var.uniform_(0.5, 2.0)
                m.num_batches_tracked.fill_(3)
    g = f.create_group("net")
    sd = g.create_group("state_dict")
    for k, v in net.state_dict().items():
        put(sd, k, v)
    x = torch.randn(7, 6)
    R = torch.randn(7, 5)
    put(g, "x", x); put(g, "R", R)
    for mode in ("train", "eval"):
        net.load_state_dict({k: torch.from_numpy(np.array(sd[k])) for k in sd})
        net.train(mode == "train")
        xi = x.clone().requires_grad_(True)
        net.zero_grad()
        y = net(xi)
        (y * R).sum().backward()
        m = g.create_group(mode)
        put(m, "y", y); put(m, "grad_x", xi.grad)
        gg = m.create_group("grad"); bb = m.create_group("buffers")
        for k, p in net.named_parameters():
            put(gg, k, p.grad)
        for k, b in net.named_buffers():
            put(bb, k, b)

    a = f.create_group("act")
    xa = torch.cat([torch.randn(5, 9) * 3, torch.tensor([[30.0, -30.0, 0.5, -0.5, 1e-3, -1e-3, 2.0, -2.0, 25.0]])])
    ga = torch.randn_like(xa)
    put(a, "g", ga)
    acts = {"relu": nn.ReLU(), "leaky_relu": nn.LeakyReLU(0.01), "elu": nn.ELU(1.0), "softplus": nn.Softplus(1.0),
            "softplus_beta2": nn.Softplus(2.0), "tanh": nn.Tanh(), "sigmoid": nn.Sigmoid()}
    for name, mod in acts.items():
        xi = xa.clone().requires_grad_(True)
        y = mod(xi); (y * ga).sum().backward()
        s = a.create_group(name); put(s, "x", xa); put(s, "y", y); put(s, "grad_x", xi.grad)

    l = f.create_group("loss")
    pred = torch.randn(4, 9); target = torch.randn(4, 9)
    for name, fn in (("mse", nn.MSELoss()), ("l1", nn.L1Loss())):
        pi = pred.clone().requires_grad_(True)
        v = fn(pi, target); v.backward()
        s = l.create_group(name); put(s, "pred", pred); put(s, "target", target)
        put(s, "loss", v.reshape(1)); put(s, "grad", pi.grad)

    o = f.create_group("optim")
    cases = {
        "sgd": ({"kind": "sgd", "lr": 0.1}, lambda p: torch.optim.SGD(p, lr=0.1)),
        "sgd_momentum": ({"kind": "sgd", "lr": 0.05, "momentum": 0.9},
                         lambda p: torch.optim.SGD(p, lr=0.05, momentum=0.9)),
        "sgd_nesterov_l2": ({"kind": "sgd", "lr": 0.05, "momentum": 0.9, "nesterov": True, "weight_decay": 0.01},
                            lambda p: torch.optim.SGD(p, lr=0.05, momentum=0.9, nesterov=True, weight_decay=0.01)),
        "adam": ({"kind": "adam", "lr": 0.01}, lambda p: torch.optim.Adam(p, lr=0.01)),
        "adam_amsgrad_l2": ({"kind": "adam", "lr": 0.01, "amsgrad": True, "weight_decay": 0.1},
                            lambda p: torch.optim.Adam(p, lr=0.01, amsgrad=True, weight_decay=0.1)),
        "adamw": ({"kind": "adam", "lr": 0.01, "weight_decay": 0.1, "decay": "decoupled"},
                  lambda p: torch.optim.AdamW(p, lr=0.01, weight_decay=0.1)),
        "adamax": ({"kind": "adamax", "lr": 0.002}, lambda p: torch.optim.Adamax(p, lr=0.002)),
        "adamax_l2": ({"kind": "adamax", "lr": 0.002, "weight_decay": 0.05, "betas": [0.8, 0.99]},
                      lambda p: torch.optim.Adamax(p, lr=0.002, weight_decay=0.05, betas=(0.8, 0.99))),
    }
    n, steps = 11, 4
    p0 = torch.randn(n)
    grads = torch.randn(steps, n)
    grads[2, 3] = 0.0  # a zero gradient entry
    for name, (cfg, make) in cases.items():
        p = p0.clone().requires_grad_(True)
        opt = make([p])
        exp = []
        for t in range(steps):
            opt.zero_grad(); p.grad = grads[t].clone(); opt.step(); exp.append(p.detach().clone())
        s = o.create_group(name)
        put(s, "p0", p0); put(s, "grads", grads); put(s, "expected", torch.stack(exp))
        s.attrs["config"] = json.dumps(cfg)
print("wrote", os.path.relpath(out))
