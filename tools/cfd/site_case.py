#!/usr/bin/env python3
"""Writes an OpenFOAM (v1912) case of a user's site (the crate's `Site`, as JSON) for one wind
direction: every building's STL, refinement around each, a domain sized by COST 732 / AIJ
from the site's extent, the same inlet, turbulence model and schemes as the Kordi case
(make_case.py), a decomposition for N processes, the export grid covering the site and the
case's provenance.

    site_case.py CASE_DIR --site site.json --direction DEG [--mesh base|fine|finer]
                 [--procs N] [--iterations N] [--reference-building NAME]

`site.json` is a `Site` ({"name", "buildings": [{"name", "centre": [x, z], "base", "width",
"length", "eave_height", "roof": "Flat" | {"Gable": {"pitch_deg"}} | {"Hip": {"pitch_deg"}},
"heading_deg", ...}]}) or
a whole `SiteStudy` (its "site" is taken). The direction is the site's (windborne's
`Site::in_wind`): the wind blows towards +x of the wind frame, turned by the direction from the
site's +x. A hip roof ({"Hip": {"pitch_deg"}}, equal pitch, length >= width) has its ridge
width/2 short of each end wall and triangular hip ends.

Frames: windborne's wind frame (x downwind, y up, z right-handed) is OpenFOAM's X = x, Y = -z,
Z = y, as in make_case.py. A building point (u across its ridge, height y above its base, w
along the ridge) is at site centre + R_y(heading) (u, y, w), then R_y(-direction) into the wind
frame (windborne's `SiteBuilding::to_site` and `to_wind`).

Domain (COST 732, Franke et al. 2007; AIJ, Tominaga et al. 2008), with H the tallest ridge
above the ground: 5H upstream of the site's most upstream point, 5H beside its outermost points,
6H above the ground (at least 5H above the tallest ridge), 15H behind its most downstream point;
the blockage (the buildings' frontal areas, summed, over the domain's cross-section) must be at
most 3 %: the lateral and top margins are widened by steps of 10 % until it is (a street of
several houses needs it). Background cells 2.5 m (as the Kordi base mesh), refined to 1.25 m in a box
around the site and its near wake (2H upstream and aside, 8H behind, up to 3H) and 0.625 m in
one around the site alone (1H around, up to 1.7H), and each building's surface at level 3
(0.31 m), its roof in distance bands at --mesh fine (0.16 m within 1 m) and --mesh finer
(0.078 m within 0.5 m and 0.16 m within 1.5 m, the Kordi case's `finer`).

Writes case.json (the provenance: the site's digest, the direction, mesh, inlet, iterations,
processes, domain, blockage, reference height and speed) and export_grid.json (the bounds of
the grid to sample in windborne's wind frame). A solved case is exported by export_site.py (the
flow, a .wbg grid with its provenance) and site_roof_maps.py (every building's roof C_p map).
"""
import argparse
import hashlib
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_case  # noqa: E402  (the Kordi case: inlet, fields, schemes, solver settings)

BACKGROUND_CELL = 2.5  # m, the Kordi base mesh's
MAX_BLOCKAGE = 0.03


def load_site(path):
    with open(path) as f:
        d = json.load(f)
    site = d["site"] if "site" in d and "buildings" not in d else d
    if not site.get("buildings"):
        raise SystemExit(f"{path}: a site needs at least one building")
    names = [b["name"] for b in site["buildings"]]
    if len(set(names)) != len(names):
        raise SystemExit(f"{path}: building names must be unique ({names})")
    return site


def digest(site):
    """sha256 of the site's canonical JSON (sorted keys, no spaces): the case's and the exported
    grid's claim to belong to this site."""
    text = json.dumps(site, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def solved_case(case, site_path):
    """(case.json's record, the site) of a case written by this script, the site read from
    `site_path` and checked to be the case's (its sha256 against case.json's site_digest)."""
    with open(f"{case}/case.json") as f:
        record = json.load(f)
    site = load_site(site_path)
    if digest(site) != record["site_digest"]:
        raise SystemExit(f"{site_path} is not the site of {case} (sha256 differs from case.json's site_digest)")
    return record, site


def geometry_digest(site):
    """The crate's `Site::geometry_digest`: FNV-1a 64 (16 hex digits) of one line per building,
    name|x|z|base|width|length|eave|roof|pitch|heading, every number to 6 decimals."""
    h = 0xcbf29ce484222325
    for b in site["buildings"]:
        form, pitch = roof_form(b["roof"])
        z = lambda v: float(v) + 0.0  # a -0.0 written as 0, as the crate does
        line = "%s|%.6f|%.6f|%.6f|%.6f|%.6f|%.6f|%s|%.6f|%.6f\n" % (
            b["name"], z(b["centre"][0]), z(b["centre"][1]), z(b.get("base", 0.0)), z(b["width"]), z(b["length"]),
            z(b["eave_height"]), form, z(pitch), z(b.get("heading_deg", 0.0)))
        for byte in line.encode():
            h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def roof_form(roof):
    """(form, pitch in degrees) of a roof in any of the forms serde reads: "Flat", {"Flat": null},
    {"Gable": {"pitch_deg": p}} or {"Gable": [p]} (and Hip alike)."""
    if roof == "Flat" or (isinstance(roof, dict) and list(roof) == ["Flat"]):
        return "Flat", 0.0
    if isinstance(roof, dict) and len(roof) == 1:
        ((form, v),) = roof.items()
        if form in ("Gable", "Hip"):
            pitch = v["pitch_deg"] if isinstance(v, dict) else v[0]
            return form, float(pitch)
    raise SystemExit(f"roof {roof!r} is not Flat, Gable or Hip")


def ridge_height(b):
    form, pitch = roof_form(b["roof"])
    if form == "Flat":
        return b["eave_height"]
    return b["eave_height"] + 0.5 * b["width"] * math.tan(math.radians(pitch))


def hip_run(b):
    """The hip ends' run along the ridge, m: width/2 for a hip roof (the crate's Roof::Hip), 0
    otherwise; a hip house shorter than it is wide is refused, as by the crate."""
    if roof_form(b["roof"])[0] == "Hip":
        if b["length"] < b["width"]:
            raise SystemExit(f"building {b['name']!r}: a hip roof needs length >= width (the crate's rule)")
        return 0.5 * b["width"]
    return 0.0


def rot_y(p, a):
    x, y, z = p
    c, s = math.cos(a), math.sin(a)
    return (x * c + z * s, y, -x * s + z * c)


def to_openfoam(b, theta_deg):
    """A function from a building-frame point (u, y above the base, w) to the OpenFOAM frame."""
    heading = math.radians(b.get("heading_deg", 0.0))
    base = b.get("base", 0.0)
    cx, cz = b["centre"]
    theta = math.radians(theta_deg)

    def f(u, y, w):
        lx, ly, lz = rot_y((u, y, w), heading)
        site = (cx + lx, base + ly, cz + lz)
        x, y2, z = rot_y(site, -theta)
        return (x, -z, y2)

    return f


def building_vertices(b, theta_deg):
    """Corners of building b in the OpenFOAM frame (the base sunk 0.5 m into the ground, as in
    make_case.py), keyed as make_case's: ("b"|"e", ±1, ±1) and ("r", ±1)."""
    f = to_openfoam(b, theta_deg)
    hw, hl = 0.5 * b["width"], 0.5 * b["length"]
    sunk = -0.5 - b.get("base", 0.0) if b.get("base", 0.0) > 0 else -0.5
    v = {}
    for su in (-1, 1):
        for sw in (-1, 1):
            v[("b", su, sw)] = f(su * hw, sunk, sw * hl)
            v[("e", su, sw)] = f(su * hw, b["eave_height"], sw * hl)
    # the ridge's ends: at the end walls (a gable), hip_run short of them (a hip roof, whose
    # end "walls above the eaves" are then make_case.closed_surface's hip-end slopes)
    run = hip_run(b)
    for sw in (-1, 1):
        v[("r", sw)] = f(0.0, ridge_height(b), sw * (hl - run))
    return v


def roof_triangles(v, flat, hip=False):
    if flat:
        quads = [(v[("e", -1, -1)], v[("e", -1, 1)], v[("e", 1, 1)], v[("e", 1, -1)])]
    else:
        quads = [(v[("e", -1, -1)], v[("e", -1, 1)], v[("r", 1)], v[("r", -1)]),
                 (v[("e", 1, 1)], v[("e", 1, -1)], v[("r", -1)], v[("r", 1)])]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    if hip:
        # the hip ends, wound as closed_surface's end triangles
        tris.append((v[("e", 1, -1)], v[("e", -1, -1)], v[("r", -1)]))
        tris.append((v[("e", -1, 1)], v[("e", 1, 1)], v[("r", 1)]))
    return tris


def layout(site, theta_deg):
    """Every building's corners, the site's extent in the OpenFOAM frame, the tallest ridge and
    the frontal area (the buildings' extents across the wind times their ridge heights, summed:
    an upper bound, overlaps in the wind's view counted twice)."""
    verts = {b["name"]: building_vertices(b, theta_deg) for b in site["buildings"]}
    pts = [p for v in verts.values() for p in v.values()]
    lo = [min(p[i] for p in pts) for i in range(2)]
    hi = [max(p[i] for p in pts) for i in range(2)]
    tallest = max(ridge_height(b) + b.get("base", 0.0) for b in site["buildings"])
    frontal = 0.0
    for b in site["buildings"]:
        ys = [p[1] for p in verts[b["name"]].values()]
        frontal += (max(ys) - min(ys)) * (ridge_height(b) + b.get("base", 0.0))
    return verts, lo, hi, tallest, frontal


def domain(lo, hi, tallest, widen=1.0):
    """The domain by the rules, its lateral and top margins multiplied by `widen` (≥ 1: the
    rules are minimums, widened until the blockage is at most 3 %)."""
    h = tallest
    x0, x1 = lo[0] - 5 * h, hi[0] + 15 * h
    y0, y1 = lo[1] - 5 * widen * h, hi[1] + 5 * widen * h
    top = max(6 * h, tallest + 5 * h) * widen

    # whole background cells (vertically graded towards the ground as the Kordi case, so
    # the count is of mean cells)
    def snap(a, b):
        n = max(1, math.ceil((b - a) / BACKGROUND_CELL))
        return a, a + n * BACKGROUND_CELL, n

    return snap(x0, x1), snap(y0, y1), snap(0.0, top)


def outside_everything(verts, dom):
    """A point for snappyHexMesh's locationInMesh: in the domain, in no building, not on a cell
    face (an offset of a fraction of a cell)."""
    (x0, _, _), (y0, _, _), (_, z1, _) = dom
    p = (x0 + 0.37 * BACKGROUND_CELL + 1.13, y0 + 0.41 * BACKGROUND_CELL + 1.07, z1 - 0.43 * BACKGROUND_CELL - 1.21)
    return p


def write_case(case, site, theta, mesh="base", procs=1, iterations=1200, inlet="pd", reference=None, decomposition="simple",
               probes=None):
    verts, lo, hi, tallest, frontal = layout(site, theta)
    widen = 1.0
    while True:
        (x0, x1, nx), (y0, y1, ny), (z0, z1, nz) = domain(lo, hi, tallest, widen)
        blockage = frontal / ((y1 - y0) * (z1 - z0))
        if blockage <= MAX_BLOCKAGE:
            break
        widen *= 1.1
    ref = next((b for b in site["buildings"] if b["name"] == reference), site["buildings"][0]) if reference else site["buildings"][0]
    h_ref = ref.get("base", 0.0) + 0.5 * (ref["eave_height"] + ridge_height(ref))
    # the Kordi case's inlet and fields, at the reference building's mean roof height
    make_case.H_REF = h_ref
    os.makedirs(f"{case}/constant/triSurface", exist_ok=True)
    make_case.fields(case, inlet, patch_values=True)
    make_case.system(case, iterations)
    probe_points = []
    if probes is not None:
        # given in windborne's wind frame (x, y up, z): OpenFOAM (x, -z, y)
        probe_points = [(x, -z, y) for x, y, z in probes]
    else:
        for b in site["buildings"]:
            f = to_openfoam(b, theta)
            probe_points.append(f(0.0, ridge_height(b) + 0.5, 0.0))
    with open(f"{case}/system/probeLocations", "w") as fh:
        fh.write("probeLocations\n(\n" + "\n".join("    (%.4f %.4f %.4f)" % p for p in probe_points) + "\n);\n")
    # geometry: all buildings in one surface (one wall patch, `building`, as the Kordi case)
    flat = {b["name"]: roof_form(b["roof"])[0] == "Flat" for b in site["buildings"]}
    all_tris = [t for n, v in verts.items() for t in make_case.closed_surface(v, flat[n])]
    hips = {b["name"]: hip_run(b) > 0 for b in site["buildings"]}
    roof_tris = [t for n, v in verts.items() for t in roof_triangles(v, flat[n], hips[n])]
    with open(f"{case}/constant/triSurface/building.stl", "w") as fh:
        fh.write(make_case.stl("building", all_tris))
    with open(f"{case}/constant/triSurface/roof.stl", "w") as fh:
        fh.write(make_case.stl("roof", roof_tris))
    h = tallest
    wake = ((lo[0] - 2 * h, lo[1] - 2 * h, -1.0), (hi[0] + 8 * h, hi[1] + 2 * h, 3 * h))
    near = ((lo[0] - h, lo[1] - h, -1.0), (hi[0] + h, hi[1] + h, 1.7 * h))
    bands = {"base": (), "fine": ((1.0, 4),), "finer": ((0.5, 5), (1.5, 4))}[mesh]
    make_case.block_mesh(case, ((x0, x1), (y0, y1), (z0, z1)), (nx, ny, nz))
    loc = outside_everything(verts, ((x0, x1, nx), (y0, y1, ny), (z0, z1, nz)))
    fmt = lambda p: "(%.3f %.3f %.3f)" % p  # noqa: E731
    make_case.snappy(case, bands, (("wakeBox", fmt(wake[0]), fmt(wake[1]), 1), ("nearBox", fmt(near[0]), fmt(near[1]), 2)),
                     fmt(loc), 40000000)
    # `simple` slabs along the wind by default: Debian's OpenFOAM v1912 has no scotch (its
    # scotchDecomp is a stub that stops decomposePar); a cluster's build may (--decomposition)
    method = decomposition if procs > 1 else "none"
    coeffs = f"simpleCoeffs {{ n ({procs} 1 1); delta 0.001; }}\n" if method == "simple" else ""
    make_case.write(f"{case}/system/decomposeParDict", "dictionary", "decomposeParDict", f"""numberOfSubdomains {procs};
method          {method};
{coeffs}""")
    # the grid to sample, in windborne's wind frame (x = X, y = Z, z = -Y)
    export = {
        "frame": "windborne wind frame: x downwind, y up, z = -Y of OpenFOAM",
        "x": [lo[0] - 2 * h, hi[0] + 5 * h],
        "y": [0.0, 3 * h],
        "z": [-(hi[1] + 3 * h), -(lo[1] - 3 * h)],
        "spacing_near_roofs": 0.4,
        "spacing": 0.8,
    }
    with open(f"{case}/export_grid.json", "w") as fh:
        json.dump(export, fh, indent=2)
    provenance = {
        "tool": "windborne tools/cfd/site_case.py",
        "site": site.get("name", ""),
        "site_digest": digest(site),
        "geometry_digest": geometry_digest(site),
        "buildings": [b["name"] for b in site["buildings"]],
        "direction_deg": theta,
        "mesh": mesh,
        "inlet": inlet,
        "iterations": iterations,
        "procs": procs,
        "decomposition": method,
        "domain": {"x": [x0, x1], "y": [y0, y1], "z": [z0, z1], "cells": [nx, ny, nz]},
        "tallest_ridge": tallest,
        "blockage": blockage,
        "lateral_and_top_margins_widened_by": widen,
        "reference_building": ref["name"],
        "reference_height": h_ref,
        "U_ref": make_case.U_REF,
        "z0": make_case.Z0,
        "solver": "simpleFoam, realizable k-epsilon (as the Kordi case)",
    }
    with open(f"{case}/case.json", "w") as fh:
        json.dump(provenance, fh, indent=2)
    return provenance


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case")
    ap.add_argument("--site", required=True, help="a Site or SiteStudy JSON file")
    ap.add_argument("--direction", type=float, required=True, help="the site's wind direction, degrees")
    ap.add_argument("--mesh", choices=("base", "fine", "finer"), default="base")
    ap.add_argument("--procs", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=1200)
    ap.add_argument("--inlet", choices=sorted(make_case.INLET_CMU), default="pd")
    ap.add_argument("--reference-building", default=None, help="where U_ref is given (default: the first building)")
    ap.add_argument("--probes", default=None,
                    help='a JSON file {"points": [[x, y, z], ...]} of probe points in windborne\'s wind frame (default: 0.5 m above each ridge)')
    ap.add_argument("--decomposition", choices=("simple", "scotch"), default="simple",
                    help="decomposePar's method for --procs > 1 (Debian's OpenFOAM has no scotch)")
    a = ap.parse_args()
    if a.procs < 1:
        raise SystemExit("--procs must be at least 1")
    probes = None
    if a.probes:
        with open(a.probes) as f:
            probes = [tuple(p) for p in json.load(f)["points"]]
    p = write_case(a.case, load_site(a.site), a.direction, a.mesh, a.procs, a.iterations, a.inlet, a.reference_building,
                   a.decomposition, probes)
    print(f"wrote {a.case}: {len(p['buildings'])} buildings, domain {p['domain']['cells']} background cells, blockage {p['blockage']:.4f}")


if __name__ == "__main__":
    main()
