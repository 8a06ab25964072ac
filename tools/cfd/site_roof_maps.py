#!/usr/bin/env python3
"""Writes the roof C_p map of every building of a solved site case (site_case.py, then
run_site_case.sh) as windborne's `RoofPressureMap` CSV, one file per building:

    site_roof_maps.py CASE_DIR PREFIX --site site.json [--mean]

writes PREFIX_<building name>.csv. Each map is the roof's external C_p = (p - p_ref)/(0.5 U_ref^2)
on a 19 x 21 node grid of the building's axes (u across its ridge, u < 0 the slope that faces
+u's opposite, w along the ridge, m, edges included), at each node the Gaussian-weighted
(sigma = 0.35 m, cut off at 3 sigma) mean of the roof faces on the node's side of the ridge
(both sides on the ridge line): the Kordi house's rule (export.py `write_roof_map`). p is the
building patch's face value at the latest time (`postProcess` surfaces, cell values), or with
--mean the iteration average pMean that average_case.sh wrote (the same rule for both); p_ref
is p sampled 3 H upstream of the site's most upstream point at the reference height, on the
domain's centre line across the wind (H the tallest ridge). A roof face is a face of the
building patch inside a building's footprint (0.05 m tolerance) above its eaves (less
0.05 m), not on its walls. Hip roofs are mapped like gables (their hip ends' faces are roof
faces of the footprint).

Each file's `# key = value` lines name the site (its `Site::geometry_digest`), the direction
and the building: `site::ComputedRoofMap::load` reads them, and a site study given the maps
(`SiteBuildingFlow::roof_maps`) loads each source roof with its own (and refuses a map of
another site, or a study direction without one). `SurfacePressureLoad::new(building,
RoofPressureMap::load(path)?, internal_cp, &plate)` makes one a load by hand.
"""
import argparse
import glob
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export  # noqa: E402
import make_case  # noqa: E402
import site_case  # noqa: E402

SIGMA = 0.35  # m, as export.py's ROOF_SIGMA
NODES_U, NODES_W = 19, 21


def to_building(b, theta_deg, X, Y, Z):
    """OpenFOAM point -> (u, y above the base, w) of building b: the inverse of
    site_case.to_openfoam."""
    wind = (X, Z, -Y)
    site = site_case.rot_y(wind, math.radians(theta_deg))
    cx, cz = b["centre"]
    rel = (site[0] - cx, site[1] - b.get("base", 0.0), site[2] - cz)
    return site_case.rot_y(rel, -math.radians(b.get("heading_deg", 0.0)))


def roof_faces(b, theta_deg, faces):
    """(u, w, p) of the building patch's faces on b's roof."""
    hw, hl = 0.5 * b["width"], 0.5 * b["length"]
    eave = b["eave_height"]
    out = []
    for X, Y, Z, p in faces:
        u, y, w = to_building(b, theta_deg, X, Y, Z)
        if abs(u) > hw + 0.05 or abs(w) > hl + 0.05 or y < eave - 0.05:
            continue
        # a wall face at the eaves' height: on a wall plane and not above the eaves
        if (abs(abs(u) - hw) < 0.05 or abs(abs(w) - hl) < 0.05) and y <= eave + 0.05 and site_case.roof_form(b["roof"])[0] != "Flat":
            continue
        out.append((u, w, p))
    return out


def roof_map(b, faces, p_ref, u_ref):
    """The CSV lines (header excluded) of b's map from its roof faces."""
    hw, hl = 0.5 * b["width"], 0.5 * b["length"]
    q = 0.5 * u_ref ** 2
    lines = []
    for i in range(NODES_U):
        u = -hw + i * b["width"] / (NODES_U - 1)
        for j in range(NODES_W):
            w = -hl + j * b["length"] / (NODES_W - 1)
            num = den = 0.0
            for fu, fw, p in faces:
                if abs(u) > 1e-9 and fu * u < 0:
                    continue
                d2 = (fu - u) ** 2 + (fw - w) ** 2
                if d2 > 9 * SIGMA ** 2:
                    continue
                wt = math.exp(-0.5 * d2 / SIGMA ** 2)
                num += wt * (p - p_ref) / q
                den += wt
            if den == 0:
                raise SystemExit(f"building {b['name']!r}: no roof face near node ({u:.3f}, {w:.3f})")
            lines.append(f"{u:.4f},{w:.4f},{num / den:.4f}")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("prefix")
    ap.add_argument("--site", required=True, help="the case's site (JSON, as given to site_case.py)")
    ap.add_argument("--mean", action="store_true", help="map pMean (average_case.sh) instead of p")
    a = ap.parse_args()
    field = "pMean" if a.mean else "p"
    case = a.case
    record, site = site_case.solved_case(case, a.site)
    theta = float(record["direction_deg"])
    _, lo, hi, tallest, _ = site_case.layout(site, theta)
    ref = (lo[0] - 3.0 * tallest, 0.5 * (lo[1] + hi[1]), record["reference_height"])
    make_case.write(f"{case}/system/sampleRoofs", "dictionary", "sampleRoofs", f"""functions
{{
    roofPressure
    {{
        type            surfaces;
        libs            (sampling);
        interpolationScheme cell;
        surfaceFormat   raw;
        fields          ({field});
        surfaces
        (
            building {{ type patch; patches (building); interpolate false; }}
        );
    }}
    referencePressure
    {{
        type            sets;
        libs            (sampling);
        interpolationScheme cellPoint;
        setFormat       raw;
        fields          ({field});
        sets
        (
            reference {{ type cloud; axis xyz; points (({ref[0]:.6f} {ref[1]:.6f} {ref[2]:.6f})); }}
        );
    }}
}}
""")
    subprocess.run(["postProcess", "-dict", "system/sampleRoofs", "-latestTime", "-fields", f"({field})"], cwd=case,
                   env=export.env(), check=True, stdout=open(f"{case}/log.sampleRoofs", "w"), stderr=subprocess.STDOUT)
    latest = lambda pattern: sorted(glob.glob(pattern), key=lambda p: float(p.split("/")[-2]))[-1]
    faces = export.read_columns(latest(f"{case}/postProcessing/roofPressure/*/{field}_building.raw"))
    (p_ref_row,) = export.read_columns(latest(f"{case}/postProcessing/referencePressure/*/reference_{field}.xy"))
    p_ref = p_ref_row[3]
    u_ref = record["U_ref"]
    averaged = ""
    if a.mean:
        with open(f"{case}/averaged.txt") as f:
            averaged = f"; {f.read().strip()}, the map their mean pMean"
    for b in site["buildings"]:
        mine = roof_faces(b, theta, [(r[0], r[1], r[2], r[3]) for r in faces])
        header = [
            f"# {site['name']}: building {b['name']} roof, external Cp = (p - p_ref)/(0.5 U_ref^2), U_ref = {u_ref} m/s at "
            f"{record['reference_height']:.4f} m, wind direction {theta:g} deg (the site's),",
            f"# from OpenFOAM case {os.path.basename(os.path.normpath(case))} ({record['iterations']} iterations{averaged}, "
            f"mesh {record['mesh']}; tools/cfd/site_roof_maps.py); p_ref at ({ref[0]:.1f}, {ref[1]:.1f}, {ref[2]:.2f}) (OpenFOAM frame);",
            f"# building axes: u across the ridge, w along it, m; {len(mine)} roof faces, Gaussian sigma {SIGMA} m",
            # the provenance windborne's ComputedRoofMap reads (a site study checks it)
            f"# site = {site['name']}",
            f"# site_digest = {site_case.geometry_digest(site)}",
            f"# direction_deg = {theta!r}",
            f"# building = {b['name']}",
            "u,w,cp",
        ]
        path = f"{a.prefix}_{b['name']}.csv"
        with open(path, "w") as f:
            f.write("\n".join(header + roof_map(b, mine, p_ref, u_ref)) + "\n")
        print(f"{path}: {len(mine)} roof faces")


if __name__ == "__main__":
    main()
