#!/usr/bin/env python3
"""Makes larger or smaller P3 dense beds from a peers' .xyr bed, for claydem's cost-vs-N study.

   python3 bench/tile_xyr.py IN.xyr OUT.xyr --copies K     # K copies side by side (x + k W)
   python3 bench/tile_xyr.py IN.xyr OUT.xyr --keep F       # the discs with x + r <= F W

The peers ship settled beds of 10,000 and 100,000 discs only (p3_N10000.xyr, p3_N100000.xyr).
A bed of 4 x 100,000 discs is the 100k bed four times side by side: each copy lies within
[0, W] (it was settled between walls at x = 0 and x = W), so the copies touch at the seams
without overlapping and the box becomes 4 W wide (walls x = 0 and x = 4 W). A bed of about
50,000 discs keeps the discs of the 100k bed that lie wholly left of x = W/2 (the right
wall moves to W/2). Same disc sizes, same packing, same contacts per disc away from the
seams: the work per particle-step stays that of P3, only N changes.
"""
import argparse


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("src")
    ap.add_argument("dst")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--copies", type=int)
    g.add_argument("--keep", type=float)
    a = ap.parse_args()
    with open(a.src) as f:
        head = f.readline().split()
        rows = [tuple(float(v) for v in line.split()) for line in f if line.strip()]
    # '# p3 N <N> W <W> H <H> rho <rho>'
    kv = dict(zip(head[2::2], head[3::2]))
    W = float(kv["W"])
    if a.copies is not None:
        if a.copies < 1:
            raise SystemExit("--copies must be >= 1")
        out = [(x + k * W, y, r) for k in range(a.copies) for (x, y, r) in rows]
        W2 = a.copies * W
    else:
        if not 0.0 < a.keep <= 1.0:
            raise SystemExit("--keep must be in (0, 1]")
        W2 = a.keep * W
        out = [(x, y, r) for (x, y, r) in rows if x + r <= W2]
    kv["N"] = str(len(out))
    kv["W"] = repr(W2)
    with open(a.dst, "w") as f:
        f.write("# %s %s\n" % (head[1], " ".join("%s %s" % (k, kv[k]) for k in head[2::2])))
        for x, y, r in out:
            f.write("%r %r %r\n" % (x, y, r))
    print("%s: %d discs, W %.6g m" % (a.dst, len(out), W2))


if __name__ == "__main__":
    main()
