// The viewer page in a real browser (Debian's Chromium, software GL through ANGLE) against real
// waked and wake-bridge-sim processes on ephemeral loopback ports: the page streams the fleet
// and draws each wake astern of its ship, reconnects when waked restarts, the web port serves
// nothing outside its assets and refuses another origin, fifty sockets of one page are served
// at once, and a recorded stream looks in the page as it looks in wake-view.
//
//   WAKED_BIN=… WAKE_BRIDGE_SIM_BIN=… WAKE_VIEW_BIN=… [CHROMIUM=/usr/bin/chromium]
//   [WAKE_BROWSER_TEST=NAME] node --test tests/web/browser/page.test.mjs
//
// WAKE_BROWSER_TEST runs one test by its name (ctest registers each so); a name that is no
// test here fails rather than running nothing. Every process a test starts is stopped by its
// PID when the test ends, whatever its outcome.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { createInterface } from 'node:readline';
import { createRequire } from 'node:module';
import {
    appendFileSync, closeSync, existsSync, mkdtempSync, openSync, readFileSync, rmSync, writeFileSync,
} from 'node:fs';
import { createServer, request as httpRequest } from 'node:http';
import { connect } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { decodePng } from './png.mjs';
import { subscribeBytes } from '../../../web/src/proto.js';
import { vesselLabel } from '../../../web/src/feed.js';

const sourceDir = process.env.WAKE_SOURCE_DIR ??
    join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const webDir = join(sourceDir, 'web');
const chromium = process.env.CHROMIUM ?? '/usr/bin/chromium';
// Software GL that Chromium runs headless without a GPU and without console warnings; no
// sandbox, which Chromium refuses to set up as root (the tests run as root in containers).
const chromiumArgs = ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--no-sandbox', '--disable-dev-shm-usage'];

// The test file lies outside web/, so its imports would not find web/node_modules: puppeteer-core
// is required from web/ itself.
function loadPuppeteer() {
    try {
        return createRequire(join(webDir, 'package.json'))('puppeteer-core');
    } catch (e) {
        throw new Error(`puppeteer-core is not in ${webDir}/node_modules (run npm ci in web/): ${e.message}`);
    }
}

function binary(variable) {
    const path = process.env[variable];
    if (!path) throw new Error(`${variable} is not set: it names the binary this test runs`);
    if (!existsSync(path)) throw new Error(`${variable}=${path}: no such file`);
    return path;
}

// --- processes ---------------------------------------------------------------------------

const running = new Set();

/**
 * `argv` started with one of its outputs read as lines (`lines`: 'stdout' or 'stderr'); the
 * other goes to the file `log`, and each line read is appended there too.
 */
function startProcess(argv, { log, lines, cwd }) {
    const p = { argv, log, lines: [], exited: null, child: null };
    appendFileSync(log, `$ ${argv.join(' ')}\n`);
    const fd = openSync(log, 'a');
    const child = spawn(argv[0], argv.slice(1), {
        cwd,
        stdio: ['ignore', lines === 'stdout' ? 'pipe' : fd, lines === 'stderr' ? 'pipe' : fd],
    });
    closeSync(fd); // the child has its own
    p.child = child;
    running.add(p);
    createInterface({ input: lines === 'stdout' ? child.stdout : child.stderr }).on('line', (line) => {
        p.lines.push(line);
        appendFileSync(log, `${line}\n`);
    });
    p.exit = new Promise((resolve) => {
        child.on('error', (e) => {
            p.exited = { error: e.message };
            running.delete(p);
            resolve(p.exited);
        });
        child.on('exit', (code, signal) => {
            p.exited = { code, signal };
            running.delete(p);
            resolve(p.exited);
        });
    });
    return p;
}

function logTail(p) {
    const text = existsSync(p.log) ? readFileSync(p.log, 'utf8') : '';
    return text.split('\n').slice(-15).join('\n');
}

/// The first line of `p` matching `re` within `ms`, or an error saying what came instead.
async function lineMatching(p, re, ms) {
    const deadline = Date.now() + ms;
    for (;;) {
        const line = p.lines.find((l) => re.test(l));
        if (line) return line;
        if (p.exited) {
            throw new Error(`${p.argv[0]} ended (${JSON.stringify(p.exited)}) before a line matching ` +
                `${re}; its log ${p.log}:\n${logTail(p)}`);
        }
        if (Date.now() > deadline) {
            throw new Error(`${p.argv[0]}: no line matching ${re} in ${ms} ms; its log ${p.log}:\n` +
                logTail(p));
        }
        await delay(50);
    }
}

/// SIGTERM to `p`'s PID, SIGKILL if it is still there 10 s later; how it ended.
async function stop(p) {
    if (p.exited) return p.exited;
    p.child.kill('SIGTERM');
    const ended = await within(p.exit, 10000);
    if (ended) return ended;
    p.child.kill('SIGKILL');
    return p.exit;
}

process.on('exit', () => {
    for (const p of running) p.child.kill('SIGKILL');
});

function delay(ms) {
    return new Promise((resolve) => setTimeout(resolve, ms));
}

/// What `promise` resolves to, or null if that takes more than `ms`; no timer is left behind
/// to keep node running.
async function within(promise, ms) {
    let timer;
    const timeout = new Promise((resolve) => { timer = setTimeout(() => resolve(null), ms); });
    try {
        return await Promise.race([promise, timeout]);
    } finally {
        clearTimeout(timer);
    }
}

/// Polls `probe` until it returns something truthy, at most `ms`; fails saying `what`.
async function until(what, ms, probe) {
    const deadline = Date.now() + ms;
    let last;
    for (;;) {
        last = await probe();
        if (last) return last;
        if (Date.now() > deadline) throw new Error(`${what}: not so within ${ms} ms`);
        await delay(100);
    }
}

/// A directory of the test's own under the system's temporary directory.
function scratch(name) {
    return mkdtempSync(join(tmpdir(), `wake-browser-${name}-`));
}

/**
 * waked with a web port (`web`, ephemeral unless given), a UDP source and the stream and
 * metrics ports on ephemeral loopback ports; `top` goes at the top of its file. Resolves once
 * its readiness line said the ports.
 */
async function startWaked(dir, { name = 'waked', top = '', web = 'http://127.0.0.1:0' } = {}) {
    const config = join(dir, `${name}.toml`);
    writeFileSync(config, `log_interval_s = 0.5\n${top}outputs = ["${web}"]\n\n` +
        '[origin]\nlat = 51.95\nlon = 4.05\n');
    const p = startProcess([binary('WAKED_BIN'), '--config', config, '--source', 'udp://127.0.0.1:0',
        '--stream', 'tcp://127.0.0.1:0', '--metrics', 'http://127.0.0.1:0'],
    { log: join(dir, `${name}.log`), lines: 'stdout' });
    const ready = await lineMatching(p, /^waked ready /, 30000);
    const port = (re) => {
        const m = re.exec(ready);
        if (!m) throw new Error(`waked's readiness line has no ${re}: ${ready}`);
        return Number(m[1]);
    };
    p.sourcePort = port(/sources=(?:\S*,)?udp:\/\/127\.0\.0\.1:(\d+)/);
    p.metricsPort = port(/metrics=http:\/\/127\.0\.0\.1:(\d+)/);
    p.webPort = port(/outputs=(?:\S*,)?http:\/\/127\.0\.0\.1:(\d+)/);
    return p;
}

const harbour = join(sourceDir, 'config', 'scenarios', 'harbour.toml');

/// wake-bridge-sim playing `scenario` (the harbour's) in real time to UDP `port`, once it says so.
async function startSim(dir, port, name = 'sim', scenario = harbour) {
    const p = startProcess([binary('WAKE_BRIDGE_SIM_BIN'), '--scenario', scenario,
        '--udp', `127.0.0.1:${port}`],
    { log: join(dir, `${name}.log`), lines: 'stderr' });
    await lineMatching(p, /^wake-bridge-sim sending to /, 10000);
    return p;
}

// --- HTTP from node ----------------------------------------------------------------------

/// One GET on a connection of its own: {status, headers, body}; `headers` as given, so that a
/// test chooses the Origin.
function get(port, path, headers = {}) {
    return new Promise((resolve, reject) => {
        const r = httpRequest({ host: '127.0.0.1', port, path, headers }, (response) => {
            const chunks = [];
            response.on('data', (c) => chunks.push(c));
            response.on('end', () => resolve({ status: response.statusCode, headers: response.headers,
                body: Buffer.concat(chunks).toString('utf8') }));
        });
        r.on('upgrade', (response, socket) => {
            socket.destroy();
            resolve({ status: response.statusCode, headers: response.headers, body: '' });
        });
        r.on('error', reject);
        r.setTimeout(10000, () => r.destroy(new Error(`GET ${path}: no answer in 10 s`)));
        r.end();
    });
}

/// The status of a request line sent as is (node's client would not send `/../` unchanged).
function rawStatus(port, path) {
    return new Promise((resolve, reject) => {
        const socket = connect(port, '127.0.0.1', () => {
            socket.write(`GET ${path} HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\n\r\n`);
        });
        let text = '';
        socket.on('data', (c) => { text += c.toString('latin1'); });
        socket.on('end', () => {
            const m = /^HTTP\/1\.1 (\d{3}) /.exec(text);
            if (m) resolve(Number(m[1]));
            else reject(new Error(`GET ${path}: no status line in ${JSON.stringify(text.slice(0, 80))}`));
        });
        socket.on('error', reject);
        socket.setTimeout(10000, () => socket.destroy(new Error(`GET ${path}: no answer in 10 s`)));
    });
}

async function fleetOf(port) {
    const r = await get(port, '/api/fleet');
    assert.equal(r.status, 200, `/api/fleet: ${r.status} ${r.body}`);
    return JSON.parse(r.body).fleet;
}

/// A sample's value from Prometheus text, or null.
function metric(text, name) {
    const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
    return m ? Number(m[1]) : null;
}

// --- the browser -------------------------------------------------------------------------

let browser = null;

before(async () => {
    if (!existsSync(chromium)) throw new Error(`CHROMIUM=${chromium}: no such file`);
    browser = await loadPuppeteer().launch({ executablePath: chromium, headless: true, args: chromiumArgs });
});

after(async () => {
    await Promise.all([...running].map(stop));
    await browser?.close();
});

/// A new page of `width` × `height` CSS pixels (one device pixel each) whose console errors
/// and page errors are collected in `page.seen`.
async function newPage(width, height) {
    const page = await browser.newPage();
    await page.setViewport({ width, height, deviceScaleFactor: 1 });
    page.seen = [];
    page.on('console', (m) => {
        if (m.type() === 'error') page.seen.push({ text: m.text(), url: m.location()?.url ?? '' });
    });
    page.on('pageerror', (e) => page.seen.push({ text: `page error: ${e.message}`, url: '' }));
    return page;
}

/// Fails with every error of `page` that none of `allowed` (predicates) accepts.
function assertNoErrors(page, allowed = []) {
    const bad = page.seen.filter((m) => !allowed.some((a) => a(m)));
    assert.deepEqual(bad, [], `console errors or page errors: ${JSON.stringify(bad, null, 1)}`);
}

async function viewerState(page) {
    return page.evaluate(() => ({
        state: document.body.dataset.state,
        ...JSON.parse(JSON.stringify(window.wakeViewer ?? {})),
    }));
}

/// Waits until `predicate(wakeViewer, document.body.dataset.state)` holds in `page`.
async function waitViewer(page, what, ms, predicate, arg = null) {
    try {
        await page.waitForFunction(`(${predicate})(window.wakeViewer, document.body.dataset.state, ` +
            `${JSON.stringify(arg)})`, { timeout: ms, polling: 100 });
    } catch {
        const s = await viewerState(page).catch((e) => ({ unreadable: e.message }));
        throw new Error(`${what}: not so within ${ms} ms; the page: ${JSON.stringify(s)}; ` +
            `its errors: ${JSON.stringify(page.seen)}`);
    }
}

// --- pictures ----------------------------------------------------------------------------

// Foam and spray are near white (src/render/ and web/src/shaders.js: emitter colours 0.82..1.0
// in each channel); the sea, the sky's fog and the sun's glint in a top view keep their red
// channel under 60 of 255 and the hulls are red. So a pixel is bright when all of its channels
// are at least this.
const brightMin = 120;

function isBright(p, x, y) {
    const i = (y * p.width + x) * 3;
    return p.rgb[i] >= brightMin && p.rgb[i + 1] >= brightMin && p.rgb[i + 2] >= brightMin;
}

/// Bright pixels in the square of half-side `half` about [x, y], clipped to the picture.
function brightInBox(p, [cx, cy], half) {
    let bright = 0;
    let area = 0;
    const [x0, x1] = [Math.max(0, Math.round(cx - half)), Math.min(p.width - 1, Math.round(cx + half))];
    const [y0, y1] = [Math.max(0, Math.round(cy - half)), Math.min(p.height - 1, Math.round(cy + half))];
    for (let y = y0; y <= y1; ++y) {
        for (let x = x0; x <= x1; ++x) {
            ++area;
            if (isBright(p, x, y)) ++bright;
        }
    }
    return { bright, area };
}

/// Count and bounding box [x0, y0, x1, y1] of the bright pixels in the rectangle `r`.
function brightFigures(p, r) {
    let count = 0;
    const box = [Infinity, Infinity, -Infinity, -Infinity];
    for (let y = r[1]; y < r[3]; ++y) {
        for (let x = r[0]; x < r[2]; ++x) {
            if (!isBright(p, x, y)) continue;
            ++count;
            box[0] = Math.min(box[0], x);
            box[1] = Math.min(box[1], y);
            box[2] = Math.max(box[2], x);
            box[3] = Math.max(box[3], y);
        }
    }
    return { count, box: count > 0 ? box : null };
}

// --- the tests ---------------------------------------------------------------------------

const only = process.env.WAKE_BROWSER_TEST ?? '';
const names = [];
function browserTest(name, fn) {
    names.push(name);
    if (!only || only === name) test(name, { timeout: 120000 }, fn);
}

// The positions of each vessel as /api/fleet gave them, polled while a test waits: where a ship
// has been is where its stern wash lies, also in a turn (the ferry swings 90° from 8 s on),
// where the heading alone would put the point astern off the wake.
class Track {
    constructor(port) {
        this.port = port;
        this.points = new Map(); // key → [[east, north]]
        this.latest = null;
        this.stopped = false;
        this.failure = null;
        this.done = this.run();
    }

    async run() {
        while (!this.stopped) {
            try {
                this.take(await fleetOf(this.port));
            } catch (e) {
                this.failure = e;
                return;
            }
            await delay(150);
        }
    }

    take(fleet) {
        this.latest = fleet;
        for (const v of fleet.vessels ?? []) {
            if (v.eastM === undefined || v.northM === undefined) continue;
            const list = this.points.get(v.key) ?? [];
            list.push([v.eastM, v.northM]);
            this.points.set(v.key, list);
        }
    }

    /// How far `key` went along its track.
    travelled(key) {
        const list = this.points.get(key) ?? [];
        let d = 0;
        for (let i = 1; i < list.length; ++i) {
            d += Math.hypot(list[i][0] - list[i - 1][0], list[i][1] - list[i - 1][1]);
        }
        return d;
    }

    /// The point `distance` metres back along `key`'s track from its latest position, or null.
    astern(key, distance) {
        const list = this.points.get(key) ?? [];
        let left = distance;
        for (let i = list.length - 1; i > 0; --i) {
            const [a, b] = [list[i], list[i - 1]];
            const step = Math.hypot(a[0] - b[0], a[1] - b[1]);
            if (step >= left) {
                const f = left / step;
                return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f];
            }
            left -= step;
        }
        return null;
    }

    async stop() {
        this.stopped = true;
        await this.done;
    }
}

/// Each vessel label's point (the vessel's position as the page projects it, CSS pixels): the
/// label sits 6 px right of it and 30 px above (web/src/hud.js, updateLabels).
async function labelPoints(page) {
    const labels = await page.evaluate(() => [...document.querySelectorAll('#overlay .label')].map((l) => ({
        name: l.querySelector('.name').textContent,
        transform: l.style.transform,
    })));
    const out = new Map();
    for (const { name, transform } of labels) {
        const m = /translate\(([-\d.]+)px, ([-\d.]+)px\)/.exec(transform);
        if (m) out.set(name, [Number(m[1]) - 6, Number(m[2]) + 30]);
    }
    return out;
}

browserTest('StreamsTheFleet', async (t) => {
    const dir = scratch('streams');
    const waked = await startWaked(dir);
    const sim = await startSim(dir, waked.sourcePort);
    const track = new Track(waked.webPort);
    const page = await newPage(1280, 720);
    const halfM = 400;
    try {
        await page.goto(`http://127.0.0.1:${waked.webPort}/?camera=top&half=${halfM}`, { waitUntil: 'load' });
        await waitViewer(page, 'the page streaming', 30000, (v, s) => s === 'streaming');

        // The harbour's three moving vessels, as the same daemon's /api/fleet names them.
        const fleet = await until('three vessels in /api/fleet', 20000, async () => {
            const f = await fleetOf(waked.webPort);
            return (f.vessels ?? []).length >= 3 ? f : null;
        });
        const byKey = new Map(fleet.vessels.map((v) => [v.key, v]));
        const harbourVessels = [['own', undefined], ['244456000', 'MAASSLUIS'], ['244789000', 'SMIT HUNTER']];
        for (const [key, name] of harbourVessels) {
            assert.ok(byKey.has(key), `/api/fleet has no vessel ${key}: ${JSON.stringify(fleet.vessels)}`);
            assert.equal(byKey.get(key).name, name, `vessel ${key}'s name`);
            assert.ok(byKey.get(key).speedKn > 1,
                `vessel ${key} is not under way: ${JSON.stringify(byKey.get(key))}`);
        }
        await waitViewer(page, "the page's vessels those of /api/fleet", 10000,
            (v, s, keys) => JSON.stringify([...v.vessels].sort()) === JSON.stringify(keys),
            [...byKey.keys()].sort());
        const moving = fleet.vessels.filter((v) => v.speedKn > 1);

        // Until each ship has gone a length and a half along its track: the point that far back
        // is then on the recorded track, and the stern (half a length aft) has passed it.
        await until('each moving vessel a length and a half along its track', 45000, () => {
            if (track.failure) throw track.failure;
            return moving.every((v) => track.travelled(v.key) >= 1.5 * v.lengthM + 5);
        });
        const s = await viewerState(page);
        t.diagnostic(`page: ${s.ticks} ticks, last ${s.lastTick}, ` +
            `particles ${JSON.stringify(s.particles)}, ${s.frames} frames, camera ${s.camera}, ` +
            `${s.connections} connection(s)`);
        for (const e of ['ship_wave', 'bow', 'stern']) {
            assert.ok(s.particles[e] > 0, `no ${e} particles alive: ${JSON.stringify(s.particles)}`);
        }
        assert.equal(s.camera, 'top');
        assert.equal(s.dropped, 0, 'births frames dropped');
        assert.deepEqual(s.errors, [], 'wakeViewer.errors');

        // The picture without the panels and labels over it (their text is white too); the
        // labels still follow the vessels, and where they point is the page's projection.
        await page.evaluate(() => { document.getElementById('overlay').style.visibility = 'hidden'; });
        const before = await labelPoints(page);
        const png = join(dir, 'top.png');
        await page.screenshot({ path: png });
        const labelsAfter = await labelPoints(page);
        const latest = track.latest;
        await track.stop();
        t.diagnostic(`screenshot: ${png}`);
        const picture = decodePng(readFileSync(png));
        assert.equal(picture.width, 1280);
        assert.equal(picture.height, 720);
        const pxPerM = picture.height / (2 * halfM); // the top view's scale (web/src/camera.js)

        for (const v of moving) {
            const now = latest.vessels.find((x) => x.key === v.key);
            const label = vesselLabel(now);
            const [a, b] = [before.get(label), labelsAfter.get(label)];
            assert.ok(a && b, `no label for ${label} in the page: ${JSON.stringify([...before.keys()])}`);
            const at = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
            const lengthM = now.lengthM;
            const back = track.astern(v.key, 1.5 * lengthM);
            assert.ok(back, `${label}: no track a length and a half long`);
            // Screen x is east, screen y is south.
            const astern = [at[0] + (back[0] - now.eastM) * pxPerM, at[1] - (back[1] - now.northM) * pxPerM];
            const h = now.headingDeg * Math.PI / 180;
            const forward = 1.5 * lengthM * pxPerM;
            const ahead = [at[0] + Math.sin(h) * forward, at[1] - Math.cos(h) * forward];
            const half = 0.4 * lengthM * pxPerM;
            for (const c of [astern, ahead]) {
                assert.ok(c[0] - half >= 0 && c[1] - half >= 0 && c[0] + half < picture.width &&
                    c[1] + half < picture.height, `${label}: a box at ${c} is not inside the picture`);
            }
            const aft = brightInBox(picture, astern, half);
            const fore = brightInBox(picture, ahead, half);
            t.diagnostic(`${label}: at (${at.map((x) => x.toFixed(0))}), ` +
                `heading ${now.headingDeg.toFixed(0)}°, ${lengthM} m: ` +
                `bright pixels astern ${aft.bright} of ${aft.area} at ` +
                `(${astern.map((x) => x.toFixed(0))}), ahead ${fore.bright} of ${fore.area} at ` +
                `(${ahead.map((x) => x.toFixed(0))})`);
            assert.ok(aft.bright >= 0.05 * aft.area,
                `${label}: only ${aft.bright} of ${aft.area} pixels bright astern (see ${png})`);
            assert.ok(aft.bright >= 5 * fore.bright + 10,
                `${label}: ${aft.bright} bright pixels astern, ${fore.bright} ahead (see ${png})`);
        }
        assertNoErrors(page);
    } finally {
        await track.stop();
        await page.close();
        await stop(sim);
        await stop(waked);
    }
});

browserTest('ReconnectsAfterWakedRestarts', async (t) => {
    const dir = scratch('restart');
    const first = await startWaked(dir, { name: 'waked-1' });
    const port = first.webPort;
    const base = `http://127.0.0.1:${port}`;
    const firstSim = await startSim(dir, first.sourcePort, 'sim-1');
    let second = null;
    let secondSim = null;
    const page = await newPage(640, 360);
    try {
        await page.goto(`${base}/?camera=top&hud=0`, { waitUntil: 'load' });
        await waitViewer(page, 'the page streaming', 30000, (v, s) => s === 'streaming');
        assertNoErrors(page);

        assert.deepEqual(await stop(first), { code: 0, signal: null }, 'waked on SIGTERM');
        await waitViewer(page, 'the page disconnected', 10000, (v) => !v.connected);
        await stop(firstSim);
        // Down until the page has tried once and failed, as a daemon restarting slower than
        // the page's first retry (1 s) is: the page must go on trying.
        const refused = `WebSocket connection to 'ws://127.0.0.1:${port}/stream' failed`;
        await until('a failed try to reconnect in the console', 10000,
            () => page.seen.some((m) => m.text.startsWith(refused)));

        // The second waked on the first's web port: the page's address does not change.
        second = await startWaked(dir, { name: 'waked-2', web: base });
        assert.equal(second.webPort, port);
        secondSim = await startSim(dir, second.sourcePort, 'sim-2');
        await waitViewer(page, 'the page connected again', 20000,
            (v, s) => v.connected && v.connections >= 2 && s === 'streaming');
        const { ticks } = await viewerState(page);
        await waitViewer(page, 'ticks advancing after the restart', 10000,
            (v, s, from) => v.ticks >= from + 30 && v.connected && s === 'streaming', ticks);
        const s = await viewerState(page);
        t.diagnostic(`after the restart: ${s.connections} connections, ${s.ticks} ticks, ` +
            `last ${s.lastTick}, particles ${JSON.stringify(s.particles)}`);
        assert.deepEqual(s.errors, [], 'wakeViewer.errors');

        // While waked was down, Chromium itself says that the socket and the page's requests
        // failed (no page can keep it from the console); nothing else may appear.
        const outage = page.seen.map((m) => m.text);
        assertNoErrors(page, [
            (m) => m.text.startsWith(refused),
            (m) => /^Failed to load resource: net::ERR_(CONNECTION_REFUSED|CONNECTION_RESET|EMPTY_RESPONSE)$/
                .test(m.text) && [`${base}/api/sources`, `${base}/api/fleet`].includes(m.url),
        ]);
        t.diagnostic(`console errors of the outage: ${JSON.stringify(outage)}`);
    } finally {
        await page.close();
        for (const p of [secondSim, second, firstSim, first]) if (p) await stop(p);
    }
    rmSync(dir, { recursive: true, force: true });
});

browserTest('ServesNothingOutsideItsAssets', async (t) => {
    const dir = scratch('assets');
    const waked = await startWaked(dir);
    const page = await newPage(640, 360);
    try {
        const base = `http://127.0.0.1:${waked.webPort}`;
        await page.goto(`${base}/?hud=0`, { waitUntil: 'load' });
        await waitViewer(page, 'the page connected', 30000, (v) => v.connected);
        const answers = await page.evaluate(async () => {
            const out = {};
            for (const path of ['/nope', '/assets/nope.js', '/../etc/passwd', '/api/fleet']) {
                const r = await fetch(path, { cache: 'no-store' });
                const body = await r.text();
                let fleet = null;
                try {
                    fleet = JSON.parse(body).fleet ?? null;
                } catch {
                    // Not JSON: the 404s.
                }
                out[path] = { status: r.status, url: r.url, type: r.headers.get('content-type'), fleet };
            }
            return out;
        });
        t.diagnostic(`from the page: ${JSON.stringify(answers)}`);
        for (const path of ['/nope', '/assets/nope.js', '/../etc/passwd']) {
            assert.equal(answers[path].status, 404, `${path}: ${JSON.stringify(answers[path])}`);
        }
        assert.equal(answers['/api/fleet'].status, 200);
        assert.match(answers['/api/fleet'].type, /^application\/json/);
        assert.equal(typeof answers['/api/fleet'].fleet, 'object');
        assert.ok(answers['/api/fleet'].fleet !== null, '/api/fleet has no "fleet"');

        // The browser takes the dots out of /../ before it asks; these go to waked as written.
        for (const path of ['/../etc/passwd', '/assets/../../etc/passwd', '/assets/%2e%2e/%2e%2e/etc/passwd',
            '/assets/..%2f..%2fetc%2fpasswd', '//etc/passwd']) {
            assert.equal(await rawStatus(waked.webPort, path), 404, `${path} as sent`);
        }

        // Chromium says so of every 404 the page fetched, and of nothing else.
        const fetched = ['/nope', '/assets/nope.js', '/etc/passwd'].map((p) => `${base}${p}`);
        assertNoErrors(page, [(m) => fetched.includes(m.url) &&
            m.text === 'Failed to load resource: the server responded with a status of 404 (Not Found)']);
    } finally {
        await page.close();
        await stop(waked);
    }
    rmSync(dir, { recursive: true, force: true });
});

browserTest('RefusesASecondOrigin', async (t) => {
    const dir = scratch('origin');
    const waked = await startWaked(dir);
    // A page of another origin: another port on loopback, served by this test.
    const other = createServer((request, response) => {
        response.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
        response.end('<!doctype html><title>another site</title><p>another site</p>\n');
    });
    await new Promise((resolve) => other.listen(0, '127.0.0.1', resolve));
    const otherOrigin = `http://127.0.0.1:${other.address().port}`;
    const page = await newPage(320, 200);
    try {
        const target = `127.0.0.1:${waked.webPort}`;
        await page.goto(`${otherOrigin}/`, { waitUntil: 'load' });
        const tried = await page.evaluate(async (target) => {
            const socket = await new Promise((resolve) => {
                const events = [];
                const ws = new WebSocket(`ws://${target}/stream`);
                ws.onopen = () => events.push('open');
                ws.onerror = () => events.push('error');
                ws.onclose = (e) => {
                    events.push(`close ${e.code}`);
                    resolve(events);
                };
                setTimeout(() => resolve([...events, 'neither closed nor refused in 10 s']), 10000);
            });
            const fetched = await fetch(`http://${target}/api/fleet`).then(
                (r) => `answered ${r.status}`, (e) => `failed: ${e.name}: ${e.message}`);
            return { socket, fetched };
        }, target);
        t.diagnostic(`from ${otherOrigin}: ${JSON.stringify(tried)}`);
        assert.ok(!tried.socket.includes('open'), `the socket opened: ${tried.socket}`);
        assert.ok(tried.socket.includes('error') && tried.socket.some((e) => e.startsWith('close ')),
            `the socket was not refused: ${tried.socket}`);
        assert.match(tried.fetched, /^failed: TypeError/);

        // What waked answered them: 403 to that Origin, and the same requests from the page's own
        // origin served, so that the refusal is the Origin's.
        const upgrade = { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Version': '13',
            'Sec-WebSocket-Key': 'dGhlIHNhbXBsZSBub25jZQ==' };
        const figures = {};
        for (const [what, path, headers] of [['api', '/api/fleet', {}], ['socket', '/stream', upgrade]]) {
            const refused = await get(waked.webPort, path, { ...headers, Origin: otherOrigin });
            const served = await get(waked.webPort, path, { ...headers, Origin: `http://${target}` });
            figures[what] = [refused.status, served.status];
            assert.equal(refused.status, 403, `${path} with Origin ${otherOrigin}`);
            assert.equal(served.status, what === 'socket' ? 101 : 200, `${path} with its own Origin`);
        }
        t.diagnostic(`waked's answers [foreign, own Origin]: ${JSON.stringify(figures)}`);

        // Chromium reports the refused handshake and the blocked fetch; nothing else.
        assertNoErrors(page, [
            (m) => m.text.startsWith(`WebSocket connection to 'ws://${target}/stream' failed: `) &&
                m.text.includes('403'),
            (m) => m.text.startsWith(`Access to fetch at 'http://${target}/api/fleet' from origin ` +
                `'${otherOrigin}' has been blocked by CORS policy`),
            (m) => m.text.startsWith('Failed to load resource: net::ERR_FAILED') &&
                m.url === `http://${target}/api/fleet`,
        ]);
    } finally {
        await page.close();
        other.closeAllConnections();
        await new Promise((resolve) => other.close(resolve));
        await stop(waked);
    }
    rmSync(dir, { recursive: true, force: true });
});

browserTest('FiftySocketsAtOnce', async (t) => {
    const dir = scratch('fifty');
    const waked = await startWaked(dir, {
        top: 'stream_max_clients = 128\nstream_max_clients_per_address = 64\nstream_max_unsubscribed = 64\n',
    });
    // The harbour's tug alone: its births are about 0.2 MB/s a socket, 10 MB/s for fifty. The
    // harbour's three wakes are 1.2 MB/s a socket, 58 MB/s for fifty, more than Chromium reads
    // on two cores shared with other work (about 13 MB/s in all was measured, and waked then
    // drops ticks for the sockets that fall behind, as it should).
    const tug = join(dir, 'tug.toml');
    writeFileSync(tug, 'name = "tug"\n\n[origin]\nlat = 51.95\nlon = 4.05\n\n[[vessel]]\nid = "tug"\n' +
        'name = "SMIT HUNTER"\nclass = "tug"\nmmsi = 244789000\nlength_m = 30\nbeam_m = 10\n' +
        'lat = 51.950297\nlon = 4.050481\nheading_deg = 45\nspeed_kn = 8\n');
    const sim = await startSim(dir, waked.sourcePort, 'sim', tug);
    const page = await newPage(320, 200);
    const sockets = 50;
    const windowMs = 3000;
    const metrics = async () => (await get(waked.metricsPort, '/metrics')).body;
    try {
        // A page of the web port's origin that draws nothing (the JSON of /api/sources), so
        // that the browser's time goes to the sockets.
        await page.goto(`http://127.0.0.1:${waked.webPort}/api/sources`, { waitUntil: 'load' });
        await page.evaluate(async ({ url, count, subscribe }) => {
            const bytes = new Uint8Array(subscribe);
            // Per socket: WebSocket messages, bytes, and the wake.v1 ServerMessages in them by
            // kind, read from their size prefixes and first tag byte (FleetState is field 1,
            // BirthsFrame field 3: 0x0a, 0x1a), a message split across two WebSocket messages
            // counted once.
            const all = { sockets: [], counts: [], closed: [] };
            window.fifty = all;
            const scan = (c, data) => {
                ++c.messages;
                c.bytes += data.length;
                for (let i = 0; i < data.length;) {
                    if (c.tag) {
                        if (data[i] === 0x0a) ++c.fleet;
                        else if (data[i] === 0x1a) ++c.births;
                        else ++c.other;
                        c.tag = false;
                    }
                    if (c.skip > 0) {
                        const n = Math.min(c.skip, data.length - i);
                        c.skip -= n;
                        i += n;
                        continue;
                    }
                    const b = data[i++];
                    c.size += (b & 0x7f) * 2 ** c.shift;
                    c.shift += 7;
                    if ((b & 0x80) === 0) {
                        c.skip = c.size;
                        c.tag = c.size > 0;
                        c.size = 0;
                        c.shift = 0;
                    }
                }
            };
            await new Promise((resolve, reject) => {
                let open = 0;
                for (let i = 0; i < count; ++i) {
                    const c = { messages: 0, bytes: 0, fleet: 0, births: 0, other: 0,
                        skip: 0, size: 0, shift: 0, tag: false };
                    all.counts.push(c);
                    const ws = new WebSocket(url);
                    ws.binaryType = 'arraybuffer';
                    ws.onopen = () => {
                        ws.send(bytes);
                        if (++open === count) resolve();
                    };
                    ws.onmessage = (e) => scan(c, new Uint8Array(e.data));
                    ws.onclose = (e) => all.closed.push(`socket ${i}: ${e.code}`);
                    all.sockets.push(ws);
                }
                setTimeout(() => reject(new Error(`${open} of ${count} open after 10 s; ` +
                    `closed: ${all.closed}`)), 10000);
            });
        }, { url: `ws://127.0.0.1:${waked.webPort}/stream`, count: sockets,
            subscribe: [...subscribeBytes(0.05)] });
        await until('every socket with its first message', 10000,
            () => page.evaluate(() => window.fifty.counts.every((c) => c.births > 0)));

        const skippedBefore = metric(await metrics(), 'wake_ticks_skipped_total');
        const counting = page.evaluate((ms) => new Promise((resolve) => {
            const figures = () => window.fifty.counts.map((c) => ({ ...c }));
            const from = figures();
            setTimeout(() => resolve(figures().map((c, i) => ({
                messages: c.messages - from[i].messages,
                bytes: c.bytes - from[i].bytes,
                wake: c.fleet + c.births + c.other - from[i].fleet - from[i].births - from[i].other,
                births: c.births - from[i].births,
                other: c.other - from[i].other,
            }))), ms);
        }), windowMs);
        let clientsMax = 0;
        let done = false;
        counting.then(() => { done = true; }, () => { done = true; });
        while (!done) {
            clientsMax = Math.max(clientsMax, metric(await metrics(), 'wake_web_clients') ?? 0);
            await delay(250);
        }
        const counts = await counting;
        const after = await metrics();
        const skipped = metric(after, 'wake_ticks_skipped_total') - skippedBefore;
        const closed = await page.evaluate(() => window.fifty.closed);
        const range = (f) => {
            const v = counts.map(f);
            return `${Math.min(...v)}..${Math.max(...v)} (total ${v.reduce((a, b) => a + b, 0)})`;
        };
        t.diagnostic(`${sockets} sockets, in ${windowMs} ms each: ` +
            `wake.v1 messages ${range((c) => c.wake)}, births frames ${range((c) => c.births)}, ` +
            `WebSocket messages ${range((c) => c.messages)}, ` +
            `bytes ${range((c) => c.bytes)}; wake_web_clients up to ${clientsMax}; ticks skipped ${skipped}`);
        t.diagnostic('waked: wake_web_frames_dropped_total ' +
            `${metric(after, 'wake_web_frames_dropped_total')}, ` +
            `wake_web_live_sets_total ${metric(after, 'wake_web_live_sets_total')}`);
        assert.deepEqual(closed, [], 'sockets closed');
        counts.forEach((c, i) => {
            assert.equal(c.other, 0, `socket ${i}: messages neither FleetState nor BirthsFrame`);
            assert.ok(c.wake >= 100, `socket ${i}: ${c.wake} messages in ${windowMs} ms`);
        });
        assert.ok(clientsMax >= sockets, `wake_web_clients up to ${clientsMax}`);
        assert.ok(skipped <= 5, `${skipped} ticks skipped while ${sockets} sockets were served`);
        await page.evaluate(() => window.fifty.sockets.forEach((ws) => ws.close()));
        // Chromium asks for /favicon.ico for a document that names no icon (the viewer's page
        // names one), and says that waked has none.
        assertNoErrors(page, [(m) => m.url === `http://127.0.0.1:${waked.webPort}/favicon.ico` &&
            m.text === 'Failed to load resource: the server responded with a status of 404 (Not Found)']);
    } finally {
        await page.close();
        await stop(sim);
        await stop(waked);
    }
    rmSync(dir, { recursive: true, force: true });
});

browserTest('DrawsWhatWakeViewDraws', async (t) => {
    const dir = scratch('same-picture');
    const recording = join(sourceDir, 'tests', 'render', 'golden', 'harbour-births.wake');
    const wakeView = binary('WAKE_VIEW_BIN');
    // web/tools/serve.mjs plays the recording to the page, then holds its last tick.
    const serve = startProcess([process.execPath, join(webDir, 'tools', 'serve.mjs'), '--port', '0',
        '--recording', recording], { log: join(dir, 'serve.log'), lines: 'stdout', cwd: webDir });
    const [width, height] = [640, 480];
    const page = await newPage(width, height);
    try {
        const serving = await lineMatching(serve,
            /^serving http:\/\/127\.0\.0\.1:\d+\/ \(\d+ ticks to tick \d+\)$/, 10000);
        const [, port, , lastTick] = /:(\d+)\/ \((\d+) ticks to tick (\d+)\)/.exec(serving).map(Number);
        // The view of wake-view's golden (tests/render/golden/README.md), and a wider one in
        // which both vessels show whole: the tug's wake in the top half, the ferry's below.
        for (const halfM of [160, 400]) {
            await page.goto(`http://127.0.0.1:${port}/?camera=top&half=${halfM}&hud=0`,
                { waitUntil: 'load' });
            await waitViewer(page, `the recording's last tick ${lastTick} taken`, 30000,
                (v, s, last) => v.lastTick === last && s === 'streaming', lastTick);
            // A picture drawn after the last tick came: the page holds it from then on.
            const { frames } = await viewerState(page);
            await waitViewer(page, 'two more frames drawn', 10000, (v, s, f) => v.frames >= f + 2, frames);
            const pagePng = join(dir, `page-${halfM}.png`);
            await page.screenshot({ path: pagePng });

            const viewPng = join(dir, `wake-view-${halfM}.png`);
            const view = startProcess([join(sourceDir, 'tests', 'render', 'xvfb.sh'), wakeView,
                `file:${recording}`, '--screenshot', viewPng, '--camera', 'top',
                '--top-half-m', String(halfM), '--size', `${width}x${height}`, '--no-hud'],
            { log: join(dir, `wake-view-${halfM}.log`), lines: 'stdout' });
            const ended = await within(view.exit, 60000);
            if (!ended) await stop(view);
            assert.deepEqual(ended, { code: 0, signal: null },
                `wake-view: see ${view.log}:\n${logTail(view)}`);
            assert.ok(view.lines.some((l) => l.includes(`tick ${lastTick}`)),
                `wake-view did not draw tick ${lastTick}: ${view.lines.join(' / ')}`);
            t.diagnostic(`half ${halfM} m: the page ${pagePng}, wake-view ${viewPng}`);

            const ours = decodePng(readFileSync(pagePng));
            const theirs = decodePng(readFileSync(viewPng));
            assert.deepEqual([ours.width, ours.height], [width, height]);
            assert.deepEqual([theirs.width, theirs.height], [width, height]);
            const regions = {
                whole: [0, 0, width, height],
                top: [0, 0, width, height / 2],
                bottom: [0, height / 2, width, height],
                left: [0, 0, width / 2, height],
                right: [width / 2, 0, width, height],
            };
            let drawn = 0;
            for (const [name, r] of Object.entries(regions)) {
                const a = brightFigures(ours, r);
                const b = brightFigures(theirs, r);
                t.diagnostic(`half ${halfM} m, ${name}: bright pixels page ${a.count} ` +
                    `box ${JSON.stringify(a.box)}, wake-view ${b.count} box ${JSON.stringify(b.box)}`);
                // Where wake-view draws next to nothing, the page must too: a few pixels of a
                // sprite's edge across a half's border are no wake.
                if (b.count < 50) {
                    assert.ok(a.count < 50 + 0.15 * b.count,
                        `half ${halfM} m, ${name}: page ${a.count}, wake-view ${b.count}`);
                    continue;
                }
                ++drawn;
                assert.ok(Math.abs(a.count - b.count) <= 0.15 * b.count,
                    `half ${halfM} m, ${name}: ${a.count} bright pixels in the page, ` +
                    `${b.count} in wake-view`);
                assert.ok(a.box, `half ${halfM} m, ${name}: nothing bright in the page`);
                const tolerance = [0.05 * width, 0.05 * height, 0.05 * width, 0.05 * height];
                a.box.forEach((edge, i) => assert.ok(Math.abs(edge - b.box[i]) <= tolerance[i],
                    `half ${halfM} m, ${name}: bright box ${JSON.stringify(a.box)} in the page, ` +
                    `${JSON.stringify(b.box)} in wake-view`));
            }
            assert.ok(drawn >= 3, `half ${halfM} m: wake-view's picture has a wake in only ${drawn} regions`);
        }
        assertNoErrors(page);
    } finally {
        await page.close();
        await stop(serve);
    }
});

if (only && !names.includes(only)) {
    test(`WAKE_BROWSER_TEST=${only}`,
        () => assert.fail(`no test named ${only}; these are: ${names.join(', ')}`));
}
