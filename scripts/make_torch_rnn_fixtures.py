#!/usr/bin/python3
"""Generates tests/fixtures/torch_rnn.h5: PyTorch references for nn/'s recurrent layers.

Run once with Debian's PyTorch (apt-get install python3-torch python3-h5py):
    /usr/bin/python3 scripts/make_torch_rnn_fixtures.py
Everything is float64. Inputs are batch_first (B, T, F) = stickbot's batch-major columns.

  /CASE/state_dict/NAME   parameters, PyTorch names (rnn.weight_ih_l0, ...)
  /CASE/x                 input (B, T, F)
  /CASE/R                 loss weights: L = sum(R * y)
  /CASE/y                 output: (B, T, H) for sequence cases, (B, H or O) for last-step cases
  /CASE/grad_x, /CASE/grad/NAME
  attrs: arch (JSON for nn/builder.h), steps
Cases: rnn_tanh, rnn_relu (2 layers each), lstm, gru (2 layers), stack (RNN -> LSTM -> GRU ->
Linear on the last step).
"""
import json, os
import h5py, torch, torch.nn as nn

torch.manual_seed(4321)
torch.set_default_dtype(torch.float64)
here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "..", "tests", "fixtures", "torch_rnn.h5")
B, T, F, H = 3, 4, 5, 4


class Seq(nn.Module):
    """One recurrent module named 'rnn', all time steps out."""
    def __init__(self, mod):
        super().__init__(); self.rnn = mod
    def forward(self, x):
        return self.rnn(x)[0]


class Stack(nn.Module):
    def __init__(self):
        super().__init__()
        self.r1 = nn.RNN(F, 6, batch_first=True, nonlinearity="tanh")
        self.r2 = nn.LSTM(6, 5, batch_first=True)
        self.r3 = nn.GRU(5, 4, batch_first=True)
        self.out = nn.Linear(4, 3)
    def forward(self, x):
        x = self.r1(x)[0]; x = self.r2(x)[0]; x = self.r3(x)[0]
        return self.out(x[:, -1])


def rnn_arch(kind, fin, hidden, layers, ret, nonlin=None, name="rnn"):
    a = {"type": kind, "in": fin, "hidden": hidden, "layers": layers, "return": ret, "name": name}
    if nonlin: a["nonlinearity"] = nonlin
    return a


cases = {
    "rnn_tanh": (Seq(nn.RNN(F, H, num_layers=2, batch_first=True, nonlinearity="tanh")),
                 {"type": "sequential", "layers": [rnn_arch("rnn", F, H, 2, "sequence", "tanh")]}),
    "rnn_relu": (Seq(nn.RNN(F, H, num_layers=2, batch_first=True, nonlinearity="relu")),
                 {"type": "sequential", "layers": [rnn_arch("rnn", F, H, 2, "sequence", "relu")]}),
    "lstm": (Seq(nn.LSTM(F, H, num_layers=2, batch_first=True)),
             {"type": "sequential", "layers": [rnn_arch("lstm", F, H, 2, "sequence")]}),
    "gru": (Seq(nn.GRU(F, H, num_layers=2, batch_first=True)),
            {"type": "sequential", "layers": [rnn_arch("gru", F, H, 2, "sequence")]}),
    "stack": (Stack(),
              {"type": "sequential", "layers": [
                  rnn_arch("rnn", F, 6, 1, "sequence", "tanh", "r1"),
                  rnn_arch("lstm", 6, 5, 1, "sequence", None, "r2"),
                  rnn_arch("gru", 5, 4, 1, "last", None, "r3"),
                  {"type": "linear", "in": 4, "out": 3, "name": "out"}]}),
}

with h5py.File(out, "w") as f:
    for name, (model, arch) in cases.items():
        g = f.create_group(name)
        g.attrs["arch"] = json.dumps(arch)
        g.attrs["steps"] = T
        sd = g.create_group("state_dict")
        for k, v in model.state_dict().items():
            sd.create_dataset(k, data=v.numpy())
        x = torch.randn(B, T, F, requires_grad=True)
        y = model(x)
        R = torch.randn_like(y)
        (y * R).sum().backward()
        g.create_dataset("x", data=x.detach().numpy())
        g.create_dataset("R", data=R.numpy())
        g.create_dataset("y", data=y.detach().numpy())
        g.create_dataset("grad_x", data=x.grad.numpy())
        gg = g.create_group("grad")
        for k, p in model.named_parameters():
            gg.create_dataset(k, data=p.grad.numpy())
print("wrote", os.path.relpath(out))
