#!/usr/bin/env python3
"""Writes the probes of a solved site case as a CSV in windborne's wind frame, normalised by
the case's U_ref (its case.json), for the crate's comparison with its analytic building flow
(`cargo run --release --example street_cfd`).

    street_probes.py CASE_DIR PROBES_JSON OUT_CSV [--dir START=0] [--last N=100]

PROBES_JSON holds the probe points in the wind frame (x, y, z) and a label per point, in the
order of the case's system/probeLocations. The probes' values (postProcessing/probes/0/U and
k, written every 10 iterations) are averaged over the last 100 iterations, since a steady
RANS around bluff bodies oscillates rather than converges (the Kordi cases' iteration
averaging, done here on the probes); the largest and the median change of |U| between the
first and the last of them are printed and written in the header. A case continued with
average_case.sh writes its probes under postProcessing/probes/<its start iteration>: `--dir
600 --last 400` averages those 400 iterations, and the header then also gives the change of
the mean between the two halves of the window (how far the average itself has settled). Columns: region, a, b, c
(the label's numbers), x, y, z (m), u, v, w (/U_ref; v up), k (/U_ref²).
"""
import argparse
import json
import re
import sys


def rows(path, last):
    """The written rows of the last `last` iterations."""
    with open(path) as f:
        rs = [ln for ln in f if ln.strip() and not ln.startswith("#")]
    end = float(rs[-1].split()[0])
    return [r for r in rs if float(r.split()[0]) > end - last]


def vectors(row):
    return [tuple(float(x) for x in m.split()) for m in re.findall(r"\(([^)]*)\)", row)]


def main():
    ap = argparse.ArgumentParser(description="the probes of a solved site case as a CSV")
    ap.add_argument("case")
    ap.add_argument("probes")
    ap.add_argument("out")
    ap.add_argument("--dir", default="0", help="postProcessing/probes/<dir> (the run's start iteration)")
    ap.add_argument("--last", type=int, default=100, help="the iterations averaged, counted back from the last")
    a = ap.parse_args()
    case, probes, out = a.case, a.probes, a.out
    with open(f"{case}/case.json") as f:
        u_ref = json.load(f)["U_ref"]
    with open(probes) as f:
        spec = json.load(f)
    urows = rows(f"{case}/postProcessing/probes/{a.dir}/U", a.last)
    krows = rows(f"{case}/postProcessing/probes/{a.dir}/k", a.last)
    series = [vectors(r) for r in urows]
    n = len(series)
    vecs = [tuple(sum(s[i][c] for s in series) / n for c in range(3)) for i in range(len(series[0]))]
    ks = [sum(float(r.split()[1 + i]) for r in krows) / len(krows) for i in range(len(series[0]))]
    if len(vecs) != len(spec["points"]) or len(ks) != len(spec["points"]):
        raise SystemExit(f"{len(vecs)} probes of U, {len(ks)} of k, {len(spec['points'])} points")
    mag = lambda v: sum(c * c for c in v) ** 0.5  # noqa: E731
    change = sorted(abs(mag(a) - mag(b)) / max(mag(b), 1e-9) for a, b in zip(series[-1], series[0]))
    iterations = f"{urows[0].split()[0]}-{urows[-1].split()[0]}"
    halves = ""
    if a.last != 100:
        # the mean of each half of the window, and how far they differ (per probe, in U_ref)
        h = n // 2
        first = [tuple(sum(s[i][c] for s in series[:h]) / h for c in range(3)) for i in range(len(vecs))]
        second = [tuple(sum(s[i][c] for s in series[h:]) / (n - h) for c in range(3)) for i in range(len(vecs))]
        d = sorted(mag(tuple(x - y for x, y in zip(p, q))) / u_ref for p, q in zip(first, second))
        halves = f"; the two halves' means differ by {d[len(d) // 2]:.3f} U_ref (median) and {d[-1]:.3f} U_ref (largest)"
    with open(out, "w") as f:
        f.write(f"# probes of {case}, mean over iterations {iterations} ({n} samples), normalised by U_ref = {u_ref} m/s; "
                f"|U| changed by {100 * change[len(change) // 2]:.1f} % (median) and {100 * change[-1]:.1f} % (largest) between the first and the last{halves}\n")
        f.write("region,a,b,c,x,y,z,u,v,w,k\n")
        for (x, y, z), label, (ux, uy, uz), k in zip(spec["points"], spec["labels"], vecs, ks):
            # OpenFOAM (X, Y, Z) = (x, -z, y): u = U_X, v (up) = U_Z, w = -U_Y
            f.write(",".join(str(v) for v in [*label, x, y, z, ux / u_ref, uz / u_ref, -uy / u_ref, k / u_ref**2]) + "\n")
    print(f"wrote {out}: {len(vecs)} probes, mean of iterations {iterations}; |U| change median "
          f"{100 * change[len(change) // 2]:.1f} %, largest {100 * change[-1]:.1f} %{halves}")


if __name__ == "__main__":
    main()
