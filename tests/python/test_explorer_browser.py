"""The relief explorer page in headless Chromium, driven over the DevTools protocol.

`gearopt explore` writes explore.html; Chromium (Debian's, started by tests/browser/chromium.sh, the
launcher the report's browser test uses too) opens it from disk; the test moves the amount slider
with the mouse, reads the PTP STE the page shows and checks it is what `gearopt static` prints for
that design, downloads the design as a model and checks gearopt reads it back to the same
numbers, takes a screenshot (under results/explorer-browser/) and checks it is not blank, and
checks the console stayed free of errors. Every wait has a deadline. The page's own redraw times
are recorded in results/explorer-browser/timing.json (docs/performance.md); they are not asserted.

Run by scripts/test.sh:  PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import base64
import json
import pathlib
import shutil
import subprocess
import time
import urllib.request

import numpy as np
import pytest

from test_explorer import GEARS, ROOT, gearopt, require_explorer

CHROMIUM = ROOT / "tests" / "browser" / "chromium.sh"
RESULTS = ROOT / "results" / "explorer-browser"


def deadline_loop(what, timeout, poll=0.05):
    """Yields until the caller breaks out; fails the test once `timeout` seconds have passed."""
    end = time.monotonic() + timeout
    while True:
        yield
        if time.monotonic() > end:
            pytest.fail(f"timed out after {timeout} s waiting for {what}")
        time.sleep(poll)


class Browser:
    """Headless Chromium and one page target, over its DevTools websocket."""

    def __init__(self, profile, log):
        import websocket  # Debian's python3-websocket (scripts/setup.sh --test)

        self.log = open(log, "w")
        self.process = subprocess.Popen(
            ["bash", str(CHROMIUM), str(profile), "--remote-debugging-port=0", "--remote-debugging-address=127.0.0.1",
             "--window-size=1400,1900", "--enable-logging=stderr", "--v=0", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=self.log)
        port_file = profile / "DevToolsActivePort"
        for _ in deadline_loop("Chromium's DevTools port", 60):
            if self.process.poll() is not None:
                pytest.fail(f"chromium exited with {self.process.returncode}: {pathlib.Path(log).read_text()[-2000:]}")
            if port_file.is_file() and len(port_file.read_text().splitlines()) >= 2:
                break
        port = int(port_file.read_text().splitlines()[0])
        for _ in deadline_loop("Chromium's page target", 30):
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
                pages = [t for t in json.load(r) if t.get("type") == "page"]
            if pages:
                break
        self.ws = websocket.create_connection(pages[0]["webSocketDebuggerUrl"], timeout=30, suppress_origin=True)
        self.next_id = 0
        self.events = []
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")

    def call(self, method, params=None, timeout=60):
        self.next_id += 1
        ident = self.next_id
        self.ws.send(json.dumps({"id": ident, "method": method, "params": params or {}}))
        for _ in deadline_loop(method, timeout, poll=0):
            message = json.loads(self.ws.recv())
            if message.get("id") == ident:
                if "error" in message:
                    pytest.fail(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def evaluate(self, expression, timeout=60):
        result = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                "awaitPromise": True}, timeout)
        if "exceptionDetails" in result:
            pytest.fail(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, expression, what, timeout):
        for _ in deadline_loop(what, timeout, poll=0.1):
            if self.evaluate(expression):
                return

    def click(self, x, y):
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1})

    def centre(self, element_id):
        box = self.evaluate(f"(() => {{ const e = document.getElementById('{element_id}'); e.scrollIntoView(); "
                            f"const r = e.getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; }})()")
        return box

    def console_errors(self):
        errors = []
        for e in self.events:
            method, params = e.get("method"), e.get("params", {})
            if method == "Runtime.exceptionThrown":
                errors.append(json.dumps(params.get("exceptionDetails", {}))[:500])
            elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert", "warning"):
                errors.append(" ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", [])))
            elif method == "Log.entryAdded" and params.get("entry", {}).get("level") in ("error", "warning"):
                errors.append(params["entry"].get("text", ""))
        return errors

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:  # noqa: BLE001 - the process is ended below either way
            pass
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(timeout=20)
        self.log.close()


@pytest.fixture
def browser(tmp_path):
    require_explorer()
    if shutil.which("chromium") is None and shutil.which("chromium-browser") is None:
        pytest.fail("chromium is not installed: scripts/setup.sh --test installs it")
    b = Browser(tmp_path / "profile", tmp_path / "chromium.log")
    yield b
    b.close()


def printed_ptp(*args):
    line = next(l for l in gearopt("static", *args).stdout.splitlines() if "static transmission error PTP" in l)
    return line.split("PTP", 1)[1].strip()


def open_page(browser, page):
    browser.call("Page.navigate", {"url": page.as_uri()})
    # Loaded: the evaluator started, the first static redraw and the refined survey are done; or
    # the page reported an error (then at once).
    browser.wait_for("window.gearoptExplorer && (window.gearoptExplorer.errors.length > 0 || "
                     "(window.gearoptExplorer.ready && "
                     "document.getElementById('survey-state').textContent.startsWith('refined')))",
                     "the page to load and finish its survey", 180)
    assert browser.evaluate("window.gearoptExplorer.errors") == []


def not_blank(png, what):
    from matplotlib import image  # Debian's python3-matplotlib, as the Python example uses

    pixels = image.imread(png)[:, :, :3]
    assert pixels.std() > 0.05, f"{what}: the screenshot is blank"
    # The current design's colour (uPlot series 1, #1f77b4) is drawn in the charts.
    blue = np.all(np.abs(pixels - np.array([0x1f, 0x77, 0xb4]) / 255.0) < 0.08, axis=2).sum()
    assert blue > 500, f"{what}: no chart curve in the screenshot ({blue} pixels of the current design's colour)"


def open_with_downloads(browser, tmp_path, model):
    """explore.html of `model` opened, downloads going to the folder returned."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    gearopt("explore", GEARS / model, "--out", tmp_path, "--quiet")
    downloads = tmp_path / "downloads"
    downloads.mkdir()
    browser.call("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)})
    open_page(browser, tmp_path / "explore.html")
    return downloads


def download_design(browser, downloads):
    """Clicks the page's download button; the YAML file it wrote."""
    left, top, width, height = browser.centre("download")
    browser.click(left + width / 2, top + height / 2)
    for _ in deadline_loop("the downloaded design", 30):
        files = [f for f in downloads.iterdir() if f.suffix == ".yaml"]
        if files:
            return files[0]


@pytest.mark.parametrize("model", ["TEST-1.IN", "TEST-2.IN", "TEST-3.IN", "TEST-1-metric.yaml"])
def test_the_page_loads_and_shows_gearopt_static(browser, tmp_path, model):
    gearopt("explore", GEARS / model, "--out", tmp_path, "--quiet")
    open_page(browser, tmp_path / "explore.html")
    shown = browser.evaluate("document.getElementById('ptp-ste').textContent")
    assert shown == printed_ptp(GEARS / model)
    assert browser.evaluate("document.getElementById('contact-ratio').textContent") != "–"
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []


def test_the_amount_slider_moves_the_design_and_the_download_reads_back(browser, tmp_path):
    downloads = open_with_downloads(browser, tmp_path, "TEST-1.IN")
    before = browser.evaluate("document.getElementById('ptp-ste').textContent")

    # Drag-free move: a click on the slider track puts the thumb there (30 % of the range).
    left, top, width, height = browser.centre("pinion-amount-slider")
    browser.click(left + 0.3 * width, top + height / 2)
    browser.wait_for(f"document.getElementById('ptp-ste').textContent !== {json.dumps(before)}",
                     "the PTP STE to change", 30)
    amount = browser.evaluate("document.getElementById('pinion-amount-number').value")
    assert 0 < float(amount) < 0.001, amount  # 30 % of the way from 0 to the slider's top
    shown = browser.evaluate("document.getElementById('ptp-ste').textContent")
    # The displayed PTP STE is gearopt static's for that design, to the printed digits.
    assert shown == printed_ptp(GEARS / "TEST-1.IN", "--set", f"modification.pinion.amount={amount}")

    # The design as a model file: gearopt reads it back to the page's numbers.
    design = download_design(browser, downloads)
    assert printed_ptp(design) == shown
    native = json.loads(gearopt("static", design, "--quiet", "--json", "-").stdout)
    page = browser.evaluate("window.gearoptExplorer.lastStatic.ste_ptp_m")
    assert abs(native["ste_ptp_m"] - page) <= 1e-12 * abs(page)  # the same SI model, two builds (test_explorer.py)
    shutil.copy(design, RESULTS / design.name)

    # Redraw times, as the page measures them (performance.now around evaluation and charts):
    # twenty more slider positions.
    times = []
    left, top, width, height = browser.centre("pinion-amount-slider")
    for i in range(20):
        count = browser.evaluate("window.gearoptExplorer.staticCount")
        browser.click(left + (0.2 + 0.03 * i) * width, top + height / 2)
        browser.wait_for(f"window.gearoptExplorer.staticCount > {count}", "a static redraw", 30)
        times.append(browser.evaluate("window.gearoptExplorer.staticTiming"))
    browser.wait_for("document.getElementById('survey-state').textContent.startsWith('refined')", "the refined survey", 180)
    survey = browser.evaluate("({ms: window.gearoptExplorer.dynamicMs, speeds: window.gearoptExplorer.survey.length})")
    (RESULTS / "timing.json").write_text(json.dumps({
        "static_redraw_ms": [t["total"] for t in times], "static_evaluation_ms": [t["evaluation"] for t in times],
        "static_charts_ms": [t["charts"] for t in times], "refined_survey": survey,
        "user_agent": browser.evaluate("navigator.userAgent")}, indent=1) + "\n")

    shot = browser.call("Page.captureScreenshot", {"format": "png"})
    png = RESULTS / "explore.png"
    png.write_bytes(base64.b64decode(shot["data"]))
    not_blank(png, "explore.html")
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []


# A small, quick study (as tests/src/report_browser_test.cpp's): four designs in a few seconds.
QUICK_STUDY = """torque: 700
speed_band: {rpm: [8000, 9000]}
design: {shapes: linear}
search: {max_evaluations: 400, seed: 2}
dynamic_search: {algorithm: cobyla, max_evaluations: 30}
report:
  speeds: [8000, 9000]
  survey: {from: 8000, to: 9000, step: 500}
  torque_band: {from_percent: 50, to_percent: 110, points: 3}
  harris: {torques: [200, 450, 700]}
duty_cycle:
  cases:
    - {torque: 350, weight: 0.3}
    - {torque: 700, weight: 0.7, speeds: {rpm: [8000, 9000]}}
tolerances: {both: {amount: 0.0001, start_roll_deg: 0.5}, samples: 4}
robust_search: {max_evaluations: 200}
"""


def test_the_report_writes_the_page_with_its_designs(browser, tmp_path):
    (tmp_path / "quick.yaml").write_text(f"model: {GEARS / 'TEST-1.yaml'}\n" + QUICK_STUDY)
    gearopt("report", "quick.yaml", "--quiet", cwd=tmp_path)
    folder = tmp_path / "results" / "quick"
    open_page(browser, folder / "explore.html")
    # The page says where its designs come from, and offers them.
    assert "The report's designs are loaded" in browser.evaluate("document.getElementById('origin').textContent")
    titles = browser.evaluate("Array.from(document.getElementById('design-list').options).map(o => o.text)")
    assert titles == ["the model's relief", "unmodified", "static optimum", "dynamic optimum", "robust optimum"]
    # Loading a design shows what gearopt static prints for the report's model of it.
    for index, model in ((2, "quick-static-optimum.yaml"), (3, "quick-dynamic-optimum.yaml")):
        before = browser.evaluate("window.gearoptExplorer.staticCount")
        browser.evaluate(f"document.getElementById('design-list').value = '{index}'")
        left, top, width, height = browser.centre("load-design")
        browser.click(left + width / 2, top + height / 2)
        browser.wait_for(f"window.gearoptExplorer.staticCount > {before}", "the design's redraw", 30)
        assert browser.evaluate("document.getElementById('ptp-ste').textContent") == printed_ptp(folder / model)
    # explore STUDY finds the same designs in the study's results.
    gearopt("explore", "quick.yaml", "--out", "from-study", "--quiet", cwd=tmp_path)
    open_page(browser, tmp_path / "from-study" / "explore.html")
    assert "4 designs of its results" in browser.evaluate("document.getElementById('origin').textContent")
    assert browser.console_errors() == []


def charts_clip(browser):
    """A screenshot of the page from its numbers to the end of its charts (beyond the window)."""
    top, bottom, width = browser.evaluate(
        "(() => { window.scrollTo(0, 0); const n = document.getElementById('numbers').getBoundingClientRect(); "
        "const c = document.getElementById('charts').getBoundingClientRect(); "
        "return [n.top + window.scrollY, c.bottom + window.scrollY, document.documentElement.clientWidth]; })()")
    return {"format": "png", "captureBeyondViewport": True,
            "clip": {"x": 0, "y": top, "width": width, "height": bottom - top, "scale": 1}}


def native_case(tmp_path, request):
    from test_explorer import native_session

    return native_session(tmp_path, request)["cases"][0]


def check_max_dynamic_factor(browser, tmp_path, document, case):
    """The page's refined survey and its displayed maximum against the native session's survey of the same speeds."""
    browser.wait_for("document.getElementById('survey-state').textContent.startsWith('refined')", "the refined survey", 300)
    page = browser.evaluate("window.gearoptExplorer.survey")
    native = native_case(tmp_path, {"document": str(document), "cases": [dict(case, survey=[r["rpm"] for r in page])]})
    factors = [r["dynamic_factor"] for r in native["survey"]]
    assert [r["settled"] for r in page] == [r["settled"] for r in native["survey"]]
    worst = max(abs(a["dynamic_factor"] - b) for a, b in zip(page, factors)) / max(factors)
    # The warm-started orbits of two builds (test_wasm_sliced_survey_matches_the_native_session):
    # two orders below the shooting tolerance (1e-7).
    assert worst <= 1e-9, f"the page's survey differs from the native session's by {worst:.3g}"
    RESULTS.mkdir(parents=True, exist_ok=True)
    kind = browser.evaluate("window.gearoptExplorer.kind")
    (RESULTS / f"survey-agreement-{kind}.json").write_text(json.dumps({"worst_relative": worst, "speeds": len(page)}) + "\n")
    top = max(range(len(factors)), key=lambda i: factors[i])
    shown = browser.evaluate("document.getElementById('max-dynamic-factor').textContent")
    # Printed as the command line prints it (4 significant digits), at the speed of the maximum.
    number, speed = shown.split(" at ")
    assert number == "%.4g" % factors[top], shown
    assert abs(float(speed.removesuffix(" rpm")) - native["survey"][top]["rpm"]) <= 0.5, shown
    return shown, factors[top]


def test_a_helical_face_lead_sliders_redraw_k_hbeta_and_the_download_reads_back(browser, tmp_path):
    """Issue 25 item 4: the misalignment and crowning sliders of HELICAL-1 move K_Hβ to the native value."""
    downloads = open_with_downloads(browser, tmp_path, "HELICAL-1.yaml")
    assert browser.evaluate("window.gearoptExplorer.kind") == "face"
    document = tmp_path / "model.json"
    gearopt("convert", GEARS / "HELICAL-1.yaml", "--quiet", "--json", document)
    # The model as loaded: the page's PTP STE and K_Hβ are the native session's, to the printed digits.
    aligned = native_case(tmp_path, {"document": str(document), "cases": [{"relief": None, "torque": None}]})
    assert browser.evaluate("document.getElementById('ptp-ste').textContent") == aligned["ste_ptp_text"]
    assert browser.evaluate("document.getElementById('face-load-factor').textContent") == aligned["face_load_factor_text"]

    # Misalignment at 80 % of its slider (the positive side: load gathers at end I), then a pinion
    # crowning at 30 %; each a click on the track.
    values = {}
    for key, at in (("mesh.misalignment", 0.8), ("lead_modification.pinion.crowning", 0.3)):
        element = key.replace(".", "-").replace("_", "-")
        before = browser.evaluate("document.getElementById('face-load-factor').textContent")
        left, top, width, height = browser.centre(element + "-slider")
        browser.click(left + at * width, top + height / 2)
        browser.wait_for(f"document.getElementById('face-load-factor').textContent !== {json.dumps(before)}",
                         f"K_Hβ to change with {key}", 30)
        values[key] = float(browser.evaluate(f"document.getElementById('{element}-number').value"))
    assert values["mesh.misalignment"] > 0 and values["lead_modification.pinion.crowning"] > 0, values
    shown = browser.evaluate("document.getElementById('face-load-factor').textContent")
    native = native_case(tmp_path, {"document": str(document), "cases": [{"relief": None, "torque": None, "face": values}]})
    assert shown == native["face_load_factor_text"]
    assert browser.evaluate("document.getElementById('ptp-ste').textContent") == native["ste_ptp_text"]
    page = browser.evaluate("window.gearoptExplorer.lastStatic")
    assert abs(page["face_load_factor"] - native["face_load_factor"]) <= 1e-12 * native["face_load_factor"]
    assert float(shown) > float(aligned["face_load_factor_text"])  # misalignment loads one end
    # The live dynamic survey of the face (every slice, the page's coarser survey for a face): its
    # displayed maximum dynamic factor is the native session's for the same design and speeds.
    shown_factor, _ = check_max_dynamic_factor(browser, tmp_path, document,
                                               {"relief": None, "torque": None, "face": values})
    assert browser.evaluate("window.gearoptExplorer.survey.length") == \
        browser.evaluate("window.gearoptExplorer.surveySpeeds.refined")

    # The design as a model file: the model reader and the helical static solution give the page's numbers.
    design = download_design(browser, downloads)
    text = design.read_text()
    readback = native_case(tmp_path, {"model": str(design), "cases": [{"relief": None, "torque": None}]})
    assert readback["face_load_factor"] == page["face_load_factor"] or \
        abs(readback["face_load_factor"] - page["face_load_factor"]) <= 1e-12 * page["face_load_factor"]
    assert readback["face_load_factor_text"] == shown
    assert readback["ste_ptp_text"] == browser.evaluate("document.getElementById('ptp-ste').textContent")
    shutil.copy(design, RESULTS / design.name)
    assert "crowning:" in text and "misalignment:" in text

    # Redraw times of the face (48 slices, STE + line loads + a 15-torque Harris map): ten more positions.
    times = []
    left, top, width, height = browser.centre("mesh-misalignment-slider")
    harris = []
    for i in range(10):
        count, maps = browser.evaluate("[window.gearoptExplorer.staticCount, window.gearoptExplorer.harrisCount]")
        browser.click(left + (0.55 + 0.03 * i) * width, top + height / 2)
        browser.wait_for(f"window.gearoptExplorer.staticCount > {count} && window.gearoptExplorer.harrisCount > {maps}",
                         "a static redraw and its Harris map", 30)
        times.append(browser.evaluate("window.gearoptExplorer.staticTiming"))
        harris.append(browser.evaluate("window.gearoptExplorer.harrisMs"))
    # The surveys after the last move: the coarse one, then the refined one once the slider rests.
    log_from = browser.evaluate("window.gearoptExplorer.surveyLog.length")
    browser.wait_for(f"window.gearoptExplorer.surveyLog.slice({log_from}).some(s => s.refined)", "the refined survey", 300)
    surveys = browser.evaluate(f"window.gearoptExplorer.surveyLog.slice({log_from})")
    (RESULTS / "timing-helical.json").write_text(json.dumps({
        "static_redraw_ms": [t["total"] for t in times], "static_evaluation_ms": [t["evaluation"] for t in times],
        "static_charts_ms": [t["charts"] for t in times], "harris_map_after_ms": harris,
        "surveys_after_the_last_move": surveys, "max_dynamic_factor_shown": shown_factor,
        "user_agent": browser.evaluate("navigator.userAgent")}, indent=1) + "\n")
    shot = browser.call("Page.captureScreenshot", charts_clip(browser))
    png = RESULTS / "explore-helical.png"
    png.write_bytes(base64.b64decode(shot["data"]))
    not_blank(png, "explore.html of HELICAL-1")
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []


def test_a_bevel_page_shows_its_slices(browser, tmp_path):
    gearopt("explore", GEARS / "BEVEL-32-32.yaml", "--out", tmp_path, "--quiet")
    open_page(browser, tmp_path / "explore.html")
    assert browser.evaluate("window.gearoptExplorer.kind") == "bevel"
    document = tmp_path / "model.json"
    gearopt("convert", GEARS / "BEVEL-32-32.yaml", "--quiet", "--json", document)
    native = native_case(tmp_path, {"document": str(document), "cases": [{"relief": None, "torque": None}]})
    assert browser.evaluate("document.getElementById('ptp-ste').textContent") == native["ste_ptp_text"]
    rows = browser.evaluate("Array.from(document.getElementById('slice-table').rows).map(r => "
                            "Array.from(r.cells).map(c => c.textContent))")
    assert len(rows) == 1 + 3  # a header and the three Tredgold slices
    assert [r[5] for r in rows[1:]] == [s["ste_ptp_text"] for s in native["slices"]]
    assert [r[6] for r in rows[1:]] == [s["load_share_text"] for s in native["slices"]]
    # The dynamic survey over the bevel pinion's band, on the Tredgold slices: its displayed maximum
    # is the native session's.
    shown, _ = check_max_dynamic_factor(browser, tmp_path, document, {"relief": None, "torque": None})
    surveys = browser.evaluate("window.gearoptExplorer.surveyLog")
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "timing-bevel.json").write_text(json.dumps({
        "surveys": surveys, "max_dynamic_factor_shown": shown,
        "user_agent": browser.evaluate("navigator.userAgent")}, indent=1) + "\n")
    shot = browser.call("Page.captureScreenshot", charts_clip(browser))
    RESULTS.mkdir(parents=True, exist_ok=True)
    png = RESULTS / "explore-bevel.png"
    png.write_bytes(base64.b64decode(shot["data"]))
    not_blank(png, "explore.html of BEVEL-32-32")
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []


# Small sliced reports (as tests/optim/sliced_report_cli_test.cpp's, smaller: the page, not the
# searches, is under test): a bevel pair's tip and root relief on both gears, and the misaligned
# HELICAL-1's tip relief and crowning.
QUICK_BEVEL_STUDY = """objective: ste-ptp
torque: 317
design: {variables: both, shapes: linear, relief: [tip, root]}
search: {algorithm: crs2-lm+bobyqa, max_evaluations: 200, seed: 1}
dynamic_search: {objective: dte-rms, algorithm: crs2-lm+bobyqa, max_evaluations: 20, seed: 1}
report:
  ratio_sweep: {from: 0.9, to: 1.1, step: 0.1}
  design_ratio: 1.0
  bifurcation: {from: 0.9, to: 1.1, points: 3, periods: 4}
"""
QUICK_FACE_STUDY = """objective: face-load-factor
torque: 200
design: {variables: tied, shapes: linear, relief: [tip, crowning]}
search: {algorithm: crs2-lm+bobyqa, max_evaluations: 40, seed: 1}
"""


def sliced_report(tmp_path, model, body):
    (tmp_path / "study.yaml").write_text(f"name: s\nmodel: {GEARS / model}\n" + body)
    gearopt("report", "study.yaml", "--quiet", cwd=tmp_path)
    folder = tmp_path / "results" / "s"
    return folder, json.loads((folder / "summary.json").read_text())


def sliced_static(model, *args):
    """`gearopt static` of a sliced model: the PTP STE it prints (six digits, "4.00309 µm") and its JSON."""
    out = gearopt("static", model, *args).stdout
    line = next(l for l in out.splitlines() if l.strip().startswith("PTP static transmission error"))
    printed = line.split("error", 1)[1].split("(")[0].strip()
    return printed, json.loads(gearopt("static", model, *args, "--quiet", "--json", "-").stdout)


def assert_sliced_ptp(browser, model, *args):
    """The page's PTP STE is gearopt static's of `model`: its SI value to the two builds' agreement
    (1e-12, test_explorer.py), its text (4 digits, as the page prints slices' numbers) the printed
    number's to those digits."""
    printed, native = sliced_static(model, *args)
    page = browser.evaluate("window.gearoptExplorer.lastStatic")
    assert abs(page["ste_ptp_m"] - native["ste_ptp_m"]) <= 1e-12 * native["ste_ptp_m"], (page["ste_ptp_m"], native)
    shown = browser.evaluate("document.getElementById('ptp-ste').textContent")
    value, unit = printed.split()
    assert shown == "%.4g %s" % (float(value), unit), (shown, printed)
    return shown, native


def load_design(browser, title):
    titles = browser.evaluate("Array.from(document.getElementById('design-list').options).map(o => o.text)")
    before = browser.evaluate("window.gearoptExplorer.staticCount")
    browser.evaluate(f"document.getElementById('design-list').value = '{titles.index(title)}'")
    left, top, width, height = browser.centre("load-design")
    browser.click(left + width / 2, top + height / 2)
    browser.wait_for(f"window.gearoptExplorer.staticCount > {before}", f"the redraw of {title}", 60)


def number(browser, element_id):
    return float(browser.evaluate(f"document.getElementById('{element_id}').value"))


def test_the_bevel_report_page_loads_its_root_relief_designs(browser, tmp_path):
    """Issue 25 items 3 and 4: the bevel report's explore.html holds its designs' tip and root relief;
    loading the static optimum shows gearopt static's PTP STE of its written model, and the root-relief
    slider moves it to gearopt static's of the design downloaded."""
    folder, summary = sliced_report(tmp_path, "BEVEL-32-32.yaml", QUICK_BEVEL_STUDY)
    downloads = tmp_path / "downloads"
    downloads.mkdir()
    browser.call("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)})
    open_page(browser, folder / "explore.html")
    assert browser.evaluate("window.gearoptExplorer.kind") == "bevel"
    origin = browser.evaluate("document.getElementById('origin').textContent")
    assert "The report's designs are loaded (the report of study study.yaml" in origin, origin
    titles = browser.evaluate("Array.from(document.getElementById('design-list').options).map(o => o.text)")
    assert titles == ["the model's relief", "unmodified", "static optimum", "dynamic optimum"]

    for design in summary["designs"]:
        load_design(browser, design["title"])
        model = folder / design["model_file"]
        # The displayed PTP STE is gearopt static's of the design's written model, to the printed digits.
        assert_sliced_ptp(browser, model)
        # The sliders hold the design's tip and root relief (SI model: m and deg).
        for gear in ("pinion", "gear"):
            relief = design["relief"][gear]
            if relief["shape"] == "none":
                assert number(browser, f"{gear}-amount-number") == 0.0
                continue
            assert number(browser, f"{gear}-start-number") == relief["start_roll_deg"]
            assert number(browser, f"{gear}-amount-number") == relief["amount_m"]
            assert number(browser, f"{gear}-root-amount-number") == relief.get("root_amount_m", 0.0)
            if relief.get("root_amount_m", 0.0) > 0:
                assert number(browser, f"{gear}-root-start-number") == relief["root_start_roll_deg"]

    # The static optimum, then the pinion's root relief: its start moved to halfway between the
    # start of active profile and the tip relief's start (the search may leave it below the active
    # profile, where no amount changes the STE), then its amount to 70 % of its slider.
    static = next(d for d in summary["designs"] if d["key"] == "static_optimum")
    assert "root_amount_m" in static["relief"]["pinion"], static["relief"]  # the study designs root relief
    load_design(browser, static["title"])
    sap = browser.evaluate("window.gearoptExplorer.geometry.pinion.sap_roll_deg")
    target = sap + 0.5 * (static["relief"]["pinion"]["start_roll_deg"] - sap)
    moved = {}
    for element, at in (("pinion-root-start", None), ("pinion-root-amount", 0.7)):
        lo, hi = browser.evaluate(f"[Number(document.getElementById('{element}-slider').min), "
                                  f"Number(document.getElementById('{element}-slider').max)]")
        at = (target - lo) / (hi - lo) if at is None else at
        before = browser.evaluate("window.gearoptExplorer.staticCount")
        left, top, width, height = browser.centre(element + "-slider")
        browser.click(left + at * width, top + height / 2)
        browser.wait_for(f"window.gearoptExplorer.staticCount > {before}", f"the redraw after {element}", 60)
        moved[element] = browser.evaluate(f"document.getElementById('{element}-number').value")
    assert sap < float(moved["pinion-root-start"]) < static["relief"]["pinion"]["start_roll_deg"], moved
    root = moved["pinion-root-amount"]
    assert float(root) > 0 and float(root) != static["relief"]["pinion"]["root_amount_m"], root
    # gearopt static of the written static optimum with that root amount: the page's number.
    shown, native = assert_sliced_ptp(browser, folder / static["model_file"],
                                      "--set", f"modification.pinion.root_start_roll_deg={moved['pinion-root-start']}",
                                      "--set", f"modification.pinion.root_amount={root}")
    assert native["ste_ptp_m"] != sliced_static(folder / static["model_file"])[1]["ste_ptp_m"]  # the root relief moved it
    # And the design downloaded as a model reads back to it.
    design = download_design(browser, downloads)
    text = design.read_text()
    # The pinion's root amount as written (the shortest text of the same double; the gear's may follow).
    written = [float(l.split(":", 1)[1].split("#")[0]) for l in text.splitlines() if l.strip().startswith("root_amount:")]
    assert written and written[0] == float(root), text
    assert assert_sliced_ptp(browser, design)[0] == shown
    RESULTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(design, RESULTS / "bevel-root-relief-explored.yaml")
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []


def test_the_helical_crowning_report_page_loads_its_designs(browser, tmp_path):
    """Issue 25 items 3 and 4: the face report's explore.html holds its designs' tip relief and crowning;
    each design loaded shows gearopt static's PTP STE and K_Hβ of its written model."""
    folder, summary = sliced_report(tmp_path, "HELICAL-1-misaligned.yaml", QUICK_FACE_STUDY)
    open_page(browser, folder / "explore.html")
    assert browser.evaluate("window.gearoptExplorer.kind") == "face"
    titles = browser.evaluate("Array.from(document.getElementById('design-list').options).map(o => o.text)")
    assert titles == ["the model's relief"] + [d["title"] for d in summary["designs"]]
    for design in summary["designs"]:
        load_design(browser, design["title"])
        _, native = assert_sliced_ptp(browser, folder / design["model_file"])
        page = browser.evaluate("window.gearoptExplorer.lastStatic")
        # K_Hβ of the written model, to the two builds' agreement (test_explorer.py), as printed.
        assert abs(page["face_load_factor"] - native["face_load_factor"]) <= 1e-12 * native["face_load_factor"]
        assert browser.evaluate("document.getElementById('face-load-factor').textContent") == \
            "%.4g" % native["face_load_factor"]
        crowning = design["relief"]["pinion"].get("crowning_m", 0.0)
        # The crowning slider holds the design's (µm in this metric model; one rounding of the unit).
        shown = number(browser, "lead-modification-pinion-crowning-number")
        assert abs(shown * 1e-6 - crowning) <= 1e-15 * max(crowning, 1e-300), (shown, crowning)
        assert number(browser, "mesh-misalignment-number") == 15.0  # the assembly's, every design
    assert browser.evaluate("window.gearoptExplorer.errors") == []
    assert browser.console_errors() == []
