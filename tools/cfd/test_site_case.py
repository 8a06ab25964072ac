#!/usr/bin/env python3
"""Checks a site's OpenFOAM case as site_case.py writes it, without OpenFOAM (run by CI):
the files, the buildings' STL against the site (corners computed here independently, each
surface closed), the domain against the COST 732 / AIJ rules, snappyHexMesh's inside point and
refinement boxes, the decomposition, the export grid's bounds and the provenance digest.

    python3 tools/cfd/test_site_case.py
"""
import hashlib
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))

SITE = {
    "name": "three houses",
    "buildings": [
        {"name": "A", "centre": [0.0, 0.0], "width": 9.14, "length": 10.38, "eave_height": 6.0,
         "roof": {"Gable": {"pitch_deg": 18.43}}, "heading_deg": 0.0, "openings": []},
        {"name": "B", "centre": [20.0, 3.0], "width": 8.0, "length": 12.0, "eave_height": 5.0,
         "roof": {"Gable": {"pitch_deg": 30.0}}, "heading_deg": 30.0, "openings": []},
        {"name": "C", "centre": [40.0, -6.0], "width": 10.0, "length": 14.0, "eave_height": 4.0,
         "roof": "Flat", "heading_deg": -15.0},
        {"name": "D", "centre": [20.0, -25.0], "width": 8.0, "length": 13.0, "eave_height": 3.0,
         "roof": {"Hip": {"pitch_deg": 25.0}}, "heading_deg": 10.0},
    ],
}
THETA = 30.0
PROCS = 4


def ridge(b):
    if b["roof"] == "Flat":
        return b["eave_height"]
    (form,) = b["roof"].values()
    return b["eave_height"] + 0.5 * b["width"] * math.tan(math.radians(form["pitch_deg"]))


def ridge_end(b):
    """Where the ridge ends along w: at the end walls (gable), width/2 short of them (hip)."""
    return 0.5 * b["length"] - (0.5 * b["width"] if "Hip" in b["roof"] else 0.0)


def corners(b, theta_deg):
    """The building's corners in the OpenFOAM frame, from the crate's conventions: site point
    = centre + R_y(heading) (u, y, w); wind frame = R_y(−θ) site; OpenFOAM (x, −z, y), with
    R_y(a) (x, y, z) = (x cos a + z sin a, y, −x sin a + z cos a)."""
    h, t = math.radians(b.get("heading_deg", 0.0)), math.radians(theta_deg)
    out = []
    for u in (-0.5 * b["width"], 0.5 * b["width"]):
        for w in (-0.5 * b["length"], 0.5 * b["length"]):
            for y in (-0.5, b["eave_height"]):
                sx = b["centre"][0] + u * math.cos(h) + w * math.sin(h)
                sz = b["centre"][1] - u * math.sin(h) + w * math.cos(h)
                wx = sx * math.cos(-t) + sz * math.sin(-t)
                wz = -sx * math.sin(-t) + sz * math.cos(-t)
                out.append((wx, -wz, y))
    if b["roof"] != "Flat":
        for w in (-ridge_end(b), ridge_end(b)):
            sx = b["centre"][0] + w * math.sin(h)
            sz = b["centre"][1] + w * math.cos(h)
            wx = sx * math.cos(-t) + sz * math.sin(-t)
            wz = -sx * math.sin(-t) + sz * math.cos(-t)
            out.append((wx, -wz, ridge(b)))
    return out


def stl_solids(text):
    """Triangles of an ASCII STL."""
    tris = []
    for block in re.findall(r"outer loop(.*?)endloop", text, re.S):
        tris.append(tuple(tuple(float(x) for x in m) for m in re.findall(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)", block)))
    return tris


def key(p):
    return tuple(round(x, 4) for x in p)


class SiteCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.site_file = os.path.join(cls.tmp.name, "site.json")
        with open(cls.site_file, "w") as f:
            json.dump({"site": SITE, "flights": 10}, f)  # a study's file: its site is taken
        cls.case = os.path.join(cls.tmp.name, "case")
        out = subprocess.run(
            [sys.executable, os.path.join(HERE, "site_case.py"), cls.case, "--site", cls.site_file,
             "--direction", str(THETA), "--procs", str(PROCS), "--mesh", "fine"],
            capture_output=True, text=True, check=True)
        cls.stdout = out.stdout
        with open(os.path.join(cls.case, "case.json")) as f:
            cls.provenance = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def read(self, rel):
        with open(os.path.join(self.case, rel)) as f:
            return f.read()

    def test_every_file_of_a_case_is_written(self):
        for rel in ("0/U", "0/p", "0/k", "0/epsilon", "0/nut", "constant/transportProperties",
                    "constant/turbulenceProperties", "constant/triSurface/building.stl",
                    "constant/triSurface/roof.stl", "system/blockMeshDict", "system/snappyHexMeshDict",
                    "system/surfaceFeatureExtractDict", "system/controlDict", "system/fvSchemes",
                    "system/fvSolution", "system/decomposeParDict", "system/probeLocations",
                    "system/meshQualityDict", "case.json", "export_grid.json"):
            self.assertTrue(os.path.isfile(os.path.join(self.case, rel)), rel)
        # the Kordi case's model and inlet
        self.assertIn("realizableKE", self.read("constant/turbulenceProperties"))
        self.assertIn("atmBoundaryLayerInletVelocity", self.read("0/U"))
        # every ABL patch has the `value` decomposePar reads (inlet and top, three fields)
        for field, cond in (("U", "Velocity"), ("k", "K"), ("epsilon", "Epsilon")):
            text = self.read(f"0/{field}")
            self.assertEqual(text.count(f"atmBoundaryLayerInlet{cond};\n    value           $internalField;"), 2, field)
        # U_ref given at the first building's mean roof height
        h_ref = 0.5 * (6.0 + ridge(SITE["buildings"][0]))
        self.assertIn(f"Zref            {h_ref}", self.read("0/U"))
        self.assertAlmostEqual(self.provenance["reference_height"], h_ref)

    def test_the_stl_holds_every_building_closed_at_its_corners(self):
        tris = stl_solids(self.read("constant/triSurface/building.stl"))
        got = {key(p) for t in tris for p in t}
        want = {key(p) for b in SITE["buildings"] for p in corners(b, THETA)}
        self.assertEqual(got, want)
        # closed: every edge is shared by exactly two triangles
        edges = {}
        for t in tris:
            for i in range(3):
                e = tuple(sorted((key(t[i]), key(t[(i + 1) % 3]))))
                edges[e] = edges.get(e, 0) + 1
        self.assertTrue(all(n == 2 for n in edges.values()), [e for e, n in edges.items() if n != 2][:3])
        # a gable: 2 eave walls (4 triangles), 2 gable ends (2 × (2 + 1)), 2 slopes (4), the
        # base (2) = 16; a hip roof the same count (its end triangles are the hip ends); a
        # flat box 12
        self.assertEqual(len(tris), 3 * 16 + 12)
        roof = stl_solids(self.read("constant/triSurface/roof.stl"))
        self.assertEqual(len(roof), 2 * 4 + 2 + (4 + 2))
        # the hip house's ends slope at its pitch: each hip-end triangle's normal is 25° from
        # the vertical (OpenFOAM's z is up)
        d = SITE["buildings"][3]
        apex = {key(p) for p in corners(d, THETA)[-2:]}

        def at_eave(p):
            return abs(p[2] - d["eave_height"]) < 1e-6

        # the hip ends: two eave corners a width apart and a ridge end (a side slope's
        # triangles have their eave corners a length apart, or one)
        hip_ends = [t for t in roof if sum(map(at_eave, t)) == 2
                    and abs(math.dist(*[p for p in t if at_eave(p)]) - d["width"]) < 1e-6
                    and any(key(p) in apex for p in t)]
        self.assertEqual(len(hip_ends), 2)
        for t in hip_ends:
            u = [t[1][i] - t[0][i] for i in range(3)]
            w = [t[2][i] - t[0][i] for i in range(3)]
            n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            tilt = math.degrees(math.acos(abs(n[2]) / math.sqrt(sum(x * x for x in n))))
            self.assertAlmostEqual(tilt, 25.0, places=4)  # the STL holds 7 digits

    def test_the_domain_follows_cost_732_from_the_site_extent(self):
        pts = [p for b in SITE["buildings"] for p in corners(b, THETA)]
        h = max(ridge(b) for b in SITE["buildings"])
        text = self.read("system/blockMeshDict")
        verts = [tuple(float(x) for x in m) for m in re.findall(r"\((\S+) (\S+) (\S+)\)", text.split("blocks")[0])]
        xs, ys, zs = zip(*verts)
        self.assertLessEqual(min(xs), min(p[0] for p in pts) - 5 * h + 1e-9)   # 5H upstream
        self.assertGreaterEqual(max(xs), max(p[0] for p in pts) + 15 * h - 1e-9)  # 15H behind
        self.assertLessEqual(min(ys), min(p[1] for p in pts) - 5 * h + 1e-9)   # 5H aside
        self.assertGreaterEqual(max(ys), max(p[1] for p in pts) + 5 * h - 1e-9)
        self.assertEqual(min(zs), 0.0)
        self.assertGreaterEqual(max(zs), 6 * h - 1e-9)                          # 6H up
        self.assertLessEqual(self.provenance["blockage"], 0.03)
        self.assertEqual(self.provenance["domain"]["x"], [min(xs), max(xs)])

    def test_snappy_meshes_outside_every_building_with_boxes_around_the_site(self):
        text = self.read("system/snappyHexMeshDict")
        loc = tuple(float(x) for x in re.search(r"locationInMesh \((\S+) (\S+) (\S+)\)", text).groups())
        (x0, x1), (y0, y1), (z0, z1) = (self.provenance["domain"][k] for k in "xyz")
        self.assertTrue(x0 < loc[0] < x1 and y0 < loc[1] < y1 and z0 < loc[2] < z1, loc)
        self.assertGreater(loc[2], max(ridge(b) for b in SITE["buildings"]) + 1.0)  # above every roof
        self.assertIn("building.stl", text)
        self.assertIn("roof { mode distance; levels ((1.0 4)); }", text)  # --mesh fine
        pts = [p for b in SITE["buildings"] for p in corners(b, THETA)]
        for box in ("wakeBox", "nearBox"):
            m = re.search(box + r".*?min \((\S+) (\S+) (\S+)\); max \((\S+) (\S+) (\S+)\)", text)
            lo, hi = [float(x) for x in m.groups()[:3]], [float(x) for x in m.groups()[3:]]
            for p in pts:
                self.assertTrue(all(lo[i] <= p[i] <= hi[i] for i in range(3)), (box, p))

    def test_the_finer_mesh_refines_each_roof_in_two_bands(self):
        with tempfile.TemporaryDirectory() as tmp:
            case = os.path.join(tmp, "finer")
            subprocess.run(
                [sys.executable, os.path.join(HERE, "site_case.py"), case, "--site", self.site_file,
                 "--direction", str(THETA), "--mesh", "finer"], capture_output=True, text=True, check=True)
            with open(os.path.join(case, "system/snappyHexMeshDict")) as f:
                self.assertIn("roof { mode distance; levels ((0.5 5) (1.5 4)); }", f.read())
            with open(os.path.join(case, "case.json")) as f:
                self.assertEqual(json.load(f)["mesh"], "finer")

    def test_the_decomposition_and_the_run_script_agree(self):
        self.assertIn(f"numberOfSubdomains {PROCS};", self.read("system/decomposeParDict"))
        self.assertIn("method          simple;", self.read("system/decomposeParDict"))
        self.assertIn(f"n ({PROCS} 1 1)", self.read("system/decomposeParDict"))
        with open(os.path.join(HERE, "run_site_case.sh")) as f:
            script = f.read()
        for step in ("decomposePar", "mpirun -np", "simpleFoam -parallel", "reconstructPar"):
            self.assertIn(step, script)

    def test_the_export_grid_covers_the_site_and_its_wake(self):
        g = json.loads(self.read("export_grid.json"))
        h = max(ridge(b) for b in SITE["buildings"])
        for b in SITE["buildings"]:
            for x, yo, zup in corners(b, THETA):
                # windborne frame: x = X, y = Z, z = -Y
                self.assertTrue(g["x"][0] <= x <= g["x"][1] and g["z"][0] <= -yo <= g["z"][1] and g["y"][0] <= zup + 0.5)
        self.assertGreaterEqual(g["x"][1], max(p[0] for b in SITE["buildings"] for p in corners(b, THETA)) + 5 * h - 1e-9)
        self.assertGreaterEqual(g["y"][1], 2 * h)

    def test_the_provenance_names_the_site_by_its_geometry_digest_too(self):
        # the crate's Site::geometry_digest (FNV-1a 64 of the buildings): 16 hex digits, and
        # another building position gives another digest (tests/street_cfd_data.rs checks the
        # crate computes the same for the committed street)
        sys.path.insert(0, HERE)
        import site_case
        self.assertRegex(self.provenance["geometry_digest"], "^[0-9a-f]{16}$")
        self.assertEqual(self.provenance["geometry_digest"], site_case.geometry_digest(SITE))
        moved = json.loads(json.dumps(SITE))
        moved["buildings"][0]["centre"][0] += 0.5
        self.assertNotEqual(site_case.geometry_digest(moved), site_case.geometry_digest(SITE))
        # a -0 is 0, integers are numbers, and every roof form serde reads gives the same digest
        same = json.loads(json.dumps(SITE))
        same["buildings"][0]["heading_deg"] = -0.0
        same["buildings"][0]["eave_height"] = 6
        same["buildings"][2]["roof"] = {"Flat": None}
        same["buildings"][1]["roof"] = {"Gable": [30.0]}
        self.assertEqual(site_case.geometry_digest(same), site_case.geometry_digest(SITE))

    def test_the_provenance_names_the_site_by_its_digest(self):
        text = json.dumps(SITE, sort_keys=True, separators=(",", ":"))
        self.assertEqual(self.provenance["site_digest"], hashlib.sha256(text.encode()).hexdigest())
        self.assertEqual(self.provenance["buildings"], ["A", "B", "C", "D"])
        self.assertEqual(self.provenance["direction_deg"], THETA)
        self.assertEqual(self.provenance["procs"], PROCS)
        moved = json.loads(json.dumps(SITE))
        moved["buildings"][1]["centre"][0] += 0.01
        sys.path.insert(0, HERE)
        import site_case
        self.assertNotEqual(site_case.digest(moved), self.provenance["site_digest"])

    def test_probes_in_the_wind_frame_become_openfoam_points(self):
        sys.path.insert(0, HERE)
        import site_case
        case = os.path.join(self.tmp.name, "probed")
        site_case.write_case(case, SITE, THETA, probes=[(6.0, 3.0, 1.5), (-30.0, 6.76, 0.0)])
        text = self.read_in(case, "system/probeLocations")
        pts = [tuple(float(x) for x in m) for m in re.findall(r"\((\S+) (\S+) (\S+)\)", text)]
        # OpenFOAM (X, Y, Z) = (x, -z, y)
        self.assertEqual(pts, [(6.0, -1.5, 3.0), (-30.0, -0.0, 6.76)])

    def read_in(self, case, rel):
        with open(os.path.join(case, rel)) as f:
            return f.read()

    def test_bad_sites_are_refused(self):
        sys.path.insert(0, HERE)
        import site_case
        bad = json.loads(json.dumps(SITE))
        bad["buildings"][0]["roof"] = {"Mansard": {"pitch_deg": 20}}
        with self.assertRaises(SystemExit):
            site_case.ridge_height(bad["buildings"][0])
        short = dict(SITE["buildings"][3], width=14.0)
        with self.assertRaises(SystemExit):
            site_case.hip_run(short)
        path = os.path.join(self.tmp.name, "dup.json")
        dup = json.loads(json.dumps(SITE))
        dup["buildings"][1]["name"] = "A"
        with open(path, "w") as f:
            json.dump(dup, f)
        with self.assertRaises(SystemExit):
            site_case.load_site(path)


class RoofMaps(unittest.TestCase):
    """site_roof_maps.py's geometry (its OpenFOAM sampling needs a solved case)."""

    def test_building_axes_invert_the_case_frame(self):
        sys.path.insert(0, HERE)
        import site_case
        import site_roof_maps
        for b in SITE["buildings"]:
            f = site_case.to_openfoam(b, THETA)
            for u, y, w in [(1.0, 2.0, 3.0), (-4.0, 6.5, -2.5), (0.0, 0.0, 0.0)]:
                back = site_roof_maps.to_building(b, THETA, *f(u, y, w))
                for a, c in zip(back, (u, y, w)):
                    self.assertAlmostEqual(a, c, places=9)

    def test_only_a_buildings_roof_faces_are_mapped(self):
        sys.path.insert(0, HERE)
        import site_case
        import site_roof_maps
        b = SITE["buildings"][1]  # B: gable, heading 30 deg
        f = site_case.to_openfoam(b, THETA)
        hw, hl, eave = 0.5 * b["width"], 0.5 * b["length"], b["eave_height"]
        rise = hw * math.tan(math.radians(30.0))
        on_roof = f(-2.0, eave + rise * (1 - 2.0 / hw), 1.0)
        wall = f(-hw, 0.5 * eave, 0.0)
        gable_wall_low = f(0.0, 1.0, hl)
        other = site_case.to_openfoam(SITE["buildings"][0], THETA)(0.0, 6.5, 0.0)
        faces = [(*p, 7.0) for p in (on_roof, wall, gable_wall_low, other)]
        got = site_roof_maps.roof_faces(b, THETA, faces)
        self.assertEqual(len(got), 1)
        self.assertAlmostEqual(got[0][0], -2.0, places=9)
        self.assertAlmostEqual(got[0][1], 1.0, places=9)
        # a map from one face: every node within 3 sigma of it on its side, Cp = (p - p_ref)/q
        faces = [(u, w, 10.0) for u in (-3.0, -2.25, -1.5, -0.75, -0.2, 0.2, 0.75, 1.5, 2.25, 3.0) for w in [-5.0 + 0.5 * k for k in range(21)]]
        lines = site_roof_maps.roof_map(dict(b, width=6.0, length=10.0), faces, p_ref=2.0, u_ref=4.0)
        self.assertEqual(len(lines), site_roof_maps.NODES_U * site_roof_maps.NODES_W)
        self.assertTrue(all(abs(float(l.split(",")[2]) - 1.0) < 1e-12 for l in lines))

if __name__ == "__main__":
    unittest.main(verbosity=1)
