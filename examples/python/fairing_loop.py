"""A fairing loop as a user writes it (docs/API.md): Willmore fairing of a cage with a callback
that records the energies at every iteration (and could stop the solve by returning False),
then a plot of the energy against the iteration.
Usage: fairing_loop.py [MESH] [-o PNG] [--max-iter N]"""
import argparse
import pathlib

import numpy as np

import subdiv

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh", nargs="?", default=str(ROOT / "models" / "genus2.obj"))
    ap.add_argument("-o", "--output", default="fairing_loop.png")
    ap.add_argument("--max-iter", type=int, default=60)
    args = ap.parse_args()
    mesh = subdiv.read_mesh(args.mesh)
    history = []

    def record(iteration, energies):
        history.append((iteration, energies["willmore"], energies["total"]))
        return True  # False would stop the solve here

    faired, report = subdiv.optimize(mesh, energy={"willmore": 1.0}, max_iter=args.max_iter, callback=record)
    before, after = report["energies_before"]["willmore"], report["energies_after"]["willmore"]
    print(f"{report['status']} after {report['iterations']} iterations: Willmore {before:.6g} -> {after:.6g} "
          f"(integrate); {len(history)} callbacks")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    it, w, _ = np.array(history).T
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.plot(it, w, "o-", ms=3, label="Willmore on the solver's quadrature (callback)")
    ax.axhline(after, color="k", ls="--", lw=0.8, label=f"after, subdiv.integrate: {after:.5g}")
    ax.axhline(8 * np.pi, color="C2", ls=":", lw=0.8, label="8 pi (the genus-2 minimum lies below it)")
    ax.set_xlabel("iteration")
    ax.set_ylabel("int H^2 dA")
    ax.set_title(f"Willmore fairing of {pathlib.Path(args.mesh).name}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print("wrote", args.output)
    assert after < before and len(history) >= 1


if __name__ == "__main__":
    main()
