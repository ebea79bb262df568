// Runs the explorer's WebAssembly evaluator under Node on a model document and prints what it
// computes, as JSON, for tests/python/test_explorer.py to compare with the native command line
// (spur models) or with the same calls built natively (tests/explorer/evaluate_native.cpp: slices).
//
//   node tests/explorer/evaluate.js ASSETS_DIR REQUEST.json
//
// REQUEST: {"document": "<model document path>", "cases": [{"relief": [[type, start_key, start,
// amount(, root_start_roll_deg, root_amount)] | null, ...2], "face": {lead key: value in model units} (a face's lead sliders,
// optional), "torque": model units | null, "harris": [torques] | null,
// "survey": [rpm, ...] | null, "survey_piece": speeds per call (optional)}, ...], "repeat": N (optional: time N static evaluations and redraws,
// the first case's pinion relief varied)}
'use strict';
const fs = require('fs');
const path = require('path');

const [assets, requestPath] = process.argv.slice(2);
const request = JSON.parse(fs.readFileSync(requestPath, 'utf8'));
const create = require(path.resolve(assets, 'gearopt_explorer.js'));

create({wasmBinary: fs.readFileSync(path.join(assets, 'gearopt_explorer.wasm'))}).then((m) => {
  const ex = new m.Explorer();
  const out = {cases: []};
  const check = (error) => { if (error) throw new Error(error); };
  check(ex.load(fs.readFileSync(request.document, 'utf8')));
  for (const c of request.cases) {
    for (let g = 0; g < 2; ++g) {
      const r = c.relief ? c.relief[g] : null;
      check(r === null ? ex.useModelRelief(g) : ex.setRelief(g, r[0], r[1], r[2], r[3], r[4] || 0, r[5] || 0));
    }
    if (c.face) for (const [key, value] of Object.entries(c.face)) check(ex.setFaceKey(key, value));
    if (c.torque !== null && c.torque !== undefined) check(ex.setTorque(c.torque));
    check(ex.evaluateStatic());
    const result = JSON.parse(ex.staticSummary());
    for (const name of JSON.parse(ex.arrayNames())) result[name] = Array.from(ex.array(name));
    if (c.harris) {
      check(ex.harris(c.harris));
      result.harris_ste_ptp_m = Array.from(ex.harrisPtp());
    }
    if (c.survey) {
      // In pieces of survey_piece speeds (the page's steps), or the whole list at once.
      const piece = c.survey_piece || c.survey.length;
      result.survey = [];
      for (let from = 0; from < c.survey.length; from += piece) {
        check(ex.survey(c.survey.slice(from, from + piece), from));
        result.survey.push(...JSON.parse(ex.surveyResult()));
      }
    }
    if (c.yaml) {
      result.relief_yaml = [0, 1].map((g) => {
        const r = c.relief ? c.relief[g] : null;
        return r ? ex.reliefYaml(g, r[0], r[1], r[2], r[3], r[4] || 0, r[5] || 0) : null;
      });
    }
    out.cases.push(result);
  }
  if (request.repeat) {
    // The calls bench/explorer_bench.cpp times natively: a slider move (the pinion's amount 0.5
    // to 1.5 times the first case's), the static solution; and with a 15-torque Harris map up to
    // twice the model's torque, the page's static redraw. Microseconds per call, five rounds.
    const [type, key, start, amount] = request.cases[0].relief[0];
    const torque = JSON.parse(ex.staticSummary()).torque_Nm / JSON.parse(ex.units()).input.torque.per_si;
    const torques = Array.from({length: 15}, (_, k) => 2 * torque * (k + 1) / 15);
    // Wall time per call, and the process's CPU time (user + system) per call: on a shared machine
    // the CPU time is what the work cost, the wall time adds the waits for a core.
    const time = (withHarris) => {
      const rounds = [], cpu = [];
      for (let round = 0; round < 5; ++round) {
        const t0 = process.hrtime.bigint(), c0 = process.cpuUsage();
        for (let i = 0; i < request.repeat; ++i) {
          check(ex.setRelief(0, type, key, start, amount * (0.5 + 0.001 * (i % 1000)), 0, 0));
          check(ex.evaluateStatic());
          if (withHarris) check(ex.harris(torques));
        }
        const c = process.cpuUsage(c0);
        rounds.push(Number(process.hrtime.bigint() - t0) / 1e3 / request.repeat);
        cpu.push((c.user + c.system) / request.repeat);
      }
      return [rounds, cpu];
    };
    [out.static_us, out.static_cpu_us] = time(false);
    [out.redraw_us, out.redraw_cpu_us] = time(true);
  }
  process.stdout.write(JSON.stringify(out) + '\n');
}).catch((e) => { process.stderr.write(String(e && e.stack ? e.stack : e) + '\n'); process.exit(1); });
