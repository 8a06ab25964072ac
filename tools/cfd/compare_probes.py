#!/usr/bin/env python3
"""Compares probe files of the computed street (street_probes.py's CSVs, the same probe
points), region by region: the mean u and v (/U_ref; u along the wind, v up) of each file and
the RMS of the velocity difference against the first file. For the street's mesh study and
its iteration averaging (tools/cfd/README.md).

    compare_probes.py NAME=FILE NAME=FILE [NAME=FILE ...]
"""
import sys


def read(path):
    rows = []
    with open(path) as f:
        for ln in f:
            if ln.startswith("#") or ln.startswith("region"):
                continue
            r = ln.strip().split(",")
            rows.append((r[0], tuple(float(x) for x in r[7:10])))
    return rows


def main():
    named = [a.split("=", 1) for a in sys.argv[1:]]
    if len(named) < 2 or any(len(n) != 2 for n in named):
        raise SystemExit(__doc__)
    files = [(n, read(p)) for n, p in named]
    base = files[0][1]
    for n, rows in files[1:]:
        if [r[0] for r in rows] != [r[0] for r in base]:
            raise SystemExit(f"{n}: not the same probes as {files[0][0]}")
    head = " | ".join(f"{n} u | {n} v" for n, _ in files)
    rms = " | ".join(f"RMS ΔU {n} − {files[0][0]}" for n, _ in files[1:])
    print(f"| region (probes) | {head} | {rms} |")
    print("|---" * (1 + 2 * len(files) + len(files) - 1) + "|")
    for region in dict.fromkeys(r[0] for r in base):
        idx = [i for i, r in enumerate(base) if r[0] == region]
        cells = []
        for _, rows in files:
            u = sum(rows[i][1][0] for i in idx) / len(idx)
            v = sum(rows[i][1][1] for i in idx) / len(idx)
            cells.append(f"{u:.3f} | {v:+.3f}")
        diffs = []
        for _, rows in files[1:]:
            d2 = sum(sum((a - b) ** 2 for a, b in zip(rows[i][1], base[i][1])) for i in idx) / len(idx)
            diffs.append(f"{d2 ** 0.5:.3f}")
        print(f"| {region} ({len(idx)}) | {' | '.join(cells)} | {' | '.join(diffs)} |")


if __name__ == "__main__":
    main()
