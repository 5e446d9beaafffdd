"""Re-exports trained models in the inference form (`train.py`'s `Inference`), without training.

    python models/train/reexport.py models/restaurant models/home

reads each `<dir>/<robot>.onnx` exported before the form existed (training form: batch norms as
their own operations, every layer's adjacency product before its weights), folds the norms into
the weights and reorders the narrowing layers, writes the model back in place with its metadata,
and checks that onnxruntime gives the new file's outputs within 1e-4 s + 1e-5 of the value of the
PyTorch outputs in `<robot>.parity.json` (the fixture `courtesy model` checks tract against) and
of the old file's. The `.parity.json` and `.json` files stay as they are: the model's function is
unchanged.
"""

import argparse
import json
import pathlib
import sys

import numpy as np
import onnx
import torch
from onnx import numpy_helper

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import train  # noqa: E402


def weights_of_training_form(proto):
    """The `Inference` weights of a model in the training form, read from its graph."""
    init = {t.name: numpy_helper.to_array(t).copy() for t in proto.graph.initializer}
    nodes = list(proto.graph.node)
    consumer = {}
    for n in nodes:
        for i in n.input:
            consumer.setdefault(i, []).append(n)
    producer = {o: n for n in nodes for o in n.output}

    def only(name, op):
        found = [n for n in consumer.get(name, []) if n.op_type == op]
        if len(found) != 1:
            sys.exit(f"not the training form: {len(found)} {op} nodes read {name}")
        return found[0]

    layers = []
    i = 0
    while f"layers.{i}.mlp.bias" in init:
        bias_add = only(f"layers.{i}.mlp.bias", "Add")
        matmul = producer[bias_add.input[0]]
        w = init[matmul.input[1]]
        aggregate = producer[matmul.input[0]]  # (1 + eps) h + A h
        scaled = next(producer[x] for x in aggregate.input if producer[x].op_type == "Mul")
        one_plus_eps = init[scaled.input[0]]
        sub = only(bias_add.output[0], "Sub")
        div = only(sub.output[0], "Div")
        mean, sqrt = init[sub.input[1]], init[div.input[1]]
        gamma, beta = init[f"layers.{i}.norm.weight"], init[f"layers.{i}.norm.bias"]
        s = gamma / sqrt
        layers.append((one_plus_eps, [(w * s, (init[f"layers.{i}.mlp.bias"] - mean) * s + beta)]))
        i += 1
    if not layers or "head.weight" not in init:
        sys.exit("not a model in the training form (no layers.0.mlp.bias, or no head)")
    return train.Inference(layers, init["head.weight"], init["head.bias"], init["scale"])


def outputs(path, x, adj, mask):
    """onnxruntime's outputs of the model file at `path` for one padded batch."""
    return train.onnx_session(path).run(None, {"x": x, "adj": adj, "mask": mask})[0]


def reexport(path):
    proto = onnx.load(str(path))
    meta = {p.key: p.value for p in proto.metadata_props}
    model = weights_of_training_form(proto)
    fixture = json.loads(path.with_suffix(".parity.json").read_text())
    b, n, f = fixture["shape"]
    x = np.asarray(fixture["x"], np.float32).reshape(b, n, f)
    adj = np.asarray(fixture["adj"], np.float32).reshape(b, n, n)
    mask = np.asarray(fixture["mask"], np.float32).reshape(b, n)
    expected = np.asarray(fixture["value"], np.float32)
    before = outputs(path, x, adj, mask)
    tmp = path.with_suffix(".inference.onnx")
    train.export(model, *(torch.from_numpy(a) for a in (x, adj, mask)), tmp, meta)
    after = outputs(tmp, x, adj, mask)
    for name, ref in (("PyTorch's parity outputs", expected), ("the old file's outputs", before)):
        if not np.all(np.abs(after - ref) <= 1e-4 + 1e-5 * np.abs(ref)):
            tmp.unlink()
            sys.exit(f"{path}: the inference form gives {after.tolist()}, not {name} {ref.tolist()}")
    tmp.replace(path)
    drift = float(np.abs(after - expected).max())
    print(f"{path}: re-exported in the inference form; onnxruntime within {drift:.2e} s of PyTorch's parity outputs")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dirs", nargs="+", help="folders of <robot>.onnx with their .parity.json")
    args = p.parse_args()
    torch.set_num_threads(1)
    for d in args.dirs:
        for path in sorted(pathlib.Path(d).glob("*.onnx")):
            reexport(path)


if __name__ == "__main__":
    main()
