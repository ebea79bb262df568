"""The relief explorer (docs/explore.md): its WebAssembly evaluator against the native command line.

The same models/ sources compiled twice — by g++ into `gearopt`, by em++ into
build/explorer/gearopt_explorer.wasm (scripts/build-explorer.sh, run by scripts/test.sh) — must
give the same numbers for the same design. The module runs under Node (tests/explorer/evaluate.js)
on the model document `gearopt convert --json` writes.

Run by scripts/test.sh:  PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import json
import os
import pathlib
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
GEARS = ROOT / "configs" / "gears"
BINARY = pathlib.Path(os.environ.get("GEAROPT_BINARY", ROOT / "build" / "gearopt"))
ASSETS = pathlib.Path(os.environ.get("GEAROPT_EXPLORER_DIR", ROOT / "build" / "explorer"))
EVALUATE = ROOT / "tests" / "explorer" / "evaluate.js"

# Same code, two compilers and two C libraries: g++ with glibc's libm and Eigen's SSE2 kernels
# against clang with musl's libm and scalar Eigen. Their sums and transcendental functions may
# differ in the last bit; through the load-sharing solve that is a few ulps, far below this.
REL = 1e-12


def require_explorer():
    if not (ASSETS / "gearopt_explorer.wasm").is_file():
        pytest.fail(f"no explorer module in {ASSETS}: scripts/test.sh builds it (bash scripts/build-explorer.sh)")
    if shutil.which("node") is None:
        pytest.fail("node is not installed: scripts/setup.sh --test installs it")


# Where the commands run unless told: their CSV files and charts go there, not into the checkout.
SCRATCH = tempfile.mkdtemp(prefix="gearopt-explorer-test-")


def gearopt(*args, cwd=None):
    r = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True, cwd=cwd or SCRATCH,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return r


def native_json(*args):
    return json.loads(gearopt(*args, "--quiet", "--json", "-").stdout)


def wasm(tmp_path, model, cases, **extra):
    document = tmp_path / "model.json"
    gearopt("convert", model, "--quiet", "--json", document)
    request = tmp_path / "request.json"
    request.write_text(json.dumps({"document": str(document), "cases": cases, **extra}))
    r = subprocess.run(["node", str(EVALUATE), str(ASSETS), str(request)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def assert_close(wasm_value, native_value, what, rel=REL):
    a, b = np.asarray(wasm_value, dtype=float).ravel(), np.asarray(native_value, dtype=float).ravel()
    assert a.shape == b.shape, what
    # Relative to the largest magnitude of the quantity: curves cross zero.
    scale = max(np.max(np.abs(b)), np.finfo(float).tiny)
    worst = np.max(np.abs(a - b)) / scale
    assert worst <= rel, f"{what}: WASM and native differ by {worst:.3g} relative"
    return worst


def relief_sets(relief):
    """--set options of a [type, start_key, start, amount] pair of reliefs."""
    sets = []
    for gear, r in zip(("pinion", "gear"), relief):
        if r is None:
            continue
        sets += ["--set", f"modification.{gear}.type={r[0]}"]
        if r[0] != "none":
            # Setting one start key drops the model's other (src/io/overrides.cpp).
            sets += ["--set", f"modification.{gear}.{r[1]}={r[2]!r}", "--set", f"modification.{gear}.amount={r[3]!r}"]
            if len(r) > 4:  # root relief: [..., root_start_roll_deg, root_amount]
                sets += ["--set", f"modification.{gear}.root_start_roll_deg={r[4]!r}",
                         "--set", f"modification.{gear}.root_amount={r[5]!r}"]
    return sets


# The models the page must work with: the manual's three test cases (TEST-3 digitised, its .MOD
# beside it), a metric model, each with its own relief and with reliefs the sliders set.
DESIGNS = [
    ("TEST-1.IN", None, None),
    ("TEST-1.IN", [["linear", "start_roll_deg", 25.05, 0.001005], ["parabolic1", "start_diameter", 3.6, 0.0009]], 500.0),
    # Tip and root relief (the page's root sliders: root_start_roll_deg between the start of active
    # profile, 10.76°, and the tip relief's start; root_amount in inches).
    ("TEST-1.IN", [["linear", "start_roll_deg", 25.05, 0.001005, 14.0, 0.0004],
                   ["parabolic1", "start_roll_deg", 24.0, 0.0009, 13.0, 0.0003]], None),
    ("TEST-2.IN", None, None),
    ("TEST-2.IN", [["parabolic2", "start_roll_deg", 24.0, 0.0008], ["none", "start_roll_deg", 0, 0]], None),
    ("TEST-3.IN", None, None),
    ("TEST-3.IN", [["linear", "start_roll_deg", 26.0, 0.0006], None], 600.0),
    ("TEST-1-metric.yaml", None, None),
    ("TEST-1-metric.yaml", [["linear", "start_diameter", 91.5, 25.0], ["linear", "start_roll_deg", 25.0, 22.0]], 60.0),
]


@pytest.mark.parametrize("model,relief,torque", DESIGNS)
def test_wasm_static_matches_native_static(tmp_path, model, relief, torque):
    require_explorer()
    result = wasm(tmp_path, GEARS / model, [{"relief": relief, "torque": torque}])["cases"][0]
    args = ["static", GEARS / model, *relief_sets(relief or [None, None])]
    if torque is not None:
        args += ["--torque", repr(torque)]
    native = native_json(*args)
    for key in ("ste_ptp_m", "ste_m", "pair_load_N", "contact_ratio", "loaded_contact_ratio", "transmitted_load_N",
                "mean_mesh_stiffness_N_per_m"):
        assert_close(result[key], native[key], f"{model} {key}")
    # The fillet stress rests on the fillet's radius of curvature at the critical section, from
    # the generating path's analytic derivatives (models/cutter.cpp): the same 1e-12 as the rest.
    stress_rel = REL
    assert_close(result["critical_fillet_radius_m"], [native["geometry"]["pinion"]["critical_fillet_radius_m"],
                                                      native["geometry"]["gear"]["critical_fillet_radius_m"]],
                 f"{model} critical fillet radius", rel=stress_rel)
    for key in ("pinion_fillet_stress_Pa", "gear_fillet_stress_Pa"):
        assert_close(result[key], native[key], f"{model} {key}", rel=stress_rel)
    assert_close(result["max_fillet_stress_Pa"], [native["max_fillet_stress_Pa"]["pinion"],
                                                  native["max_fillet_stress_Pa"]["gear"]], f"{model} max fillet stress",
                 rel=stress_rel)
    # The page prints the PTP STE as the summary does, digit for digit.
    summary = gearopt(*args).stdout
    line = next(l for l in summary.splitlines() if "static transmission error PTP" in l)
    assert line.split("PTP", 1)[1].strip() == result["ste_ptp_text"], line


def test_wasm_harris_matches_native_harris(tmp_path):
    require_explorer()
    torques = [100.0, 350.0, 700.0, 1000.0, 1400.0]
    result = wasm(tmp_path, GEARS / "TEST-1.IN", [{"relief": None, "torque": None, "harris": torques}])["cases"][0]
    native = native_json("harris", GEARS / "TEST-1.IN", "--torques", ",".join(map(repr, torques)))
    assert_close(result["harris_ste_ptp_m"], native["ste_ptp_m"], "Harris map")


def test_wasm_survey_matches_native_sweep(tmp_path):
    """The explorer's survey is the sweep's first pass (chunks of 8 speeds, each from the static state)."""
    require_explorer()
    rpms = [7000.0 + 500.0 * i for i in range(9)]
    result = wasm(tmp_path, GEARS / "TEST-1.IN", [{"relief": None, "torque": None, "survey": rpms}])["cases"][0]
    native = native_json("sweep", GEARS / "TEST-1.IN", "--from", "7000", "--to", "11000", "--step", "500")
    grid = [i for i, refined in enumerate(native["refined"]) if not refined]
    assert [native["rpm"][i] for i in grid] == rpms
    for key in ("dynamic_factor", "dynamic_load_factor", "max_dynamic_load_N"):
        # The orbit is found by Newton iterations to a tolerance of 1e-7 of the static deflection
        # (DynamicOptions::tolerance); last-bit differences in the mesh may end them one step apart.
        assert_close([s[key] for s in result["survey"]], [native[key][i] for i in grid], f"survey {key}", rel=1e-7)
    assert [s["settled"] for s in result["survey"]] == [native["settled"][i] for i in grid]


def test_relief_yaml_reads_back_to_the_same_numbers(tmp_path):
    """The lines the page writes for a slider design, in a model file, give the page's numbers."""
    require_explorer()
    relief = [["parabolic1", "start_roll_deg", 24.873, 0.00097, 14.2, 0.00031], ["linear", "start_diameter", 3.61, 0.00102]]
    result = wasm(tmp_path, GEARS / "TEST-1.yaml", [{"relief": relief, "torque": None, "yaml": True}])["cases"][0]
    # TEST-1.yaml without its modification section, then the page's.
    lines, keep, inside = (GEARS / "TEST-1.yaml").read_text().splitlines(keepends=True), [], False
    for line in lines:
        if line[:1].isalpha():
            inside = line.startswith("modification:")
        if not inside:
            keep.append(line)
    assert "    root_start_roll_deg: 14.2  # deg\n    root_amount: 0.00031  # in\n" in result["relief_yaml"][0]
    assert "root_" not in result["relief_yaml"][1]  # no root relief: no root keys
    model = tmp_path / "design.yaml"
    model.write_text("".join(keep) + "modification:\n" + "".join(result["relief_yaml"]))
    native = native_json("static", model)
    assert native["ste_ptp_m"] == result["ste_ptp_m"] or assert_close(result["ste_ptp_m"], native["ste_ptp_m"], "PTP")
    assert_close(result["ste_m"], native["ste_m"], "STE of the written design")


# The slice models (issue 25 item 4): `gearopt static` does not solve them yet (the command layer
# wires them with issue 21), so the native side is the same session calls built by g++
# (tests/explorer/evaluate_native.cpp), which tests/src/explorer_slices_test.cpp checks against the
# models' own static solutions (models/helical_static.hpp, models/bevel_mesh.hpp) bit for bit.
NATIVE = pathlib.Path(os.environ.get("GEAROPT_EXPLORER_NATIVE", ROOT / "build" / "gearopt_explorer_native"))


def native_session(tmp_path, request):
    path = tmp_path / "native-request.json"
    path.write_text(json.dumps(request))
    r = subprocess.run([str(NATIVE), str(path)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


SLICED = [
    ("HELICAL-1.yaml", None, None, None),
    # A tip relief, a crowned pinion, misalignment (µm; the metric model's units) and another torque.
    ("HELICAL-1.yaml", [["linear", "start_roll_deg", 27.0, 12.0], None],
     {"lead_modification.pinion.crowning": 8.0, "mesh.misalignment": 15.0,
      "lead_modification.pinion.end_relief_ii.amount": 5.0, "lead_modification.pinion.end_relief_ii.length": 4.0},
     150.0),
    ("BEVEL-32-32.yaml", None, None, None),
    ("BEVEL-32-32.yaml", [["linear", "start_percent", 40.0, 2e-5], ["parabolic1", "start_roll_deg", 24.0, 1.5e-5]],
     None, 250.0),
    # Tip and root relief on every Tredgold slice (the bevel report's design variables), and on a crowned face.
    ("BEVEL-32-32.yaml", [["linear", "start_roll_deg", 24.0, 1e-5, 19.0, 1.5e-5],
                          ["linear", "start_roll_deg", 22.0, 1e-5, 17.0, 1e-5]], None, None),
    ("HELICAL-1.yaml", [["linear", "start_roll_deg", 27.0, 12.0, 20.0, 6.0], None],
     {"lead_modification.pinion.crowning": 8.0}, None),
]


# The sliced dynamic survey (the page's live dynamic factor): ten speeds, across the survey chunk of 8
# (the ninth starts from the static state again), the WebAssembly build a speed at a time as the page
# asks for them, the native build the whole list at once.
SLICED_SURVEY = [
    ("HELICAL-1.yaml", None, None, None, [1500.0 + 330.0 * i for i in range(10)]),
    ("HELICAL-1.yaml", [["linear", "start_roll_deg", 27.0, 12.0], None],
     {"lead_modification.pinion.crowning": 8.0, "mesh.misalignment": 15.0}, 150.0,
     [2000.0 + 400.0 * i for i in range(10)]),
    ("BEVEL-32-32.yaml", None, None, None, [500.0 + 350.0 * i for i in range(11)]),
    ("BEVEL-32-32.yaml", [["linear", "start_percent", 40.0, 2e-5], None], None, 250.0,
     [1000.0 + 300.0 * i for i in range(10)]),
]


@pytest.mark.parametrize("model,relief,face,torque,rpms", SLICED_SURVEY)
def test_wasm_sliced_survey_matches_the_native_session(tmp_path, model, relief, face, torque, rpms):
    require_explorer()
    case = {"relief": relief, "torque": torque, "survey": rpms}
    if face:
        case["face"] = face
    result = wasm(tmp_path, GEARS / model, [dict(case, survey_piece=1)])["cases"][0]
    native = native_session(tmp_path, {"document": str(tmp_path / "model.json"), "cases": [case]})["cases"][0]
    assert [s["rpm"] for s in result["survey"]] == [s["rpm"] for s in native["survey"]] == rpms
    assert [s["settled"] for s in result["survey"]] == [s["settled"] for s in native["survey"]]
    assert all(s["settled"] and s["finite"] for s in native["survey"]), native["survey"]
    for key in ("dynamic_factor", "dynamic_load_factor", "max_dynamic_load_N"):
        # The same steady states from the same sliced mesh: the tables' and the static solutions'
        # last bits (1e-13, test_wasm_slices_match_the_native_session) carried through the
        # shooting's Newton iterations, each speed of a chunk starting from its predecessor's orbit,
        # so a difference passes down the chunk. Measured (docs/explore.md): here 9e-15 (relieved
        # bevel) to 1.3e-12 (unmodified bevel at 2600 rpm); HELICAL-1 misaligned and crowned over 24
        # speeds up to 1.3e-10 (the browser test). The orbit itself is found to 1e-7 of the static
        # deflection (DynamicOptions::tolerance); 1e-9 is two orders below that.
        assert_close([s[key] for s in result["survey"]], [s[key] for s in native["survey"]], f"{model} survey {key}",
                     rel=1e-9)
    assert [s["response"] for s in result["survey"]] == [s["response"] for s in native["survey"]]


@pytest.mark.parametrize("model,relief,face,torque", SLICED)
def test_wasm_slices_match_the_native_session(tmp_path, model, relief, face, torque):
    require_explorer()
    case = {"relief": relief, "torque": torque, "harris": [100.0, 200.0, 300.0]}
    if face:
        case["face"] = face
    result = wasm(tmp_path, GEARS / model, [case])["cases"][0]
    native = native_session(tmp_path, {"document": str(tmp_path / "model.json"), "cases": [case]})["cases"][0]
    assert result["kind"] == native["kind"] == ("face" if model.startswith("HELICAL") else "bevel")
    numbers = ["ste_ptp_m", "angular_ste_ptp_rad", "mean_mesh_stiffness_N_per_m", "reference_load_N",
               "max_fillet_stress_Pa", "unmodified_ste_ptp_m", "contact_ratio", "harris_ste_ptp_m"]
    arrays = ["ste_m", "unmodified_ste_m", "mesh_stiffness_N_per_m", "pinion_fillet_stress_Pa", "gear_fillet_stress_Pa"]
    if result["kind"] == "face":
        numbers += ["face_load_factor", "face_load_factor_position_m", "instantaneous_load_factor",
                    "mean_line_load_N_per_m", "peak_line_load_N_per_m", "unmodified_face_load_factor"]
        arrays += ["cycle_line_load_N_per_m", "line_load_N_per_m", "face_position_m"]
    else:
        arrays += ["slice_load_share", "slice_ste_m"]
        for key in ("ste_ptp_m", "load_share", "mean_mesh_stiffness_N_per_m", "max_line_load_N_per_m"):
            assert_close([s[key] for s in result["slices"]], [s[key] for s in native["slices"]], f"{model} slices {key}")
        assert [s["ste_ptp_text"] for s in result["slices"]] == [s["ste_ptp_text"] for s in native["slices"]]
    # The PTP STE is a difference of two STE values: its rounding is the STE curve's. HELICAL-1's
    # aligned face has a PTP of 0.31 µm on a mean approach of 7 µm, so the STE's 1.6e-13 becomes
    # 1.2e-12 of the PTP; it is measured against the STE curve's magnitude.
    ste_scale = max(abs(v) for v in native["ste_m"])
    for key, scale in (("ste_ptp_m", ste_scale), ("unmodified_ste_ptp_m", ste_scale), ("harris_ste_ptp_m", ste_scale),
                       ("angular_ste_ptp_rad", ste_scale / native["reference_radius_m"])):
        numbers.remove(key)
        worst = max(abs(a - b) for a, b in zip(np.ravel(result[key]), np.ravel(native[key]))) / scale
        assert worst <= REL, f"{model} {key}: WASM and native differ by {worst:.3g} of the STE"
    if relief and any(r and len(r) > 4 for r in relief):
        # Root relief as the model reader takes it: `gearopt static` of the model with those keys
        # (the sliced static solution of the command line) gives the page's PTP STE.
        args = ["static", GEARS / model, *relief_sets(relief)]
        for key, value in (face or {}).items():
            args += ["--set", f"{key}={value!r}"]
        if torque is not None:
            args += ["--torque", repr(torque)]
        cli = native_json(*args)
        assert abs(result["ste_ptp_m"] - cli["ste_ptp_m"]) <= REL * ste_scale, (result["ste_ptp_m"], cli["ste_ptp_m"])
        assert abs(result["ste_ptp_m"] - result["unmodified_ste_ptp_m"]) > 1e-3 * result["unmodified_ste_ptp_m"]
    for key in numbers + arrays:
        # Each slice's line load at each position (48 slices x 121 positions of HELICAL-1) differs by
        # up to 2.6e-12 of its peak between the builds while their sum over the face (the STE,
        # K_Hβ, the cycle means: 1e-13 and below) agrees as the rest: the split between slices at a
        # position is the most sensitive output of the sliced solve (cause not pinned down).
        rel = 1e-11 if key == "line_load_N_per_m" else REL
        assert_close(result[key], native[key], f"{model} {key}", rel=rel)
    # The page prints what the native build prints, digit for digit.
    for key in ("ste_ptp_text", "contact_ratio_text", "face_load_factor_text", "max_fillet_stress_text"):
        assert result.get(key) == native.get(key), key
