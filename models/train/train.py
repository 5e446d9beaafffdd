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
duplicate-index semantics differ between runtimes. It is exported in an inference form
(`Inference`: the batch norms folded into the weights, narrowing layers multiplying by their
weights before the adjacency), the same function up to rounding; `reexport.py` converts models
exported before it.

Split by world seed (no test world is seen in training): seed % 10 == 0 test, == 1 validation,
the rest training. L1 loss, Adam, early stopping on the validation loss, seeded; one thread
(faster than two on a 2-core machine).

Candidate groups (`courtesy datagen --candidate-groups`): the ends of one step's candidates share
a group. With `--pair-weight w` > 0 a batch holds whole groups and the loss adds w times the
mean over pairs (i, j) of one group of |(f_i - f_j) - (y_i - y_j)|: the planner adds the
estimates to plan costs and takes the least, so what it needs right is the difference between
two candidates' values, its sign and its size. Reported beside the test MAE: the pairwise
ranking accuracy (pairs of a group whose labels differ by at least 1 s, the share whose
estimates are ordered the same way) and the pair MAE, and, with `--baseline DIR`, the same
figures of the models in DIR on the same test states (run with onnxruntime).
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
    # Files written before candidate groups: every state a group of its own.
    groups = t["groups"] if "groups" in t else np.arange(len(t["labels"]), dtype=np.int64)
    return graphs, t["labels"].astype(np.float32), t["world_seeds"], groups, meta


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
    """h' = MLP((1 + eps) h + A h), normed; the MLP one linear map, or two with a leaky ReLU
    between them as in GIN proper (`--mlp-layers 2`)."""

    def __init__(self, width_in, width_out, mlp_layers=1):
        super().__init__()
        self.eps = torch.nn.Parameter(torch.zeros(1))
        if mlp_layers == 1:
            self.mlp = torch.nn.Linear(width_in, width_out)
        else:
            self.mlp = torch.nn.Sequential(torch.nn.Linear(width_in, width_out), torch.nn.LeakyReLU(0.1),
                                           torch.nn.Linear(width_out, width_out))
        self.norm = MaskedBatchNorm(width_out)

    def forward(self, h, adj, mask):
        h = self.mlp((1 + self.eps) * h + torch.bmm(adj, h))
        return torch.nn.functional.leaky_relu(self.norm(h, mask), 0.1) * mask.unsqueeze(-1)


class Estimator(torch.nn.Module):
    """V_ap^r in seconds; `scale` (the training labels' mean) keeps the targets near 1."""

    def __init__(self, width, scale, mlp_layers=1):
        super().__init__()
        widths = [width] + WIDTHS
        self.layers = torch.nn.ModuleList(Gin(a, b, mlp_layers) for a, b in zip(widths, widths[1:]))
        self.head = torch.nn.Linear(2 * WIDTHS[-1], 1)
        self.register_buffer("scale", torch.tensor(float(scale)))

    def forward(self, x, adj, mask):
        h = x
        for layer in self.layers:
            h = layer(h, adj, mask)
        total = h.sum(dim=1)
        mean = total / mask.sum(dim=1, keepdim=True).clamp(min=1.0)
        return self.head(torch.cat([mean, total], dim=1)).squeeze(-1) * self.scale


class Inference(torch.nn.Module):
    """A trained `Estimator`'s arithmetic in the form that is exported, for tract to run fast.

    The same function, up to rounding: each batch norm (an affine map at inference) is folded
    into the linear map before it, and a layer that narrows multiplies by its weights before
    the adjacency, ((1 + eps) h + A h) W = (1 + eps) hW + A (hW), so the N x N product runs on
    the narrower width. The weights are plain tensors: `of(estimator)` computes them from a
    trained model; `reexport.py` reads them from a file exported in the training form.
    """

    def __init__(self, layers, head_weight, head_bias, scale):
        super().__init__()
        # Per layer: (1 + eps), then each linear map (weight [in, out], bias [out]) of its MLP
        # with the norm folded into the last.
        self.plan = []
        for i, (one_plus_eps, linears) in enumerate(layers):
            self.register_buffer(f"e{i}", torch.as_tensor(one_plus_eps, dtype=torch.float32).reshape(1))
            for j, (w, b) in enumerate(linears):
                self.register_buffer(f"w{i}_{j}", torch.as_tensor(w, dtype=torch.float32))
                self.register_buffer(f"b{i}_{j}", torch.as_tensor(b, dtype=torch.float32))
            self.plan.append(len(linears))
        self.register_buffer("head_weight", torch.as_tensor(head_weight, dtype=torch.float32))
        self.register_buffer("head_bias", torch.as_tensor(head_bias, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(scale, dtype=torch.float32))

    @staticmethod
    def of(model):
        """The inference form of a trained `Estimator` (in eval mode)."""
        layers = []
        with torch.no_grad():
            for layer in model.layers:
                linears = [layer.mlp] if isinstance(layer.mlp, torch.nn.Linear) else [layer.mlp[0], layer.mlp[2]]
                norm = layer.norm
                # As MaskedBatchNorm computes it: (h - mean) / sqrt(var + eps) * weight + bias.
                s = norm.weight / torch.sqrt(norm.running_var + norm.eps)
                folded = [(l.weight.T.clone(), l.bias.clone()) for l in linears]
                w, b = folded[-1]
                folded[-1] = (w * s, (b - norm.running_mean) * s + norm.bias)
                layers.append((1 + layer.eps, folded))
            return Inference(layers, model.head.weight.clone(), model.head.bias.clone(), model.scale.clone())

    def forward(self, x, adj, mask):
        m = mask.unsqueeze(-1)
        h = x
        for i, count in enumerate(self.plan):
            e = getattr(self, f"e{i}")
            w, b = getattr(self, f"w{i}_0"), getattr(self, f"b{i}_0")
            if w.shape[0] > w.shape[1]:
                z = rows(h, w)
                z = e * z + torch.bmm(adj, z) + b
            else:
                z = rows(e * h + torch.bmm(adj, h), w) + b
            for j in range(1, count):
                z = rows(torch.nn.functional.leaky_relu(z, 0.1), getattr(self, f"w{i}_{j}")) + getattr(self, f"b{i}_{j}")
            h = torch.nn.functional.leaky_relu(z, 0.1) * m
        total = h.sum(dim=1)
        mean = total / mask.sum(dim=1, keepdim=True).clamp(min=1.0)
        return (torch.cat([mean, total], dim=1) @ self.head_weight.T + self.head_bias).squeeze(-1) * self.scale


def metadata(world, robot):
    """What travels inside a model file: the schema version, the world and the robot."""
    return {"courtesy_schema_version": str(SCHEMA["version"]), "courtesy_world": world,
            "courtesy_robot": robot, "courtesy_features": str(len(SCHEMA["features"]))}


def rows(h, w):
    """h [B, N, in] times w [in, out] as one product of B x N rows (one matrix product for the
    whole batch, rather than one per graph)."""
    b, n, _ = h.shape
    return (h.reshape(b * n, w.shape[0]) @ w).reshape(b, n, w.shape[1])


def export(model, x, adj, mask, path, properties):
    """Writes `model` (an `Inference`) to `path` as ONNX with dynamic batch and node counts, and
    `properties` (`metadata(world, robot)`) in the file, so that a model made for another world,
    robot or schema is refused on load."""
    torch.onnx.export(
        model, (x, adj, mask), str(path), dynamo=True, external_data=False,
        input_names=["x", "adj", "mask"], output_names=["value"],
        dynamic_shapes={"x": {0: "batch", 1: "nodes"}, "adj": {0: "batch", 1: "nodes", 2: "nodes"},
                        "mask": {0: "batch", 1: "nodes"}})
    proto = onnx.load(str(path))
    for k, v in properties.items():
        proto.metadata_props.add(key=k, value=v)
    onnx.save(proto, str(path))


def evaluate(model, graphs, labels, size=256):
    model.eval()
    out = []
    with torch.no_grad():
        for i in range(0, len(graphs), size):
            out.append(model(*batch(graphs[i:i + size])))
    pred = torch.cat(out).numpy() if out else np.zeros(0, np.float32)
    return float(np.abs(pred - labels).mean()) if len(labels) else float("nan"), pred


def members(groups):
    """The indices of each group's states, groups in order of first appearance."""
    by = {}
    for i, g in enumerate(groups):
        by.setdefault(int(g), []).append(i)
    return list(by.values())


def rounded(x, digits):
    """`x` rounded, or None (JSON null) where there was nothing to measure (NaN)."""
    return None if np.isnan(x) else round(x, digits)


def pairs(groups):
    """Index pairs (i, j), i < j, of states in the same group."""
    out = [(a, b) for idx in members(groups) for k, a in enumerate(idx) for b in idx[k + 1:]]
    return np.array(out, dtype=np.int64).reshape(-1, 2)


def pair_figures(pred, labels, groups, min_gap=1.0):
    """Pair MAE over all pairs of a group, and the ranking accuracy over those whose labels
    differ by at least `min_gap` seconds (a tie in the estimates counts half); NaN if none."""
    p = pairs(groups)
    if len(p) == 0:
        return float("nan"), float("nan"), 0
    dy = labels[p[:, 0]] - labels[p[:, 1]]
    df = pred[p[:, 0]] - pred[p[:, 1]]
    pair_mae = float(np.abs(df - dy).mean())
    far = np.abs(dy) >= min_gap
    if not far.any():
        return pair_mae, float("nan"), 0
    agree = np.sign(df[far]) == np.sign(dy[far])
    tie = df[far] == 0
    return pair_mae, float((agree.sum() + 0.5 * tie.sum()) / far.sum()), int(far.sum())


def group_batches(groups, size, rng):
    """Batches of whole groups in random order, each of about `size` states."""
    by = members(groups)
    out, cur = [], []
    for k in rng.permutation(len(by)):
        cur += by[k]
        if len(cur) >= size:
            out.append(np.array(cur))
            cur = []
    if len(cur) >= 2:
        out.append(np.array(cur))
    return out


def pair_loss(pred, labels, groups):
    """Mean |(f_i - f_j) - (y_i - y_j)| over the pairs of a group in the batch (0 if none)."""
    p = pairs(groups)
    if len(p) == 0:
        return pred.sum() * 0.0
    a, b = torch.from_numpy(p[:, 0]), torch.from_numpy(p[:, 1])
    return ((pred[a] - pred[b]) - (labels[a] - labels[b])).abs().mean()


def onnx_session(path):
    """An onnxruntime session on the model file at `path`, one thread."""
    import onnxruntime
    opts = onnxruntime.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    return onnxruntime.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])


def onnx_predict(path, graphs, size=64):
    """What the model file at `path` gives for `graphs` (onnxruntime, one thread)."""
    session = onnx_session(path)
    out = []
    for i in range(0, len(graphs), size):
        x, adj, mask = batch(graphs[i:i + size])
        out.append(session.run(None, {"x": x.numpy(), "adj": adj.numpy(), "mask": mask.numpy()})[0])
    return np.concatenate(out) if out else np.zeros(0, np.float32)


def load_all(folder, world, robot):
    """Every datagen file of `robot` in `folder`, concatenated; the files' names and metadata."""
    folder = pathlib.Path(folder)
    paths = sorted(p for p in [folder / f"{world}-{robot}.safetensors", *folder.glob(f"{world}-{robot}-*.safetensors")]
                   if p.exists())
    if not paths:
        sys.exit(f"{folder}: no {world}-{robot}.safetensors: run `courtesy datagen --world {world} --robot {robot}`")
    graphs, labels, seeds, groups, metas = [], [], [], [], []
    for n, path in enumerate(paths):
        g, l, s, gr, meta = load(path)
        if meta.get("world") != world or meta.get("robot") != robot:
            sys.exit(f"{path}: holds {meta.get('world')}/{meta.get('robot')} states, not {world}/{robot}")
        graphs += g
        labels.append(l)
        seeds.append(s)
        # Group numbers are a file's own: keep the files' groups apart.
        groups.append(gr.astype(np.int64) + (n << 40))
        metas.append(meta)
    return graphs, np.concatenate(labels), np.concatenate(seeds), np.concatenate(groups), paths, metas


def train_robot(world, robot, args):
    graphs, labels, seeds, groups, paths, metas = load_all(args.data, world, robot)
    path = paths[0]
    if args.limit:
        graphs, labels, seeds, groups = graphs[: args.limit], labels[: args.limit], seeds[: args.limit], groups[: args.limit]
    split = seeds % 10
    pick = lambda idx: ([graphs[i] for i in idx], labels[idx], groups[idx])
    train_idx, val_idx, test_idx = (np.flatnonzero(split >= 2), np.flatnonzero(split == 1), np.flatnonzero(split == 0))
    if len(train_idx) == 0 or len(val_idx) == 0:
        sys.exit(f"{path}: too few worlds to split (need seeds ending in 1 and in 2-9)")
    (tg, tl, tgr), (vg, vl, vgr), (sg, sl, sgr) = pick(train_idx), pick(val_idx), pick(test_idx)
    # Without candidate groups there is no pair to fit: train exactly as on single states.
    w = args.pair_weight if len(pairs(tgr)) else 0.0

    def validation_loss(model):
        mae, pred = evaluate(model, vg, vl)
        if w == 0:
            return mae, mae
        pair_mae, _, _ = pair_figures(pred, vl, vgr)
        return mae + w * (0.0 if np.isnan(pair_mae) else pair_mae), mae
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    model = Estimator(graphs[0][0].shape[1], max(float(tl.mean()), 1e-3), args.mlp_layers)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    best, best_state, stale, epochs = float("inf"), None, 0, 0
    clock = time.time()
    for epoch in range(args.epochs):
        model.train()
        if w > 0:
            batches = group_batches(tgr, args.batch, rng)
        else:
            order = rng.permutation(len(tg))
            batches = [order[i:i + args.batch] for i in range(0, len(order), args.batch)]
        for idx in batches:
            if len(idx) < 2:
                continue
            x, adj, mask = batch([tg[j] for j in idx])
            pred, target = model(x, adj, mask), torch.from_numpy(tl[idx])
            loss = torch.nn.functional.l1_loss(pred, target)
            if w > 0:
                loss = loss + w * pair_loss(pred, target, tgr[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
        val_loss, val_mae = validation_loss(model)
        epochs = epoch + 1
        print(f"{world}/{robot}: epoch {epochs}: validation loss {val_loss:.2f} s (MAE {val_mae:.2f} s)", flush=True)
        if val_loss < best - 1e-4:
            best, best_state, stale = val_loss, {k: v.clone() for k, v in model.state_dict().items()}, 0
        else:
            stale += 1
            if stale >= args.patience:
                break
    seconds = time.time() - clock
    model.load_state_dict(best_state)
    model.eval()
    test_mae, test_pred = evaluate(model, sg, sl)
    _, val_pred = evaluate(model, vg, vl)
    best_val_mae = float(np.abs(val_pred - vl).mean())
    val_pair_mae, val_rank, _ = pair_figures(val_pred, vl, vgr)
    test_pair_mae, test_rank, test_pairs = pair_figures(test_pred, sl, sgr)
    # What a model that tells no candidate from another would score: |y_i - y_j| itself.
    no_difference, _, _ = pair_figures(np.zeros_like(sl), sl, sgr)
    baseline = None
    if args.baseline and len(sg):
        old = onnx_predict(pathlib.Path(args.baseline) / f"{robot}.onnx", sg)
        old_pair_mae, old_rank, _ = pair_figures(old, sl, sgr)
        baseline = {"models": str(args.baseline), "test_mae_s": round(float(np.abs(old - sl).mean()), 3),
                    "test_pair_mae_s": rounded(old_pair_mae, 3), "test_ranking_accuracy": rounded(old_rank, 4)}
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    x, adj, mask = batch(sg[:3] if len(sg) else vg[:3])
    export(Inference.of(model), x, adj, mask, out / f"{robot}.onnx", metadata(world, robot))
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
        "architecture": f"GIN {WIDTHS}, {args.mlp_layers}-layer MLP per layer, masked batch norm, leaky ReLU 0.1, "
                        "mean+sum pooling, linear head",
        "data": {"files": [p.name for p in paths], "states": len(graphs),
                 "datagen_seeds": [int(m["seed"]) for m in metas],
                 "worlds": int(len(np.unique(seeds))), "train": len(tg), "validation": len(vg), "test": len(sg),
                 "label_mean_s": float(labels.mean())},
        "training": {"seed": args.seed, "epochs": epochs, "batch": args.batch, "lr": args.lr,
                     "loss": "L1" if w == 0 else f"L1 + {w} x pair L1 within candidate groups",
                     "optimiser": "Adam", "seconds": round(seconds, 1), "torch": torch.__version__},
        "validation_mae_s": round(best_val_mae, 3),
        "validation_pair_mae_s": rounded(val_pair_mae, 3),
        "validation_ranking_accuracy": rounded(val_rank, 4),
        "test_mae_s": round(test_mae, 3),
        "test_pair_mae_s": rounded(test_pair_mae, 3),
        "test_ranking_accuracy": rounded(test_rank, 4),
        "test_ranked_pairs": test_pairs,
        "test_pair_mae_of_predicting_no_difference_s": rounded(no_difference, 3),
        "baseline_on_this_test_set": baseline,
        "test_mae_of_predicting_the_training_mean_s": round(float(np.abs(sl - tl.mean()).mean()), 3) if len(sl) else None,
    }
    (out / f"{robot}.json").write_text(json.dumps(info, indent=2) + "\n")
    print(f"{world}/{robot}: test MAE {test_mae:.2f} s (label mean {labels.mean():.1f} s), pair MAE "
          f"{test_pair_mae:.2f} s (no difference: {no_difference:.2f} s), ranking accuracy {test_rank:.3f} over {test_pairs} pairs; "
          f"{epochs} epochs in {seconds:.0f} s -> {out / (robot + '.onnx')}", flush=True)
    if baseline:
        print(f"{world}/{robot}: baseline {baseline['models']} on the same test states: MAE "
              f"{baseline['test_mae_s']:.2f} s, pair MAE {baseline['test_pair_mae_s']:.2f} s, ranking accuracy "
              f"{baseline['test_ranking_accuracy']:.3f}", flush=True)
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
    p.add_argument("--pair-weight", type=float, default=10.0,
                   help="weight of the loss on label differences within candidate groups (0: L1 alone; no effect on states without groups)")
    p.add_argument("--mlp-layers", type=int, default=1, choices=[1, 2],
                   help="linear maps in each GIN layer's MLP (2: with a leaky ReLU between, as in GIN proper)")
    p.add_argument("--baseline", default="", help="folder of models to score on the same test states")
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
