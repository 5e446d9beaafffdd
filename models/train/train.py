"""Trains the learned anticipatory-cost estimators: one GNN per robot (paper Sec. V-B).

    python models/train/train.py --world restaurant --data data --out models/restaurant

reads `data/<world>-<robot>.safetensors` and any `data/<world>-<robot>-*.safetensors` (more
runs of `courtesy datagen`, with other seeds) for every robot of the world, trains each robot's model on that robot's data only, and writes
`<out>/<robot>.onnx`, `<out>/<robot>.json` (metadata: schema version, data size, seeds,
validation and test MAE against the oracle, training time) and `<out>/<robot>.parity.json`
(a few test graphs with PyTorch's outputs, which the Rust side must reproduce within 1e-4 + 1e-5 of the value).

The model: four GIN layers h' = W((1 + eps) h + A h) + b of widths 256, 128, 32, 8, each followed
by batch norm over the real nodes and a leaky ReLU; mean- and sum-pooling concatenated; a linear
head. Dense and padded: inputs x [B, N, F], adj [B, N, N], mask [B, N] (1 for real nodes); the
output [B] is V_ap in seconds. The dense form exports to ONNX without scatter operations, whose
duplicate-index semantics differ between runtimes.

Split by world seed (no test world is seen in training): seed % 10 == 0 test, == 1 validation,
the rest training. L1 loss, Adam, early stopping on validation MAE, seeded; one thread (faster
than two on a 2-core machine).
"""

import argparse
import json
import pathlib
import sys
import time

import numpy as np
import onnx
import torch
from safetensors import safe_open
from safetensors.numpy import load_file

ROBOTS = {"restaurant": ["cook", "server", "cleaner"], "home": ["kitchen", "living"]}
WIDTHS = [256, 128, 32, 8]
ROOT = pathlib.Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "models" / "scene-graph.json").read_text())


def load(path):
    """The graphs of a datagen file: a list of (features [n, F], edges [e, 2]), labels, seeds."""
    with safe_open(str(path), framework="numpy") as f:
        meta = f.metadata()
    if meta.get("format") != "courtesy-scene-graphs/1":
        sys.exit(f"{path}: not a courtesy-scene-graphs/1 file (format {meta.get('format')!r})")
    if meta.get("schema_version") != str(SCHEMA["version"]) or meta.get("features") != ",".join(SCHEMA["features"]):
        sys.exit(f"{path}: made with schema version {meta.get('schema_version')}, "
                 f"but models/scene-graph.json is version {SCHEMA['version']}: run datagen again")
    t = load_file(str(path))
    no, eo = t["node_offsets"], t["edge_offsets"]
    graphs = [(t["features"][no[g]:no[g + 1]], t["edges"][eo[g]:eo[g + 1]]) for g in range(len(t["labels"]))]
    return graphs, t["labels"].astype(np.float32), t["world_seeds"], meta


def batch(graphs):
    """Pads graphs to one node count: x [B, N, F], adj [B, N, N], mask [B, N]."""
    n = max(f.shape[0] for f, _ in graphs)
    width = graphs[0][0].shape[1]
    x = np.zeros((len(graphs), n, width), np.float32)
    adj = np.zeros((len(graphs), n, n), np.float32)
    mask = np.zeros((len(graphs), n), np.float32)
    for b, (f, e) in enumerate(graphs):
        x[b, : f.shape[0]] = f
        mask[b, : f.shape[0]] = 1.0
        if len(e):
            adj[b, e[:, 0], e[:, 1]] = 1.0
            adj[b, e[:, 1], e[:, 0]] = 1.0
    return torch.from_numpy(x), torch.from_numpy(adj), torch.from_numpy(mask)


class MaskedBatchNorm(torch.nn.Module):
    """Batch norm over the real nodes only; at inference an affine map (exports as such)."""

    def __init__(self, width, momentum=0.1, eps=1e-5):
        super().__init__()
        self.weight = torch.nn.Parameter(torch.ones(width))
        self.bias = torch.nn.Parameter(torch.zeros(width))
        self.register_buffer("running_mean", torch.zeros(width))
        self.register_buffer("running_var", torch.ones(width))
        self.momentum, self.eps = momentum, eps

    def forward(self, h, mask):
        if self.training:
            m = mask.unsqueeze(-1)
            count = m.sum()
            mean = (h * m).sum(dim=(0, 1)) / count
            var = (((h - mean) ** 2) * m).sum(dim=(0, 1)) / count
            with torch.no_grad():
                self.running_mean.mul_(1 - self.momentum).add_(self.momentum * mean)
                self.running_var.mul_(1 - self.momentum).add_(self.momentum * var)
        else:
            mean, var = self.running_mean, self.running_var
        return (h - mean) / torch.sqrt(var + self.eps) * self.weight + self.bias


class Gin(torch.nn.Module):
    def __init__(self, width_in, width_out):
        super().__init__()
        self.eps = torch.nn.Parameter(torch.zeros(1))
        self.mlp = torch.nn.Linear(width_in, width_out)
        self.norm = MaskedBatchNorm(width_out)

    def forward(self, h, adj, mask):
        h = self.mlp((1 + self.eps) * h + torch.bmm(adj, h))
        return torch.nn.functional.leaky_relu(self.norm(h, mask), 0.1) * mask.unsqueeze(-1)


class Estimator(torch.nn.Module):
    """V_ap^r in seconds; `scale` (the training labels' mean) keeps the targets near 1."""

    def __init__(self, width, scale):
        super().__init__()
        widths = [width] + WIDTHS
        self.layers = torch.nn.ModuleList(Gin(a, b) for a, b in zip(widths, widths[1:]))
        self.head = torch.nn.Linear(2 * WIDTHS[-1], 1)
        self.register_buffer("scale", torch.tensor(float(scale)))

    def forward(self, x, adj, mask):
        h = x
        for layer in self.layers:
            h = layer(h, adj, mask)
        total = h.sum(dim=1)
        mean = total / mask.sum(dim=1, keepdim=True).clamp(min=1.0)
        return self.head(torch.cat([mean, total], dim=1)).squeeze(-1) * self.scale


def evaluate(model, graphs, labels, size=256):
    model.eval()
    out = []
    with torch.no_grad():
        for i in range(0, len(graphs), size):
            out.append(model(*batch(graphs[i:i + size])))
    pred = torch.cat(out).numpy() if out else np.zeros(0, np.float32)
    return float(np.abs(pred - labels).mean()) if len(labels) else float("nan"), pred


def load_all(folder, world, robot):
    """Every datagen file of `robot` in `folder`, concatenated; the files' names and metadata."""
    folder = pathlib.Path(folder)
    paths = sorted(p for p in [folder / f"{world}-{robot}.safetensors", *folder.glob(f"{world}-{robot}-*.safetensors")]
                   if p.exists())
    if not paths:
        sys.exit(f"{folder}: no {world}-{robot}.safetensors: run `courtesy datagen --world {world} --robot {robot}`")
    graphs, labels, seeds, metas = [], [], [], []
    for path in paths:
        g, l, s, meta = load(path)
        if meta.get("world") != world or meta.get("robot") != robot:
            sys.exit(f"{path}: holds {meta.get('world')}/{meta.get('robot')} states, not {world}/{robot}")
        graphs += g
        labels.append(l)
        seeds.append(s)
        metas.append(meta)
    return graphs, np.concatenate(labels), np.concatenate(seeds), paths, metas


def train_robot(world, robot, args):
    graphs, labels, seeds, paths, metas = load_all(args.data, world, robot)
    path = paths[0]
    if args.limit:
        graphs, labels, seeds = graphs[: args.limit], labels[: args.limit], seeds[: args.limit]
    split = seeds % 10
    pick = lambda idx: ([graphs[i] for i in idx], labels[idx])
    train_idx, val_idx, test_idx = (np.flatnonzero(split >= 2), np.flatnonzero(split == 1), np.flatnonzero(split == 0))
    if len(train_idx) == 0 or len(val_idx) == 0:
        sys.exit(f"{path}: too few worlds to split (need seeds ending in 1 and in 2-9)")
    (tg, tl), (vg, vl), (sg, sl) = pick(train_idx), pick(val_idx), pick(test_idx)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    model = Estimator(graphs[0][0].shape[1], max(float(tl.mean()), 1e-3))
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    best, best_state, stale, epochs = float("inf"), None, 0, 0
    clock = time.time()
    for epoch in range(args.epochs):
        model.train()
        order = rng.permutation(len(tg))
        for i in range(0, len(order), args.batch):
            idx = order[i:i + args.batch]
            if len(idx) < 2:
                continue
            x, adj, mask = batch([tg[j] for j in idx])
            loss = torch.nn.functional.l1_loss(model(x, adj, mask), torch.from_numpy(tl[idx]))
            opt.zero_grad()
            loss.backward()
            opt.step()
        val_mae, _ = evaluate(model, vg, vl)
        epochs = epoch + 1
        print(f"{world}/{robot}: epoch {epochs}: validation MAE {val_mae:.2f} s", flush=True)
        if val_mae < best - 1e-4:
            best, best_state, stale = val_mae, {k: v.clone() for k, v in model.state_dict().items()}, 0
        else:
            stale += 1
            if stale >= args.patience:
                break
    seconds = time.time() - clock
    model.load_state_dict(best_state)
    model.eval()
    test_mae, test_pred = evaluate(model, sg, sl)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    x, adj, mask = batch(sg[:3] if len(sg) else vg[:3])
    torch.onnx.export(
        model, (x, adj, mask), str(out / f"{robot}.onnx"), dynamo=True, external_data=False,
        input_names=["x", "adj", "mask"], output_names=["value"],
        dynamic_shapes={"x": {0: "batch", 1: "nodes"}, "adj": {0: "batch", 1: "nodes", 2: "nodes"},
                        "mask": {0: "batch", 1: "nodes"}})
    # The schema version and the robot travel inside the model, so a mismatch is refused on load.
    proto = onnx.load(str(out / f"{robot}.onnx"))
    for k, v in {"courtesy_schema_version": str(SCHEMA["version"]), "courtesy_world": world,
                 "courtesy_robot": robot, "courtesy_features": str(len(SCHEMA["features"]))}.items():
        proto.metadata_props.add(key=k, value=v)
    onnx.save(proto, str(out / f"{robot}.onnx"))
    # Parity fixtures: two graphs of different sizes padded together, and PyTorch's outputs.
    fixture = sorted(sg if len(sg) else vg, key=lambda g: g[0].shape[0])
    fixture = [fixture[0], fixture[-1]]
    fx, fadj, fmask = batch(fixture)
    with torch.no_grad():
        expected = model(fx, fadj, fmask).numpy()
    (out / f"{robot}.parity.json").write_text(json.dumps({
        "shape": list(fx.shape), "x": fx.flatten().tolist(), "adj": fadj.flatten().tolist(),
        "mask": fmask.flatten().tolist(), "value": expected.tolist()}))
    info = {
        "world": world, "robot": robot, "schema_version": SCHEMA["version"], "features": len(SCHEMA["features"]),
        "architecture": f"GIN {WIDTHS}, masked batch norm, leaky ReLU 0.1, mean+sum pooling, linear head",
        "data": {"files": [p.name for p in paths], "states": len(graphs),
                 "datagen_seeds": [int(m["seed"]) for m in metas],
                 "worlds": int(len(np.unique(seeds))), "train": len(tg), "validation": len(vg), "test": len(sg),
                 "label_mean_s": float(labels.mean())},
        "training": {"seed": args.seed, "epochs": epochs, "batch": args.batch, "lr": args.lr, "loss": "L1",
                     "optimiser": "Adam", "seconds": round(seconds, 1), "torch": torch.__version__},
        "validation_mae_s": round(best, 3), "test_mae_s": round(test_mae, 3),
        "test_mae_of_predicting_the_training_mean_s": round(float(np.abs(sl - tl.mean()).mean()), 3) if len(sl) else None,
    }
    (out / f"{robot}.json").write_text(json.dumps(info, indent=2) + "\n")
    print(f"{world}/{robot}: test MAE {test_mae:.2f} s (label mean {labels.mean():.1f} s), "
          f"{epochs} epochs in {seconds:.0f} s -> {out / (robot + '.onnx')}", flush=True)
    return info


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--world", required=True, choices=sorted(ROBOTS))
    p.add_argument("--data", default="data", help="folder of <world>-<robot>[-*].safetensors")
    p.add_argument("--out", required=True, help="folder for <robot>.onnx, .json, .parity.json")
    p.add_argument("--robots", default="", help="comma-separated subset (default: all of the world's)")
    p.add_argument("--epochs", type=int, default=200)
    p.add_argument("--patience", type=int, default=20)
    p.add_argument("--batch", type=int, default=128)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--limit", type=int, default=0, help="use only the first N states (smoke runs)")
    args = p.parse_args()
    torch.set_num_threads(1)
    robots = [r for r in args.robots.split(",") if r] or ROBOTS[args.world]
    for r in robots:
        if r not in ROBOTS[args.world]:
            sys.exit(f"unknown robot {r!r} in the {args.world}: expected one of {', '.join(ROBOTS[args.world])}")
    for r in robots:
        train_robot(args.world, r, args)


if __name__ == "__main__":
    main()
