"""Tests of the Python module `basin`, run by ctest with the system python (PYTHONPATH: the built module).

Exits 77 (ctest's SKIP_RETURN_CODE) when numpy is missing; any other failure is a test failure.
"""
import os
import sys
import tempfile
import threading
import unittest

try:
    import numpy as np
except ImportError:
    print("numpy is not installed (Debian: python3-numpy): the Python tests are skipped")
    sys.exit(77)

import basin


def cube(density=8):
    return basin.shape("cube", density=density)


class Shapes(unittest.TestCase):
    def test_cube_arrays(self):
        V, F, patch = cube(4)
        self.assertEqual(V.dtype, np.float64)
        self.assertEqual(F.dtype, np.int32)
        self.assertEqual(V.shape, (6 * 16 + 2, 3))
        self.assertEqual(F.shape, (6 * 16 * 2, 3))
        self.assertEqual(sorted(set(patch.tolist())), list(range(6)))
        self.assertEqual(np.abs(V).max(), 1.0)

    def test_unknown_shape(self):
        with self.assertRaisesRegex(basin.OptionError, "pyramid"):
            basin.shape("pyramid")
        self.assertIn("torus", basin.shape_names)

    def test_version(self):
        self.assertRegex(basin.__version__, r"^\d+\.\d+\.\d+$")


class Segment(unittest.TestCase):
    def test_cube_has_its_six_sides(self):
        V, F, patch = cube()
        labels = basin.segment(V, F)
        self.assertEqual(labels.shape, (len(F),))
        self.assertEqual(labels.dtype, np.int32)
        self.assertEqual(sorted(set(labels.tolist())), list(range(6)))
        # Each side is exactly one region and each region one side.
        pairs = set(zip(patch.tolist(), labels.tolist()))
        self.assertEqual(len(pairs), 6)

    def test_per_vertex(self):
        V, F, _ = cube()
        labels = basin.segment(V, F, per="vertex")
        self.assertEqual(labels.shape, (len(V),))
        self.assertEqual(sorted(set(labels.tolist())), list(range(6)))

    def test_options_change_the_result(self):
        V, F, _ = basin.shape("torus", density=12)
        self.assertEqual(len(set(basin.segment(V, F, regions=1).tolist())), 1)
        self.assertEqual(len(set(basin.segment(V, F, regions=2).tolist())), 2)
        parts = basin.segment(*basin.shape("sphere", density=8)[:2], mode="parts")
        self.assertEqual(len(set(parts.tolist())), 1)

    def test_output_is_handed_over_not_copied(self):
        V, F, _ = cube(4)
        labels = basin.segment(V, F)
        self.assertFalse(labels.flags.owndata)
        self.assertEqual(type(labels.base).__name__, "PyCapsule")
        self.assertTrue(labels.flags.writeable and labels.flags.c_contiguous)
        labels[0] = 99  # the caller owns it now
        self.assertEqual(labels[0], 99)

    def test_other_dtypes_and_layouts(self):
        V, F, _ = cube()
        expected = basin.segment(V, F)
        for V2, F2 in ((V.astype(np.float32), F), (V, F.astype(np.int64)), (V, F.astype(np.uint32)),
                       (np.asfortranarray(V), np.asfortranarray(F)), (V.tolist(), F.tolist())):
            np.testing.assert_array_equal(basin.segment(V2, F2), expected)

    def test_degenerate_face_is_labelled_minus_one(self):
        V, F, _ = cube(4)
        F2 = np.vstack([F, [[0, 0, 1]]])
        labels = basin.segment(V, F2)
        self.assertEqual(labels[-1], -1)
        np.testing.assert_array_equal(labels[:-1], basin.segment(V, F))

    def test_threads_run_together_and_agree(self):
        V, F, _ = cube(12)
        expected = basin.segment(V, F)
        results = [None] * 3

        def work(i):
            results[i] = basin.segment(V, F)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for r in results:
            np.testing.assert_array_equal(r, expected)


class Decimate(unittest.TestCase):
    def test_to_a_ratio_keeping_the_regions(self):
        V, F, _ = cube(16)
        labels = basin.segment(V, F)
        V2, F2, L2, report = basin.decimate(V, F, labels, ratio=0.1)
        self.assertEqual(report["faces_before"], len(F))
        self.assertEqual(report["target_faces"], int(np.ceil(0.1 * len(F))))
        self.assertEqual(report["stop"], "target reached")
        self.assertLessEqual(len(F2), report["target_faces"])
        self.assertEqual(report["faces_after"], len(F2))
        self.assertEqual(report["vertices_after"], len(V2))
        self.assertEqual(L2.shape, (len(F2),))
        self.assertEqual(sorted(set(L2.tolist())), list(range(6)))  # preserve (the default with labels)
        self.assertLess(F2.max(), len(V2))
        self.assertGreaterEqual(F2.min(), 0)
        self.assertLess(report["max_error_relative"], 1e-9)  # a cube's sides are planes
        self.assertGreater(report["seconds"], 0)
        self.assertIn("normal_flip", report["refused"])
        self.assertIn("distance", report["refused"])
        self.assertEqual(report["parts_removed"], 0)  # one piece
        self.assertEqual(report["part_faces_removed"], 0)
        for a in (V2, F2, L2, report["source_vertex"]):
            self.assertEqual(type(a.base).__name__, "PyCapsule")

    def test_endpoint_placement_keeps_input_vertices(self):
        V, F, _ = basin.shape("sphere", density=8)
        V2, F2, L2, report = basin.decimate(V, F, faces=100, placement="endpoint")
        self.assertIsNone(L2)
        self.assertLessEqual(len(F2), 100)
        src = report["source_vertex"]
        self.assertEqual(src.shape, (len(V2),))
        np.testing.assert_array_equal(V2, V[src])

    def test_vertex_labels_travel(self):
        V, F, _ = cube(8)
        labels = basin.segment(V, F, per="vertex")
        V2, F2, L2, report = basin.decimate(V, F, labels, ratio=0.2, policy="lock")
        self.assertEqual(L2.shape, (len(V2),))
        np.testing.assert_array_equal(L2, labels[report["source_vertex"]])
        # Under preserve too, where it gives up its creases on the way (they were dropped there).
        V3, F3, L3, report = basin.decimate(V, F, labels, ratio=0.2)
        self.assertEqual(L3.shape, (len(V3),))
        np.testing.assert_array_equal(L3, labels[report["source_vertex"]])

    def test_given_up(self):
        # The cube's sides as labels: their boundaries are its straight edges, kept where they were.
        V, F, patch = cube(16)
        _, _, _, report = basin.decimate(V, F, patch, ratio=0.05)
        g = report["given_up"]
        self.assertEqual(g["relaxation"], "none")
        self.assertEqual(g["regions_merged"], 0)
        self.assertEqual(g["corners_removed"], 0)
        self.assertGreater(g["boundary_vertices_removed"], 0)
        self.assertLess(g["boundary_deviation"], 1e-9)
        self.assertEqual(g["regions_beyond_tolerance"], [])
        # Diagonal stripes: staircase boundaries, which a far decimation replaces by chords.
        stripes = np.floor((V[F].mean(axis=1).sum(axis=1) + 3) * 1.5).astype(np.int32)
        _, _, L2, report = basin.decimate(V, F, stripes, ratio=0.02)
        g = report["given_up"]
        self.assertGreater(g["boundary_vertices_removed"], 0)
        self.assertGreater(g["boundary_deviation"], 0.001)  # the default curve_tolerance
        beyond = g["regions_beyond_tolerance"]
        self.assertTrue(beyond)
        self.assertEqual(beyond, sorted(set(beyond)))
        self.assertLessEqual(set(beyond), set(L2.tolist()))

    def test_max_error_stops_early(self):
        V, F, _ = basin.shape("sphere", density=12)
        _, F2, _, report = basin.decimate(V, F, ratio=0.01, max_error=1e-3)
        self.assertEqual(report["stop"], "error bound reached")
        self.assertGreater(len(F2), report["target_faces"])
        self.assertLessEqual(report["max_error_relative"], 1e-3)


class Errors(unittest.TestCase):
    def setUp(self):
        self.V, self.F, _ = cube(2)

    def test_nan(self):
        V = self.V.copy()
        V[3, 1] = np.nan
        with self.assertRaisesRegex(basin.MeshError, "vertex 3 has a NaN"):
            basin.segment(V, self.F)
        with self.assertRaises(ValueError):  # MeshError is a ValueError too
            basin.decimate(V, self.F)

    def test_index_out_of_range(self):
        for bad in (len(self.V), -1, 2**40):
            F = self.F.astype(np.int64)
            F[5, 2] = bad
            with self.assertRaisesRegex(basin.MeshError, "face 5 uses vertex index .*out of range"):
                basin.segment(self.V, F)

    def test_no_faces(self):
        with self.assertRaisesRegex(basin.MeshError, "no faces"):
            basin.segment(self.V, np.zeros((0, 3), dtype=np.int32))
        with self.assertRaisesRegex(basin.MeshError, "no face is left"):
            basin.decimate(self.V, np.array([[0, 0, 1], [2, 2, 2]]))

    def test_faces_wound_against_their_neighbours_are_kept(self):
        # A face wound the other way made OpenMesh refuse its three neighbours: holes, where the CLI keeps them
        # on copies of their vertices. The copies are not V's: source_vertex and vertex labels name V's vertices.
        V, F, _ = basin.shape("sphere", density=12)
        F = F.copy()
        F[::7] = F[::7, ::-1]
        V2, F2, _, report = basin.decimate(V, F, ratio=1.0)
        self.assertEqual((len(F2), report["skipped_faces"]), (len(F), 0))
        self.assertLess(report["source_vertex"].max(), len(V))
        # The report counts V's vertices, not the copies (it counted them, unlike decimate_textured's).
        self.assertEqual(report["vertices_before"], len(V))
        self.assertEqual(report["vertices_after"], len(V2))
        self.assertFalse((basin.segment(V, F) == -1).any())
        self.assertEqual(len(basin.segment(V, F, per="vertex")), len(V))
        labels = np.arange(len(V)) % 3
        V3, F3, L3, report = basin.decimate(V, F, labels, ratio=0.5, policy="lock")
        np.testing.assert_array_equal(L3, labels[report["source_vertex"]])
        # Two boxes touching along an edge, joined at identical positions: an edge of four faces, kept too.
        def box(offset):
            W, G = basin.shape("cube", density=1)[:2]
            return W + offset, G
        A, FA = box(np.zeros(3))
        B, FB = box(np.array([1.0, 1.0, 0.0]) * (A.max(0) - A.min(0)))
        V = np.vstack([A, B])
        F = np.vstack([FA, FB + len(A)])
        N = np.zeros((len(V), 3), dtype=np.float32)
        N[:, 2] = 1
        V2, F2, attrs, _, report = basin.decimate_textured(V, F, {"normal": N}, ratio=1.0)
        self.assertEqual((len(F2), report["skipped_faces"]), (len(F), 0))
        self.assertLess(report["source_vertex"].max(), len(V))

    def test_labels_beyond_int32_or_not_integers(self):
        labels = basin.segment(self.V, self.F)
        for bad in (labels.astype(np.int64) + 2**40, np.full(len(self.F), 2**31),
                    np.full(len(self.F), 2**63, dtype=np.uint64)):
            with self.assertRaisesRegex(basin.OptionError, "beyond a 32-bit integer"):
                basin.decimate(self.V, self.F, bad, ratio=0.5)
        with self.assertRaisesRegex(TypeError, "labels must hold integers"):
            basin.decimate(self.V, self.F, labels + 0.7, ratio=0.5)
        # Any integer type within the range is taken as it is.
        a = basin.decimate(self.V, self.F, labels.astype(np.uint16), ratio=0.5)
        b = basin.decimate(self.V, self.F, labels, ratio=0.5)
        np.testing.assert_array_equal(a[2], b[2])

    def test_shapes_and_types(self):
        with self.assertRaisesRegex(ValueError, r"V must have shape \(n, 3\), not \(26, 2\)"):
            basin.segment(self.V[:, :2], self.F)
        with self.assertRaisesRegex(TypeError, "F must hold integers"):
            basin.segment(self.V, self.F.astype(np.float64))
        with self.assertRaises(ValueError):
            basin.segment(self.V, self.F.reshape(-1))

    def test_options(self):
        with self.assertRaisesRegex(basin.OptionError, "ratio"):
            basin.decimate(self.V, self.F, ratio=2)
        with self.assertRaisesRegex(basin.OptionError, "curve_tolerance"):
            basin.decimate(self.V, self.F, curve_tolerance=-1)
        with self.assertRaisesRegex(basin.OptionError, "unknown policy 'keep'"):
            basin.decimate(self.V, self.F, policy="keep")
        with self.assertRaisesRegex(basin.OptionError, "labels"):
            basin.decimate(self.V, self.F, policy="lock")
        with self.assertRaisesRegex(basin.OptionError, "5 labels for 48 faces"):
            basin.decimate(self.V, self.F, np.zeros(5, dtype=np.int32), labels_per="face")
        with self.assertRaisesRegex(basin.OptionError, "covariance"):
            basin.segment(self.V, self.F, height="gaussian")
        self.assertTrue(issubclass(basin.OptionError, basin.Error))


class Files(unittest.TestCase):
    def test_round_trip(self):
        V, F, _ = cube(3)
        with tempfile.TemporaryDirectory() as d:
            for ext in ("obj", "off", "ply", "stl"):
                path = os.path.join(d, "cube." + ext)
                basin.save(path, V, F, binary=(ext == "ply"))
                V2, F2 = basin.load(path, weld=(ext == "stl"))  # STL stores corners, not shared vertices
                self.assertEqual(F2.shape, F.shape, ext)
                self.assertEqual(V2.shape, V.shape, ext)
                if ext != "stl":
                    np.testing.assert_allclose(V2, V, atol=1e-6, err_msg=ext)
                    np.testing.assert_array_equal(F2, F, err_msg=ext)
            self.assertEqual(sorted(os.listdir(d)), ["cube.obj", "cube.off", "cube.ply", "cube.stl"])

    def test_io_errors_name_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            missing = os.path.join(d, "missing.obj")
            with self.assertRaisesRegex(basin.IoError, "missing.obj"):
                basin.load(missing)
            with self.assertRaises(OSError):
                basin.load(missing)
            V, F, _ = cube(2)
            with self.assertRaisesRegex(basin.IoError, "nowhere"):
                basin.save(os.path.join(d, "nowhere", "x.ply"), V, F)
            with self.assertRaisesRegex(basin.IoError, "unknown"):
                basin.save(os.path.join(d, "x.unknown"), V, F)


class OptionTable(unittest.TestCase):
    """basin.options(): the rows the CLI, the C API and this module read. Each is a keyword of segment or
    decimate whose default is the row's, and each refuses a value out of its range naming it."""

    TABLES = {"segment": basin.segment, "decimate": basin.decimate}

    def test_rows_are_the_c_api_fields(self):
        names = {t: [r["name"] for r in basin.options(t)] for t in ("segment", "decimate", "crease_merge")}
        self.assertIn("crease_weight", names["decimate"])
        self.assertIn("curve_tolerance", names["decimate"])
        self.assertIn("noise", names["segment"])
        self.assertEqual(names["crease_merge"], ["min_crease_fraction", "crease_angle_deg"])
        with self.assertRaisesRegex(basin.OptionError, "unknown option table"):
            basin.options("render")

    def test_each_default_is_what_leaving_it_out_gives(self):
        V, F, _ = cube(4)
        plain = {"segment": basin.segment(V, F), "decimate": basin.decimate(V, F)}
        for table, function in self.TABLES.items():
            for row in basin.options(table):
                if row["min_open"] and row["default"] == row["min"]:
                    continue  # "not set" (regions, target_faces): leaving the keyword out says it
                with self.subTest(table=table, option=row["name"]):
                    got = function(V, F, **{row["name"]: row["default"]})
                    if table == "segment":
                        np.testing.assert_array_equal(got, plain["segment"])
                    else:
                        np.testing.assert_array_equal(got[0], plain["decimate"][0])
                        np.testing.assert_array_equal(got[1], plain["decimate"][1])

    def test_each_row_refuses_out_of_range(self):
        V, F, _ = cube(4)
        for table, function in self.TABLES.items():
            for row in basin.options(table):
                if row["type"] == "bool":
                    continue
                if row["type"] == "choice":
                    bad = "no-such-name"
                elif np.isfinite(row["min"]):
                    bad = row["min"] if row["min_open"] else row["min"] - 1
                else:
                    bad = row["max"] if row["max_open"] else row["max"] + 1
                if row["type"] == "integer":
                    bad = int(bad)
                with self.subTest(table=table, option=row["name"], value=bad):
                    with self.assertRaisesRegex(basin.OptionError, row["name"]):
                        function(V, F, **{row["name"]: bad})

    def test_unknown_and_mistyped_keywords(self):
        V, F, _ = cube(4)
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'creaseweight'"):
            basin.decimate(V, F, creaseweight=1)
        with self.assertRaisesRegex(TypeError, "smooth must be an int"):
            basin.segment(V, F, smooth=2.5)
        with self.assertRaisesRegex(basin.OptionError, r"target_faces must be in 1\.\.2147483647"):
            basin.decimate(V, F, target_faces=0)
        # numpy's integer scalars are ints (what len() arithmetic on arrays and arr.sum() give); its bools are not.
        self.assertEqual(basin.decimate(V, F, faces=np.int64(50))[3]["target_faces"], 50)
        self.assertEqual(len(np.unique(basin.segment(V, F, regions=np.int32(3)))), 3)
        with self.assertRaisesRegex(TypeError, "smooth must be an int"):
            basin.segment(V, F, smooth=np.True_)
        # The keywords before the table still name their rows.
        self.assertEqual(basin.decimate(V, F, faces=50)[3]["target_faces"], 50)
        self.assertEqual(basin.decimate(V, F, target_faces=50)[3]["target_faces"], 50)

    def test_new_rows_reach_the_library(self):
        V, F, _ = cube(8)
        noisy = basin.segment(V, F, noise=2.0, threshold=0.0, min_depth=0.0)
        calm = basin.segment(V, F, threshold=0.0, min_depth=0.0)
        self.assertFalse(np.array_equal(noisy, calm), "noise= changed nothing")


def seamed_sheet(n=24):
    """A sheet split at x = 1/2 into two UV islands, as a GPU buffer holds it: the seam's vertices twice, with
    u = x on the left and u = x + 10 on the right."""
    half = n // 2
    V, UV, index = [], [], {}
    for side in (0, 1):
        for j in range(n + 1):
            for i in range(half if side else 0, (n if side else half) + 1):
                index[(side, i, j)] = len(V)
                x, y = i / n, j / n
                V.append((x, y, 0.04 * np.sin(5 * x) * np.cos(3 * y)))
                UV.append((x + 10 * side, y))
    F = []
    for j in range(n):
        for i in range(n):
            s = 1 if i >= half else 0
            a, b = index[(s, i, j)], index[(s, i + 1, j)]
            c, d = index[(s, i + 1, j + 1)], index[(s, i, j + 1)]
            F += [(a, b, c), (a, c, d)]
    return np.array(V), np.array(F), np.array(UV, dtype=np.float32)


class Textured(unittest.TestCase):
    def check_islands(self, V2, F2, uv2):
        for face in F2:
            u = uv2[face, 0]
            right = u > 5
            self.assertTrue(right.all() or not right.any(), "a face spans both islands")
            np.testing.assert_allclose(u - 10 * right, V2[face, 0], atol=2e-3)

    def test_seams_are_kept_and_uvs_carried(self):
        V, F, UV = seamed_sheet()
        V2, F2, attrs, labels2, report = basin.decimate_textured(V, F, {"uv": UV}, ratio=0.1, keep_borders=False)
        self.assertIsNone(labels2)
        self.assertEqual(report["stop"], "target reached")
        self.assertLessEqual(len(F2), int(np.ceil(0.1 * len(F))))
        self.assertEqual(attrs["uv"].shape, (len(V2), 2))
        self.assertGreater(report["seam_edges"], 0)
        self.check_islands(V2, F2, attrs["uv"])
        self.assertEqual(report["source_vertex"].shape, (len(V2),))
        # The report counts the vertices as the buffers do, split at the seams.
        self.assertEqual(report["vertices_after"], len(V2))
        self.assertEqual(report["vertices_before"], len(V))
        with self.assertRaisesRegex(basin.OptionError, "uv"):
            basin.decimate_textured(V, F, {"uv": UV[:-1]})
        # A width its name's kind does not have (the C API refuses it too): a 1-column normal was made (1, 0, 0).
        with self.assertRaisesRegex(basin.OptionError, "'normal' has 1 columns; its name says 3"):
            basin.decimate_textured(V, F, {"normal": UV[:, :1]})
        with self.assertRaisesRegex(basin.OptionError, "'uv' has 3 columns"):
            basin.decimate_textured(V, F, {"uv": np.hstack([UV, UV[:, :1]])})
        bad = UV.copy()
        bad[3, 0] = np.nan
        with self.assertRaises(basin.MeshError):
            basin.decimate_textured(V, F, {"uv": bad})

    def test_lod_chain(self):
        V, F, UV = seamed_sheet()
        normals = np.tile(np.array([[0, 0, 1]], dtype=np.float32), (len(V), 1))
        lods = basin.decimate_lods(V, F, [0.5, 0.25, 0.1], attributes={"uv": UV, "normal": normals},
                                   keep_borders=False)
        self.assertEqual(len(lods), 3)
        counts = [len(F2) for _, F2, _, _, _ in lods]
        self.assertTrue(counts[0] > counts[1] > counts[2], counts)
        for V2, F2, attrs, _, _ in lods:
            self.check_islands(V2, F2, attrs["uv"])
            np.testing.assert_allclose(np.linalg.norm(attrs["normal"], axis=1), 1.0, atol=1e-5)
        plain = basin.decimate_lods(V, F, [0.5, 0.1])
        self.assertEqual(len(plain), 2)
        with self.assertRaises(basin.OptionError):
            basin.decimate_lods(V, F, [0.1, 0.5])


if __name__ == "__main__":
    unittest.main(verbosity=1)
