"""onnxruntime's throughput on a learned estimator, on the batch `courtesy model --throughput` uses.

    python models/train/throughput.py models/restaurant/cook.onnx --batch 12

The batch is `batch` copies of the first graph of the model's parity fixture (`<model>.parity.json`,
padded as the planner pads), run on one thread (tract runs on one), three warm-up calls, then calls
for `--seconds`. Prints the same line as the Rust side, so the two can be set side by side.
"""

import argparse
import json
import pathlib
import time

import numpy as np
import onnxruntime as ort


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model")
    p.add_argument("--batch", type=int, default=12)
    p.add_argument("--seconds", type=float, default=2.0)
    args = p.parse_args()
    model = pathlib.Path(args.model)
    fixture = json.loads(model.with_suffix(".parity.json").read_text())
    b, n, f = fixture["shape"]
    x = np.asarray(fixture["x"], np.float32).reshape(b, n, f)[:1]
    adj = np.asarray(fixture["adj"], np.float32).reshape(b, n, n)[:1]
    mask = np.asarray(fixture["mask"], np.float32).reshape(b, n)[:1]
    feeds = {"x": np.repeat(x, args.batch, 0), "adj": np.repeat(adj, args.batch, 0),
             "mask": np.repeat(mask, args.batch, 0)}
    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    options.inter_op_num_threads = 1
    session = ort.InferenceSession(str(model), options, providers=["CPUExecutionProvider"])
    for _ in range(3):
        session.run(None, feeds)
    calls, clock = 0, time.perf_counter()
    while time.perf_counter() - clock < args.seconds or calls < 5:
        session.run(None, feeds)
        calls += 1
    per_call = (time.perf_counter() - clock) / calls
    print(f"throughput (onnxruntime {ort.__version__}): batch {args.batch} of {n} nodes, {calls} calls, "
          f"{per_call * 1e3:.3f} ms per call, {args.batch / per_call:.0f} graphs/s")


if __name__ == "__main__":
    main()
