#!/usr/bin/env python3
"""Exports solved Kordi cases into windborne gridded-field files and check tables.

    export.py --work target/cfd --out data/cfd

For every solved case `kordi_<deg>_base` it samples U, k and epsilon (cellPoint interpolation)
on a rectilinear grid in windborne's frame (x = X, y = Z, z = -Y of OpenFOAM), normalises them
by the undisturbed inlet speed at the mean roof height (U_ref = 10 m/s at 6.76 m; k by U_ref^2,
epsilon by U_ref^3 per metre), sets nodes inside the building to zero, and writes
`kordi_<deg>.wbg.gz` (windborne binary grid, 16-bit quantised, gzip; format in
src/wind/grid_io.rs). It also writes `checks.md`: convergence, mesh sensitivity (base against
coarse at 0 deg), roof and wall pressure coefficients, and the centre-line reattachment length.
Only the Python standard library is used.
"""
import argparse
import glob
import gzip
import math
import os
import re
import struct
import subprocess

import make_case as mc

U_REF = mc.U_REF


def axis(parts):
    out = []
    for lo, hi, step in parts:
        n = int(round((hi - lo) / step))
        for i in range(n + 1):
            v = round(lo + i * step, 6)
            if not out or v > out[-1] + 1e-9:
                out.append(v)
    return out


# windborne frame, m: fine (0.8 m, 0.45 m vertically) around the building and release point
GRID_X = axis([(-12.0, -8.0, 2.0), (-7.0, -6.0, 1.0), (-6.0, 10.0, 0.8), (11.0, 20.0, 1.0), (22.0, 70.0, 2.0)])
GRID_Y = axis([(0.0, 1.5, 0.5), (2.0, 11.0, 0.45), (12.0, 16.0, 1.0), (18.0, 20.0, 2.0), (23.0, 26.0, 3.0)])
GRID_Z = axis([(-24.0, -16.0, 4.0), (-13.0, -11.0, 2.0), (-9.5, -8.5, 1.0), (-8.5, 10.5, 0.8), (11.5, 17.5, 1.5), (20.0, 35.0, 2.5)])


def env():
    e = dict(os.environ)
    e.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    return e


def inside_building(theta, x, y, z):
    """Whether windborne point (x, y, z) is inside the building turned for direction theta."""
    a = -math.radians(theta)
    c, s = math.cos(a), math.sin(a)
    # local coordinates: inverse of R_y(a)
    u = x * c - z * s
    w = x * s + z * c
    hw, hl = 0.5 * mc.WIDTH, 0.5 * mc.LENGTH
    if abs(u) > hw or abs(w) > hl or y < 0:
        return False
    roof = mc.H_EAVE + (mc.H_RIDGE - mc.H_EAVE) * (1.0 - abs(u) / hw)
    return y < roof


def latest_time(case):
    return sorted((d for d in os.listdir(case) if re.fullmatch(r"[0-9.]+", d)), key=float)[-1]


def pressure_name(case):
    """`pMean` when the case's latest time has an iteration mean of p, else `p`."""
    return "pMean" if os.path.exists(f"{case}/{latest_time(case)}/pMean") else "p"


def write_sample_dict(case, theta, fields):
    """`fields`: the grid's U, k, epsilon names, then the surface pressure's name."""
    pts = []
    for x in GRID_X:
        for y in GRID_Y:
            for z in GRID_Z:
                pts.append("(%.6f %.6f %.6f)" % (x, -z, max(y, 1e-3)))
    with open(f"{case}/system/gridPoints", "w") as f:
        f.write("gridPoints\n(\n" + "\n".join(pts) + "\n);\n")
    mc.write(f"{case}/system/sampleGrid", "dictionary", "sampleGrid", f"""functions
{{
    gridSample
    {{
        type            sets;
        libs            (sampling);
        interpolationScheme cellPoint;
        setFormat       raw;
        fields          ({' '.join(fields[:-1])});
        #include        "gridPoints"
        sets
        (
            grid {{ type cloud; axis xyz; points $gridPoints; }}
        );
    }}
    buildingPressure
    {{
        type            surfaces;
        libs            (sampling);
        interpolationScheme cell;
        surfaceFormat   raw;
        fields          ({fields[-1]});
        surfaces
        (
            building {{ type patch; patches (building); interpolate false; }}
        );
    }}
}}
""")


def read_columns(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return rows


def sample(case, theta):
    # an averaged case (average_case.sh) is sampled in its iteration means
    suffix = "Mean" if os.path.exists(f"{case}/averaged.txt") else ""
    names = [f"U{suffix}", f"k{suffix}", f"epsilon{suffix}"]
    # the surface pressure: its iteration mean where the averaging included p
    p_name = pressure_name(case)
    write_sample_dict(case, theta, names + [p_name])
    subprocess.run(["postProcess", "-dict", "system/sampleGrid", "-latestTime", "-fields", "(" + " ".join(names + [p_name]) + ")"], cwd=case, env=env(),
                   check=True, stdout=open(f"{case}/log.sampleGrid", "w"), stderr=subprocess.STDOUT)
    times = sorted(glob.glob(f"{case}/postProcessing/gridSample/*"), key=lambda p: float(os.path.basename(p)))
    d = times[-1]
    key = lambda x, y, z: (round(x, 3), round(y, 3), round(z, 3))
    vel, sca = {}, {}
    for r in read_columns(f"{d}/grid_U{suffix}.xy"):
        vel[key(*r[:3])] = r[3:6]
    scal_files = [p for p in glob.glob(f"{d}/grid_*.xy") if not p.endswith(f"grid_U{suffix}.xy")]
    assert len(scal_files) == 1, scal_files
    names = os.path.basename(scal_files[0])[len("grid_"):-3].split("_")
    for r in read_columns(scal_files[0]):
        sca[key(*r[:3])] = dict(zip(names, r[3:]))
    n = len(GRID_X) * len(GRID_Y) * len(GRID_Z)
    u, v, w, k, e = ([0.0] * n for _ in range(5))
    missing_outside = 0
    idx = 0
    for x in GRID_X:
        for y in GRID_Y:
            for z in GRID_Z:
                kk = key(x, -z, max(y, 1e-3))
                if inside_building(theta, x, y, z):
                    pass  # no air: zero
                elif kk in vel and kk in sca:
                    U = vel[kk]
                    u[idx], v[idx], w[idx] = U[0] / U_REF, U[2] / U_REF, -U[1] / U_REF
                    k[idx] = sca[kk][f"k{suffix}"] / U_REF ** 2
                    e[idx] = sca[kk][f"epsilon{suffix}"] / U_REF ** 3
                else:
                    missing_outside += 1
                idx += 1
    return (u, v, w, k, e), missing_outside


def write_grid(path, channels):
    out = bytearray(b"WBGRID\0\x01")
    out += struct.pack("<5I", len(GRID_X), len(GRID_Y), len(GRID_Z), len(channels), 2)
    for a in (GRID_X, GRID_Y, GRID_Z):
        out += struct.pack("<%dd" % len(a), *a)
    scales = []
    for c in channels:
        lo, hi = min(c), max(c)
        step = (hi - lo) / 65535.0
        scales.append((lo, step))
        out += struct.pack("<2d", lo, step)
    for c, (lo, step) in zip(channels, scales):
        q = [0 if step == 0 else max(0, min(65535, int(round((x - lo) / step)))) for x in c]
        out += struct.pack("<%dH" % len(q), *q)
    # mtime 0: the same fields give the same bytes
    with gzip.GzipFile(path, "wb", compresslevel=9, mtime=0) as f:
        f.write(bytes(out))


def probe_rows(case, field):
    """The rows (time, then the values of every probe) of the latest `probes` output of `field`
    (a case continued by average_case.sh has a second, later one)."""
    files = sorted(glob.glob(f"{case}/postProcessing/probes/*/{field}"), key=lambda p: float(p.split("/")[-2]))
    if not files:
        return []
    return [[float(v) for v in re.findall(r"[-0-9.e+]+", l)] for l in open(files[-1]) if not l.startswith("#")]


def vector_norm(row, probe):
    """|U| of probe number `probe` in a row of a vector probe file."""
    return math.sqrt(sum(x * x for x in row[1 + 3 * probe:4 + 3 * probe]))


def convergence(case):
    logs = [f"{case}/log.simpleFoam", f"{case}/log.simpleFoam.average"]
    log = "".join(open(l).read() for l in logs if os.path.exists(l))
    its = re.findall(r"^Time = (\d+)", log, re.M)
    res = {}
    for f in ("Ux", "Uy", "Uz", "p", "k", "epsilon"):
        m = re.findall(rf"Solving for {f}, Initial residual = ([0-9.e+-]+)", log)
        if m:
            res[f] = float(m[-1])
    converged = "SIMPLE solution converged" in log
    # change of |U| at the release-point probe over the last 100 iterations (written every 10)
    rows = probe_rows(case, "U")
    change = float("nan")
    if len(rows) > 11:
        a, b = vector_norm(rows[-11], 0), vector_norm(rows[-1], 0)
        change = abs(b - a) / max(abs(b), 1e-9)
    return int(its[-1]) if its else 0, res, converged, change


def surface_cp(case, theta):
    """(zone, u, w, Cp) of every building face, in the building's axes (u across the ridge,
    w along it, m); p (its iteration mean in an averaged case) relative to the upstream probe
    at roof height (averaged over the same iterations in an averaged case)."""
    rows = probe_rows(case, "p")
    if not rows:
        return []
    mean_name = pressure_name(case)
    if mean_name == "pMean":
        first = int(open(f"{case}/averaged.txt").read().split()[2].split("-")[0])
        window = [r for r in rows if r[0] > first]
        p_ref = sum(r[5] for r in window) / len(window)  # fifth probe: (-30, 0, 6.76) upstream
    else:
        p_ref = rows[-1][5]
    files = [f for f in glob.glob(f"{case}/postProcessing/buildingPressure/*/*building.raw")
             if os.path.basename(f) in (f"{mean_name}_building.raw", "building.raw")]
    if not files:
        return []
    latest = sorted(files, key=lambda f: float(f.split("/")[-2]))[-1]
    a = -math.radians(theta)
    c, s = math.cos(a), math.sin(a)
    out = []
    hw, hl = 0.5 * mc.WIDTH, 0.5 * mc.LENGTH
    for r in read_columns(latest):
        X, Y, Z, p = r[0], r[1], r[2], r[3]
        x, y, z = X, Z, -Y
        u = x * c - z * s
        w = x * s + z * c
        cp = (p - p_ref) / (0.5 * U_REF ** 2)
        if y < 0.05:
            continue
        if abs(abs(u) - hw) < 0.05 and y <= mc.H_EAVE + 0.05:
            zone = "windward wall" if u < 0 else "leeward wall"
        elif abs(abs(w) - hl) < 0.05:
            zone = "gable walls"
        elif y > mc.H_EAVE - 0.05:
            zone = "windward roof" if u < 0 else "leeward roof"
        else:
            continue
        out.append((zone, u, w, cp))
    return out


def pressure_zones(case, theta):
    """Mean and minimum Cp and face count per building zone."""
    zones = {}
    for zone, _, _, cp in surface_cp(case, theta):
        zones.setdefault(zone, []).append(cp)
    return {k: (sum(v) / len(v), min(v), len(v)) for k, v in zones.items()}


# roof pressure map nodes, building axes (m): 19 across the ridge, 21 along it, edges included
ROOF_U = [round(-0.5 * mc.WIDTH + i * mc.WIDTH / 18, 6) for i in range(19)]
ROOF_W = [round(-0.5 * mc.LENGTH + j * mc.LENGTH / 20, 6) for j in range(21)]
ROOF_SIGMA = 0.35  # m, Gaussian weight of the face centres around a node


def write_roof_map(path, case, theta):
    """The roof's Cp on the ROOF_U × ROOF_W nodes (windborne's RoofPressureMap CSV): at each
    node the Gaussian-weighted (σ = 0.35 m, cut off at 3σ) mean of the roof faces on its side
    of the ridge (both sides on the ridge line)."""
    faces = [(u, w, cp) for zone, u, w, cp in surface_cp(case, theta) if zone.endswith("roof")]
    lines = [f"# Kordi building roof: external Cp = (p - p_inf)/(0.5 U_ref^2), U_ref = {U_REF} m/s at 6.76 m,",
             f"# from OpenFOAM case {os.path.basename(case)} (tools/cfd/export.py); building axes: u across the ridge",
             f"# (u < 0 faces the wind at 0 deg), w along it, m; {len(faces)} roof faces, Gaussian sigma {ROOF_SIGMA} m",
             "u,w,cp"]
    for u in ROOF_U:
        for w in ROOF_W:
            num = den = 0.0
            for fu, fw, cp in faces:
                if u != 0 and fu * u < 0:
                    continue
                d2 = (fu - u) ** 2 + (fw - w) ** 2
                if d2 > 9 * ROOF_SIGMA ** 2:
                    continue
                wt = math.exp(-0.5 * d2 / ROOF_SIGMA ** 2)
                num += wt * cp
                den += wt
            if den == 0:
                raise SystemExit(f"{case}: no roof face near node ({u}, {w})")
            lines.append(f"{u:.4f},{w:.4f},{num / den:.4f}")
    open(path, "w").write("\n".join(lines) + "\n")


def reattachment(channels):
    """Centre line z = 0 (nearest), y = 0.5 m: first x behind the building where u turns >= 0."""
    u = channels[0]
    ny, nz = len(GRID_Y), len(GRID_Z)
    j = min(range(ny), key=lambda j: abs(GRID_Y[j] - 0.5))
    kz = min(range(nz), key=lambda k: abs(GRID_Z[k]))
    prev = None
    seen_negative = False
    for i, x in enumerate(GRID_X):
        if x <= 0.5 * mc.WIDTH:
            continue
        val = u[(i * ny + j) * nz + kz]
        if val < 0:
            seen_negative = True
        if seen_negative and val >= 0 and prev is not None and prev[1] < 0:
            x0, u0 = prev
            return x0 + (x - x0) * (-u0) / (val - u0)
        prev = (x, val)
    return float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work")
    ap.add_argument("--out")
    ap.add_argument("--check", help="exit 1 when CASE's release-point |U| moved by more than 1 %% over its last 100 iterations")
    a = ap.parse_args()
    if a.check:
        _, _, _, change = convergence(a.check)
        print(f"{a.check}: release-point |U| changed by {100 * change:.2f} % over the last 100 iterations")
        raise SystemExit(0 if change <= 0.01 else 1)
    os.makedirs(a.out, exist_ok=True)
    lines = ["# CFD checks (generated by tools/cfd/export.py)", ""]
    lines += ["## Convergence", "", "| case | cells | iterations | converged (residualControl) | final initial residuals p, Ux, k, ε | Δ|U| at release probe over last 100 iterations |", "|---|---|---|---|---|---|"]
    sampled = {}
    for case in sorted(glob.glob(f"{a.work}/kordi_*_*")):
        if not os.path.isdir(case) or not os.path.exists(f"{case}/run_summary.txt"):
            continue  # not solved (yet)
        name = os.path.basename(case)
        _, deg, mesh = name.split("_")
        theta = float(deg)
        cells = re.findall(r"cells:\s+(\d+)", open(f"{case}/log.checkMesh").read())[0]
        its, res, conv, change = convergence(case)
        if os.path.exists(f"{case}/averaged.txt"):
            conv_note = open(f"{case}/averaged.txt").read().strip()
            name_shown = f"{name} (exported: means of {conv_note.split(' in ')[0].replace('averaged ', '')})"
        else:
            name_shown = name
        lines.append(f"| {name_shown} | {cells} | {its} | {'yes' if conv else 'no'} | "
                     f"{res.get('p', float('nan')):.1e}, {res.get('Ux', float('nan')):.1e}, {res.get('k', float('nan')):.1e}, {res.get('epsilon', float('nan')):.1e} | {100 * change:.2f} % |")
        ch, missing = sample(case, theta)
        sampled[name] = (theta, ch, missing)
        if mesh == "base":
            write_grid(f"{a.out}/kordi_{deg}.wbg.gz", ch)
            write_roof_map(f"{a.out}/kordi_{deg}_roof_cp.csv", case, theta)
    lines += ["", "## Mesh sensitivity (0°, base against coarse mesh)", ""]
    if "kordi_0_base" in sampled and "kordi_0_coarse" in sampled:
        b, c = sampled["kordi_0_base"][1], sampled["kordi_0_coarse"][1]
        ny, nz = len(GRID_Y), len(GRID_Z)
        diffs = []
        for i, x in enumerate(GRID_X):
            for j, y in enumerate(GRID_Y):
                for kz, z in enumerate(GRID_Z):
                    if -6 <= x <= 6 and 6.0 <= y <= 10.0 and -6 <= z <= 6 and not inside_building(0, x, y, z):
                        n = (i * ny + j) * nz + kz
                        sb = math.sqrt(b[0][n] ** 2 + b[1][n] ** 2 + b[2][n] ** 2)
                        sc = math.sqrt(c[0][n] ** 2 + c[1][n] ** 2 + c[2][n] ** 2)
                        diffs.append(sc - sb)
        rms = math.sqrt(sum(d * d for d in diffs) / len(diffs))
        def release_speed(case):
            last = probe_rows(f"{a.work}/{case}", "U")[-1]
            return [vector_norm(last, i) / U_REF for i in range(2)]
        rb, rc = release_speed("kordi_0_base"), release_speed("kordi_0_coarse")
        lines.append(f"|u| at the release point (0.6, 7.56, 3.7) m: base {rb[0]:.3f}, coarse {rc[0]:.3f} ({100 * (rc[0] - rb[0]) / rb[0]:+.1f} %); "
                     f"0.94 m above it: base {rb[1]:.3f}, coarse {rc[1]:.3f} ({100 * (rc[1] - rb[1]) / rb[1]:+.1f} %).")
        lines.append("")
        lines.append(f"Nodes over the roof (−6 ≤ x ≤ 6, 6 ≤ y ≤ 10, −6 ≤ z ≤ 6 m, outside the solid): {len(diffs)}. "
                     f"|u| coarse − base: RMS {rms:.3f}, max {max(abs(d) for d in diffs):.3f}, mean {sum(diffs) / len(diffs):+.3f} (in U_ref).")
    lines += ["", "## Pressure coefficients on the building (Cp = (p − p_∞)/(½ U_ref²), U_ref at 6.76 m)", "",
              "| case | zone | mean Cp | min Cp | faces |", "|---|---|---|---|---|"]
    for name, (theta, ch, missing) in sampled.items():
        for zone, (mean, mn, n) in sorted(pressure_zones(f"{a.work}/{name}", theta).items()):
            lines.append(f"| {name} | {zone} | {mean:+.2f} | {mn:+.2f} | {n} |")
    lines += ["", "## Wake reattachment on the centre line (y = 0.5 m)", "", "| case | x_r from building centre (m) | behind the downwind wall (m) | missing nodes outside the solid |", "|---|---|---|---|"]
    for name, (theta, ch, missing) in sampled.items():
        xr = reattachment(ch)
        lines.append(f"| {name} | {xr:.1f} | {xr - 0.5 * mc.WIDTH:.1f} | {missing} |")
    open(f"{a.out}/checks.md", "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
