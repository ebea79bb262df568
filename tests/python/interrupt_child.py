"""The child process of the Ctrl-C tests (test_gearopt.py): runs gearopt calls and reports, as
one JSON object per line on standard output, how each ended. The test starts it in a session of
its own, so that the SIGINTs it sends (or this process sends itself) never reach pytest.

  interrupt_child.py once KIND                 one call of KIND, interrupted by the parent: with
                                               GEAROPT_STARTED_FILE set, the module creates that
                                               file once the computation is under way; the parent
                                               waits for it, then sends SIGINT
  interrupt_child.py stress KIND N DELAY SEED  N consecutive calls of KIND, each interrupted by
                                               this process at a random moment in [0, DELAY] s

KIND: sweep, optimise or report.
"""
import json
import os
import pathlib
import random
import signal
import sys
import threading
import time

import numpy as np

import gearopt

ROOT = pathlib.Path(__file__).resolve().parents[2]
GEARS = ROOT / "configs" / "gears"
STUDIES = ROOT / "configs" / "studies"


def plain(value):
    """A result dict as JSON: numpy arrays as lists."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def calls():
    """Each kind's call: long enough (10 s and more) that any interrupt meets it under way."""
    model = gearopt.load(GEARS / "TEST-1.yaml")
    return {
        # 19 001 speeds: warm-started steady states take about 0.5 ms each.
        "sweep": lambda: model.sweep(1000, 20000, 1),
        # ESCH runs its whole budget (it has no tolerance test): 10 million evaluations are hours.
        "optimise": lambda: gearopt.optimise(STUDIES / "TEST-1-static.yaml", algorithm="esch", max_evals=10_000_000),
        "report": lambda: gearopt.report(STUDIES / "TEST-1-report.yaml", out=os.environ.get("GEAROPT_REPORT_OUT")),
    }, model


def report(line):
    print(json.dumps(line), flush=True)


def run(call):
    """Calls it; how it ended, when it returned (time.monotonic, comparable across processes)."""
    try:
        result = call()
        return {"outcome": "completed", "returned": time.monotonic(), "result": plain(result)}
    except gearopt.Interrupted as error:
        return {"outcome": "interrupted", "returned": time.monotonic(), "message": str(error),
                "result": plain(error.result)}
    except KeyboardInterrupt:
        # Raised by Python itself: the signal came before the call had started.
        return {"outcome": "before the call", "returned": time.monotonic()}


def once(kind):
    table, model = calls()
    line = run(table[kind])
    if kind == "sweep":
        # Nothing stays interrupted: the next call runs normally.
        line["next_interrupted"] = bool(model.sweep(3000, 3000, 1)["interrupted"])
    report(line)


def stress(kind, count, delay, seed):
    table, _ = calls()
    call = table[kind]
    rng = random.Random(seed)
    for i in range(count):
        sent = []

        def interrupt():
            sent.append(time.monotonic())
            os.kill(os.getpid(), signal.SIGINT)

        timer = threading.Timer(rng.uniform(0.0, delay), interrupt)
        try:
            timer.start()
            line = run(call)
        except KeyboardInterrupt:
            # Raised by Python itself in the harness: the signal came before the call.
            line = {"outcome": "before the call", "returned": time.monotonic()}
        # A signal that came after the call returned is raised here, in Python: it was not lost,
        # and the call's outcome says so ("completed").
        while True:
            try:
                timer.join()
                time.sleep(0.001)
                break
            except KeyboardInterrupt:
                line["raised_after_the_call"] = True
        line["call"] = i
        line["sent"] = sent[0]
        line.pop("result", None)
        report(line)


if __name__ == "__main__":
    if sys.argv[1] == "once":
        once(sys.argv[2])
    else:
        stress(sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]))
