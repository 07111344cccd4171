// Loads the page in headless Chromium (Debian's /usr/bin/chromium, software GL) and reports
// what a person and a test would see: console messages and page errors, document.body's
// data-state, window.wakeViewer, and a screenshot. With --probe, the GPU's positions at the
// last tick (wakeViewer.probe(), transform feedback) are compared with the page's own
// evaluation of the same recording in node (positionAt through LiveSet).
//
//   node tools/smoke.mjs URL [--screenshot FILE.png] [--wait-state streaming] [--wait-ms N]
//                            [--probe RECORDING] [--size WxH]
//
// Environment: CHROMIUM (the browser, /usr/bin/chromium), CHROMIUM_ARGS (its GL flags).
//
// Exits 1 on a console error or page error, or when the state or the probe is not as asked.

import puppeteer from 'puppeteer-core';
import { readFileSync } from 'node:fs';
import { FrameReader, FrameStatus } from '../src/framing.js';
import { decodeServerMessage } from '../src/proto.js';
import { LiveSet } from '../src/live_set.js';

const args = process.argv.slice(2);
const url = args[0];
const option = (name, fallback) => {
    const i = args.indexOf(name);
    return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const screenshot = option('--screenshot', null);
const waitState = option('--wait-state', null);
const waitMs = Number(option('--wait-ms', '3000'));
const probeRecording = option('--probe', null);
const [width, height] = option('--size', '1280x720').split('x').map(Number);

// Software GL through ANGLE, as on a machine without a GPU; CHROMIUM_ARGS replaces these.
const gpuArgs = process.env.CHROMIUM_ARGS?.split(' ').filter(Boolean) ??
    ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: [...gpuArgs, '--no-sandbox', '--disable-dev-shm-usage'],
});
let failed = false;
const messages = [];
try {
    const page = await browser.newPage();
    await page.setViewport({ width, height });
    page.on('console', (m) => {
        messages.push(`console.${m.type()}: ${m.text()}`);
        if (m.type() === 'error') failed = true;
    });
    page.on('pageerror', (e) => {
        messages.push(`pageerror: ${e.message}`);
        failed = true;
    });
    await page.goto(url, { waitUntil: 'load' });
    if (waitState) {
        try {
            await page.waitForFunction((s) => document.body.dataset.state === s,
                { timeout: 20000 }, waitState);
        } catch {
            messages.push(`state never became ${waitState}`);
            failed = true;
        }
    }
    await new Promise((r) => setTimeout(r, waitMs));
    const state = await page.evaluate(() => ({
        bodyState: document.body.dataset.state,
        href: location.href,
        viewer: JSON.parse(JSON.stringify(window.wakeViewer)),
    }));
    console.log(JSON.stringify(state, null, 1));
    if (probeRecording) {
        const probed = await page.evaluate(() => ({
            tick: window.wakeViewer.lastTick,
            particles: window.wakeViewer.probe(),
        }));
        const live = new LiveSet();
        const bytes = readFileSync(probeRecording);
        const reader = new FrameReader();
        reader.push(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
        for (let n = reader.next(); n.status === FrameStatus.message; n = reader.next()) {
            const m = decodeServerMessage(n.body);
            if (m.kind === 'fleet') live.takeFleet(m.message);
            else live.takeBirths(m.message);
        }
        const key = (p) => `${p.vessel} ${p.emitter}`;
        const ours = live.positionsAt(probed.tick);
        const sum = (list, f) => {
            const out = new Map();
            for (const p of list) {
                const k = key(p);
                const [x, y, z] = f(p);
                const s = out.get(k) ?? [0, 0, 0, 0];
                out.set(k, [s[0] + x, s[1] + y, s[2] + z, s[3] + 1]);
            }
            return out;
        };
        // Order on the GPU differs from the set's after compaction, so compare per vessel and
        // emitter: the counts, and the centroids (any particle off shows in them), and the
        // sorted x's one by one.
        const gpu = sum(probed.particles, (p) => [p.x, p.y, p.z]);
        const cpu = sum(ours, (p) => p.position);
        let worst = 0;
        for (const [k, s] of cpu) {
            const g = gpu.get(k);
            if (!g || g[3] !== s[3]) {
                messages.push(`probe: ${k}: ${g ? g[3] : 0} particles on the GPU, ${s[3]} in the set`);
                failed = true;
                continue;
            }
            for (let a = 0; a < 3; ++a) worst = Math.max(worst, Math.abs(g[a] / g[3] - s[a] / s[3]));
            const gx = probed.particles.filter((p) => key(p) === k).map((p) => p.x).sort((a, b) => a - b);
            const cx = ours.filter((p) => key(p) === k).map((p) => p.position[0]).sort((a, b) => a - b);
            gx.forEach((x, i) => { worst = Math.max(worst, Math.abs(x - cx[i])); });
        }
        console.log(`probe: tick ${probed.tick}, ${probed.particles.length} on the GPU, ` +
            `${ours.length} in the set, worst difference ${worst.toExponential(2)} m`);
        if (probed.particles.length !== ours.length || worst > 1e-3) failed = true;
    }
    if (screenshot) await page.screenshot({ path: screenshot });
} finally {
    await browser.close();
}
for (const m of messages) console.log(m);
process.exit(failed ? 1 : 0);
