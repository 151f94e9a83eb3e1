#!/usr/bin/env python3
"""PyTorch side of bench/model/run.sh: the same MLP, rows, split, batch, epochs, optimizer and thread
count as model_bench (uwbsim's C++ trainer). Prints "key value" lines.

The rows come from model_bench --dump (already standardized with the training rows' statistics), so
both sides see identical inputs. Architecture: Linear+ReLU hidden layers, Linear(.,1) output trained
with BCEWithLogitsLoss (mean over the batch), He-normal weights, zero biases, Adam(lr, (0.9, 0.999),
eps=1e-8), reshuffled every epoch.
"""
import argparse
import statistics
import time

import numpy as np
import torch


def build(inputs, hidden):
    layers, width = [], inputs
    for h in hidden:
        lin = torch.nn.Linear(width, h)
        torch.nn.init.kaiming_normal_(lin.weight, nonlinearity="relu")
        torch.nn.init.zeros_(lin.bias)
        layers += [lin, torch.nn.ReLU()]
        width = h
    out = torch.nn.Linear(width, 1)
    torch.nn.init.kaiming_normal_(out.weight, nonlinearity="relu")
    torch.nn.init.zeros_(out.bias)
    layers.append(out)
    return torch.nn.Sequential(*layers)


def parse_hidden(text):
    if "x" in text:
        n, w = text.split("x")
        return [int(w)] * int(n)
    return [int(v) for v in text.split(",")]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--split", required=True)
    p.add_argument("--hidden", default="10x300")
    p.add_argument("--epochs", type=int, default=3)
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--lr", type=float, default=1e-3)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(1)
    table = np.loadtxt(a.split, delimiter=",", skiprows=1, dtype=np.float32)
    train, val = table[table[:, 0] == 0], table[table[:, 0] == 1]
    xt, yt = torch.from_numpy(train[:, 2:].copy()), torch.from_numpy(train[:, 1:2].copy())
    xv, yv = torch.from_numpy(val[:, 2:].copy()), val[:, 1]
    model = build(xt.shape[1], parse_hidden(a.hidden))
    opt = torch.optim.Adam(model.parameters(), lr=a.lr, betas=(0.9, 0.999), eps=1e-8)
    loss_fn = torch.nn.BCEWithLogitsLoss()
    n = xt.shape[0]
    epoch_s, epoch_cpu, acc = [], [], 0.0
    for epoch in range(1, a.epochs + 1):
        perm = torch.randperm(n)
        t0, c0 = time.perf_counter(), time.process_time()
        total = 0.0
        model.train()
        for start in range(0, n, a.batch):
            idx = perm[start : start + a.batch]
            opt.zero_grad(set_to_none=True)
            loss = loss_fn(model(xt[idx]), yt[idx])
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        dt = time.perf_counter() - t0
        epoch_s.append(dt)
        epoch_cpu.append(time.process_time() - c0)
        model.eval()
        with torch.no_grad():
            pv = torch.sigmoid(model(xv))[:, 0].numpy()
        acc = float(np.mean((pv >= 0.5) == (yv > 0.5)))
        print(f"torch epoch {epoch}/{a.epochs} loss {total / n:.4f} val_acc {acc:.4f} {n / dt:.0f} samples/s {dt:.2f} s (cpu {epoch_cpu[-1]:.2f} s)",
              flush=True, file=__import__("sys").stderr)
    print(f"torch_sec_per_epoch {statistics.median(epoch_s):.3f}")
    print(f"torch_best_sec_per_epoch {min(epoch_s):.3f}")
    print(f"torch_cpu_sec_per_epoch {statistics.median(epoch_cpu):.3f}")
    print(f"torch_val_accuracy {acc:.4f}")
    with torch.no_grad():
        model(xv)
        t0, reps = time.perf_counter(), 0
        while time.perf_counter() - t0 < 2.0 or reps < 2:
            torch.sigmoid(model(xv))
            reps += 1
        print(f"torch_infer_samples_per_s {reps * xv.shape[0] / (time.perf_counter() - t0):.0f}")
        tick_model = build(4, [300] * 10).eval()
        tick = torch.randn(9, 4)
        lat = []
        for _ in range(3000):
            t1 = time.perf_counter()
            torch.sigmoid(tick_model(tick))
            lat.append(time.perf_counter() - t1)
        lat.sort()
        print(f"torch_tick9_10x300_median_ms {1e3 * lat[len(lat) // 2]:.4f}")


if __name__ == "__main__":
    main()
