"""Can a student of a given size fit the expert's labels? A capacity probe on a DAgger stage's
aggregated samples (issue 36, docs/results/distil/legs.md; prints JSON)

    python tools/label_fit.py runs/distil-5/1-dagger-dense-8-shield/dagger.safetensors \\
        --sizes 64x128 128x256 --epochs 6 [--k-goals 8 --k-robots 7] [--out FILE]

The samples (prepared observations and the expert's classes, from the validation setting the stage
ran on) are split once, seeded, into a fitting part and a held-out tenth. For each ``WIDTHxHIDDEN``
a fresh fast any-N network (goal-token width, trunk width) is fitted by the DAgger stage's loss
(both heads' cross-entropy, Adam) and measured on the held-out part after every epoch: the loss,
each head's agreement with the expert, both heads at once, and both within one class of the
expert's (neighbouring classes are commands 1/8 of the range apart). A student whose held-out
agreement grows with its size was short of capacity; one whose fitting loss falls while the
held-out loss does not is short of samples; neither: the labels are not predictable from robot i's
own observation (what the expert knows and the student does not).
"""

from __future__ import annotations

import argparse
import json
import time

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)

from mrtanav.policies.fast_network import FastActorCritic, FastNetworkConfig
from mrtanav.train.dagger_run import labelled_samples
from mrtanav.utils.files import write_json


def size_of(text: str) -> tuple[int, int]:
    try:
        width, hidden = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"a size is WIDTHxHIDDEN (e.g. 64x128), got {text!r}") from None
    if not (2 <= width <= 1024 and 2 <= hidden <= 4096):
        raise argparse.ArgumentTypeError(f"width in [2, 1024] and hidden in [2, 4096], got {text!r}")
    return width, hidden


def scores(net: FastActorCritic, obs: dict[str, torch.Tensor], labels: torch.Tensor, batch: int = 8192) -> dict:
    """Held-out loss and agreements (module doc)."""
    loss, head, both, near = 0.0, torch.zeros(2), 0.0, 0.0
    with torch.no_grad():
        for s in range(0, len(labels), batch):
            lg = net.actor_logits({k: v[s:s + batch] for k, v in obs.items()})
            y = labels[s:s + batch]
            loss += float(F.cross_entropy(lg.reshape(-1, lg.shape[-1]), y.reshape(-1), reduction="sum")) / 2
            hit = lg.argmax(-1) == y
            head += hit.float().sum(0)
            both += float(hit.all(-1).float().sum())
            near += float(((lg.argmax(-1) - y).abs() <= 1).all(-1).float().sum())
    n = len(labels)
    return {"loss": round(loss / n, 4), "agree_linear": round(float(head[0]) / n, 4),
            "agree_angular": round(float(head[1]) / n, 4), "agree_both": round(both / n, 4),
            "within_one_class_both": round(near / n, 4)}


def probe(obs: dict[str, torch.Tensor], labels: torch.Tensor, width: int, hidden: int, epochs: int, k_goals: int,
          k_robots: int, seed: int = 0, lr: float = 1e-3, minibatch: int = 2048) -> dict:
    """One size fitted for ``epochs`` on nine tenths of the samples, scored on the rest after each."""
    gen = torch.Generator().manual_seed(seed)
    order = torch.randperm(len(labels), generator=gen)
    cut = len(labels) // 10
    held, fit = order[:cut], order[cut:]
    o_fit, y_fit = {k: v[fit] for k, v in obs.items()}, labels[fit]
    o_held, y_held = {k: v[held] for k, v in obs.items()}, labels[held]
    cfg = FastNetworkConfig(k_goals=k_goals, k_robots=k_robots, width=width, hidden=hidden)
    net = FastActorCritic(5, 360, 17, cfg, seed=seed)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    curve, t0 = [], time.perf_counter()
    for e in range(epochs):
        perm = torch.randperm(len(y_fit), generator=gen)
        total = 0.0
        for s in range(0, len(perm), minibatch):
            idx = perm[s:s + minibatch]
            lg = net.actor_logits({k: v[idx] for k, v in o_fit.items()})
            loss = F.cross_entropy(lg.reshape(-1, lg.shape[-1]), y_fit[idx].reshape(-1))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        curve.append({"epoch": e + 1, "fit_loss": round(total / len(perm), 4), **scores(net, o_held, y_held),
                      "wall_s": round(time.perf_counter() - t0, 1)})
    return {"width": width, "hidden": hidden, "parameters": sum(p.numel() for p in net.parameters()) // 2,
            "fit_samples": len(y_fit), "held_out_samples": len(y_held), "curve": curve}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("samples", help="a DAgger stage's dagger.safetensors")
    p.add_argument("--sizes", nargs="+", type=size_of, default=[(64, 128), (128, 256)])
    p.add_argument("--epochs", type=int, default=6)
    p.add_argument("--k-goals", type=int, default=8)
    p.add_argument("--k-robots", type=int, default=7)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", help="also write the JSON here")
    a = p.parse_args()
    if not 1 <= a.epochs <= 1000:
        p.error(f"--epochs must be in [1, 1000], got {a.epochs}")
    torch.set_num_threads(a.threads)
    obs, labels = labelled_samples(a.samples)
    rows = []
    for width, hidden in a.sizes:
        rows.append(probe(obs, labels, width, hidden, a.epochs, a.k_goals, a.k_robots, a.seed))
        print(json.dumps(rows[-1]["curve"][-1] | {"width": width, "hidden": hidden}), flush=True)
    out = {"tool": "label_fit", "samples": a.samples, "epochs": a.epochs, "seed": a.seed, "rows": rows}
    print(json.dumps(out, indent=2))
    if a.out:
        write_json(a.out, out)


if __name__ == "__main__":
    main()
