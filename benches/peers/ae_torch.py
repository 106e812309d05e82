"""PyTorch's equivalent of celltopo's default autoencoder, on the input that
`cargo bench --bench embed_ae_throughput` just wrote, for a throughput and loss-curve comparison.

    cargo bench --bench embed_ae_throughput && .venv/bin/python benches/peers/ae_torch.py
    .venv/bin/python benches/peers/ae_torch.py --cols 20000 --epochs 5 --threads 1

Same architecture (cols → 256 → ReLU → 20 → 256 → ReLU → cols, linear latent and output), the
same initialisation family (nn.Linear's default: U(−1/√in, 1/√in) for weights and biases), Adam
(lr 1e-3, β 0.9/0.999, ε 1e-8), batches of 64 in a fresh shuffle every epoch, mean squared error.
Prints s/epoch (epoch 1 apart: it includes PyTorch's one-time allocations), the products'
GFLOP/s by the same count as the Rust bench, and the per-epoch training loss.

torch is not in tests/requirements.txt (it is ~3 GB with its CUDA libraries); install it into
the venv with `.venv/bin/pip install -r benches/peers/requirements-torch.txt`.
"""

import argparse
import os
import tempfile
import time

import numpy as np
import torch
from torch import nn


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rows", type=int, default=1536)
    parser.add_argument("--cols", type=int, default=60000)
    parser.add_argument("--epochs", type=int, default=3)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)

    path = os.path.join(tempfile.gettempdir(), f"celltopo_ae_bench_{args.cols}.f32")
    x = torch.from_numpy(np.fromfile(path, dtype=np.float32).reshape(args.rows, args.cols))
    hidden, dims, batch = 256, 20, 64
    model = nn.Sequential(
        nn.Linear(args.cols, hidden), nn.ReLU(), nn.Linear(hidden, dims),
        nn.Linear(dims, hidden), nn.ReLU(), nn.Linear(hidden, args.cols),
    )
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3, betas=(0.9, 0.999), eps=1e-8)
    loss_fn = nn.MSELoss()

    widths = [args.cols, hidden, dims, hidden, args.cols]
    flops_per_row = sum(2.0 * widths[l] * widths[l + 1] * (2 if l == 0 else 3) for l in range(4))
    losses, times = [], []
    for _ in range(args.epochs):
        start = time.perf_counter()
        order = torch.randperm(args.rows)
        weighted = 0.0
        for i in range(0, args.rows, batch):
            xb = x[order[i:i + batch]]
            optimiser.zero_grad(set_to_none=True)
            loss = loss_fn(model(xb), xb)
            loss.backward()
            optimiser.step()
            weighted += loss.item() * xb.shape[0]
        times.append(time.perf_counter() - start)
        losses.append(weighted / args.rows)
    steady = times[1:] or times
    per_epoch = sum(steady) / len(steady)
    print(f"torch {torch.__version__}, threads {torch.get_num_threads()}: {args.rows} × {args.cols}, "
          f"{args.epochs} epochs; first epoch {times[0]:.3f} s, then {per_epoch:.3f} s/epoch, "
          f"products {flops_per_row * args.rows / per_epoch / 1e9:.1f} GFLOP/s")
    print("train loss per epoch:", " ".join(f"{v:.6f}" for v in losses))


if __name__ == "__main__":
    main()
