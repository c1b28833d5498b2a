// ctest browser_serve: `rockdem serve` driven by Debian's chromium, headless, over the DevTools
// protocol (puppeteer-core, which downloads no browser). It clicks Run on the canvas, waits for
// the peak in the measures, drags the b4 slider, checks the run reset and the new curve, saves a
// screenshot, compares the peak with `rockdem run` of the same settings, sees a second page
// refused as busy and fuzzes the event endpoint. Latencies go to OUT/latency.json.
// Usage: NODE_PATH=build/node/node_modules node serve_test.cjs ROCKDEM PRESET OUT PORT
"use strict";
let puppeteer;
try {
  puppeteer = require("puppeteer-core");
} catch (e) {
  console.error("puppeteer-core is missing: scripts/test.sh installs it into build/node (npm install --prefix build/node puppeteer-core@26.2.0)");
  process.exit(1);
}
const {spawn, execFileSync} = require("child_process");
const fs = require("fs");
const path = require("path");

const [rockdem, preset, out, port] = process.argv.slice(2);
const base = `http://127.0.0.1:${port}`;
const sleep = ms => new Promise(r => setTimeout(r, ms));
function check(ok, what) {
  if (!ok) throw new Error("failed: " + what);
  console.log("ok: " + what);
}
async function state() { return (await fetch(base + "/state")).json(); }
async function until(what, test, seconds) {
  const end = Date.now() + seconds * 1000;
  for (;;) {
    const s = await state();
    if (test(s)) return s;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}: ${JSON.stringify({status: s.status, step: s.step, frame: s.frame, view: s.view, console: s.console})}`);
    await sleep(100);
  }
}
const centre = r => ({x: (r[0] + r[2]) / 2, y: (r[1] + r[3]) / 2});

(async () => {
  fs.rmSync(out, {recursive: true, force: true});
  fs.mkdirSync(out, {recursive: true});
  const server = spawn(rockdem, ["serve", preset, "--port", port, "--out", path.join(out, "serve")], {stdio: ["ignore", "pipe", "inherit"]});
  let browser;
  try {
    await new Promise((resolve, reject) => {
      server.stdout.on("data", d => { if (String(d).includes("rockdem workbench: http://")) resolve(); });
      server.on("exit", code => reject(new Error("rockdem serve exited with " + code)));
    });
    browser = await puppeteer.launch({executablePath: "/usr/bin/chromium", headless: true,
                                      args: ["--no-sandbox", "--disable-gpu", "--window-size=1300,1000"]});
    const page = await browser.newPage();
    await page.setViewport({width: 1300, height: 1000});
    await page.goto(base + "/");
    await until("the first frame", s => s.frame >= 1 && s.widgets.Run, 30);
    await page.waitForFunction(() => document.getElementById("frame").naturalWidth > 0);
    const frameBox = await (await page.$("#frame")).boundingBox();
    const click = async rect => {
      const c = centre(rect);
      await page.mouse.click(frameBox.x + c.x, frameBox.y + c.y);
    };

    // A second page while the first drives it: told it is busy.
    const other = await browser.newPage();
    const busy = await other.goto(base + "/");
    check(busy.status() === 409 && (await other.content()).includes("Another page drives this workbench"), "a second page is told the workbench is busy");
    await other.close();

    let s = await state();
    await click(s.widgets.Run);
    s = await until("the run to stop with a peak", s => s.stopped && s.peak_stress_pa > 0, 120);
    const firstPeak = s.peak_stress_pa, firstStop = [s.step, s.strain, s.stress_pa];
    const during = {simulation_updates: s.simulation_updates, frames: s.frame};
    check(firstPeak > 1e6, `the measures show a peak: ${(firstPeak / 1e6).toFixed(4)} MPa after ${s.step} steps`);

    // Drag the b4 slider to the right (b4 less negative: a steeper drop).
    const b4 = s.widgets["material.tension.b4"];
    check(Boolean(b4), "the b4 slider is on the canvas");
    const before = s.document.material.tension.b4;
    const c = centre(b4);
    await page.mouse.move(frameBox.x + c.x, frameBox.y + c.y);
    await page.mouse.down();
    for (let k = 1; k <= 10; ++k) { await page.mouse.move(frameBox.x + c.x + 4 * k, frameBox.y + c.y); await sleep(30); }
    await page.mouse.up();
    s = await until("the run to reset with the new b4", s => s.overrides.some(o => o.startsWith("material.tension.b4=")), 20);
    const after = s.document.material.tension.b4;
    check(after !== before && s.step === 0 && s.rows <= 1, `the drag set b4 ${before} -> ${after} and reset the run (step ${s.step})`);
    await click(s.widgets.Run);
    s = await until("the second run to stop", s => s.stopped && s.peak_stress_pa > 0, 120);
    const secondPeak = s.peak_stress_pa;
    await sleep(300);
    await page.screenshot({path: path.join(out, "serve.png")});
    check(fs.statSync(path.join(out, "serve.png")).size > 10000, "a screenshot of the page: " + path.join(out, "serve.png"));

    // `rockdem run` of the same settings: the same peak (one solver, the same steps).
    const overrides = s.overrides.flatMap(o => ["--set", o]);
    const folder = execFileSync(rockdem, ["run", preset, ...overrides, "--set", "output.frames=0", "--out", path.join(out, "run"), "--quiet", "--force"])
                     .toString().trim().split("\n").pop();
    const result = JSON.parse(fs.readFileSync(path.join(folder, "result.json")));
    check(Math.abs(result.peak_stress_pa - secondPeak) <= 1e-9 * secondPeak,
          `the peak shown, ${(secondPeak / 1e6).toFixed(6)} MPa, is rockdem run's ${(result.peak_stress_pa / 1e6).toFixed(6)} MPa`);
    const secondStop = [s.step, s.strain, s.stress_pa];
    check(JSON.stringify(firstStop) !== JSON.stringify(secondStop),
          `the curve changed with b4: it stopped at step ${firstStop[0]}, now at ${secondStop[0]} (peak ${(firstPeak / 1e6).toFixed(4)} -> ${(secondPeak / 1e6).toFixed(4)} MPa)`);

    // The mouse on the packing: the wheel zooms, a drag pans; the console runs a session command.
    const packing = centre(s.widgets.packing);
    await page.mouse.move(frameBox.x + packing.x, frameBox.y + packing.y);
    await page.mouse.wheel({deltaY: -100});
    await page.mouse.down();
    await page.mouse.move(frameBox.x + packing.x + 40, frameBox.y + packing.y + 20, {steps: 5});
    await page.mouse.up();
    s = await until("the zoomed, panned packing", s => s.view.zoom > 1.2 && s.view.pan_m[0] !== 0, 10);
    check(s.view.pan_m[0] < 0 && s.view.pan_m[1] > 0, `the wheel zoomed the packing ${s.view.zoom}x and the drag panned it (${s.view.pan_m.map(v => (v * 1e3).toFixed(2))} mm)`);
    await click(s.widgets.console);
    await page.keyboard.type("field damage");
    await page.keyboard.press("Enter");
    s = await until("the console's reply and its frame", s => s.console === "field damage" && s.view.field === "damage", 10);
    check(true, "the console ran `field damage`");
    await click(s.widgets["Save snapshot"]);
    s = await until("the saved snapshot", s => s.outputs.startsWith("saved "), 20);
    check(fs.existsSync(s.outputs.slice("saved ".length)), "Save snapshot wrote " + s.outputs.slice("saved ".length));
    await click(s.widgets["Write outputs"]);
    s = await until("the written outputs", s => s.outputs.startsWith("outputs: "), 120);
    const written = s.outputs.slice("outputs: ".length);
    check(fs.existsSync(written) && fs.existsSync(path.join(path.dirname(written), "curve.csv")), "Write outputs wrote a rockdem run folder: " + written);

    // Latency: from each input to the first displayed frame that has seen it.
    for (let k = 0; k < 20; ++k) {
      await page.mouse.move(frameBox.x + 700 + 10 * (k % 5), frameBox.y + 500);
      await page.mouse.down();
      await page.mouse.up();
      await sleep(150);
    }
    const latencies = (await page.evaluate(() => window.latencies)).slice().sort((a, b) => a - b);
    const median = latencies[Math.floor(latencies.length / 2)];
    const server_side = await state();
    fs.writeFileSync(path.join(out, "latency.json"), JSON.stringify({count: latencies.length, median_ms: median, max_ms: latencies.at(-1),
                                                                     all_ms: latencies, server_median_frame_ms: server_side.median_frame_ms,
                                                                     server_median_input_to_frame_ms: server_side.median_input_to_frame_ms,
                                                                     first_run: during,
                                                                     server_last_frame: server_side.last_frame_ms}) + "\n");
    check(latencies.length >= 15, `input to displayed frame: median ${median.toFixed(1)} ms, max ${latencies.at(-1).toFixed(1)} ms over ${latencies.length} inputs`);

    // Fuzz the event endpoint for a few seconds: random and truncated payloads.
    const token = await page.evaluate(() => token);
    const good = JSON.stringify({events: [{type: "move", x: 10, y: 10}, {type: "down", x: 10, y: 10, button: 0}, {type: "text", text: "a"}]});
    const statuses = {};
    const fuzzEnd = Date.now() + 4000;
    let posts = 0;
    for (let seed = 1; Date.now() < fuzzEnd; ++seed) {
      const r = (seed * 2654435761) % 4294967296;
      const kind = seed % 6;
      let body;
      if (kind === 0) body = good.slice(0, r % good.length);
      else if (kind === 1) body = Buffer.from(Array.from({length: r % 300}, (_, k) => (r >> (k % 24)) & 255)).toString("latin1");
      else if (kind === 2) body = JSON.stringify({events: [{type: "down", x: (r % 5000) - 1000, y: -r, button: r % 7}]});
      else if (kind === 3) body = JSON.stringify({events: Array.from({length: r % 700}, () => ({type: "wheel", delta: (r % 300) - 150}))});
      else if (kind === 4) body = "x".repeat(70000 + (r % 1000));
      else body = JSON.stringify({events: [{type: ["move", "key_down", "text", "bogus"][r % 4], key: "Enter".repeat(r % 9), text: "ü".repeat(r % 20), x: 5, y: 5}]});
      const url = base + "/events" + (seed % 11 === 0 ? "" : "?token=" + token);
      const res = await fetch(url, {method: "POST", headers: {"Content-Type": "application/json"}, body});
      statuses[res.status] = (statuses[res.status] || 0) + 1;
      await res.arrayBuffer();
      ++posts;
    }
    const codes = Object.keys(statuses).map(Number);
    check(codes.every(c => c >= 200 && c < 500), `${posts} fuzzed posts, every reply 2xx or 4xx: ${JSON.stringify(statuses)}`);
    fs.writeFileSync(path.join(out, "fuzz.json"), JSON.stringify({posts, statuses}) + "\n");
    const alive = await state();
    check(alive.frame > s.frame && server.exitCode === null, "the server still serves frames after the fuzz");
  } finally {
    if (browser) await browser.close();
    server.kill("SIGTERM");
  }
})().catch(e => { console.error(e.stack || String(e)); process.exit(1); });
