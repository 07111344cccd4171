// The viewer page: the stream's messages in, the fleet and its wakes drawn with WebGL2, as
// wake-view draws them (src/render/viewer.cpp): births through the GPU feed, one upload a
// tick, every particle evaluated in the vertex shader, the HUD and labels over the picture.
//
// window.wakeViewer holds the page's state for tests and scripts; document.body.dataset.state
// says 'connecting', 'streaming' (a births frame has been drawn) or 'error' (no WebGL2, or a
// shader that did not build); with ?bench=N, 'bench' and then 'bench-done' (bench.js).
// Nothing is written to the console: what goes wrong is in wakeViewer.errors and on screen.

import { BirthsFeed, recordWords, vesselLabel } from './feed.js';
import { Outcome } from './births_sync.js';
import { emitterKeys } from './births.js';
import { ParticleBuffer } from './particle_buffer.js';
import { Renderer } from './renderer.js';
import { cameraDescription, cameraText, cameraView, fleetExtent } from './camera.js';
import { Hud } from './hud.js';
import { StreamConnection, streamUrl } from './connection.js';
import { fleetFromJson } from './proto.js';
import { paramsForView, viewFromParams } from './view_url.js';
import { benchFromParams, runBench } from './bench.js';

const maxErrors = 100;
const pollMs = 2000;

const state = {
    connected: false,
    ticks: 0, // births frames taken (applied or a live set), every connection together
    lastTick: null, // the tick of the last births frame taken
    vessels: [], // keys of the last FleetState, in its order
    particles: { ship_wave: 0, bow: 0, stern: 0 }, // alive at lastTick, per emitter
    frames: 0, // pictures drawn
    errors: [], // what went wrong, oldest first (at most 100)
    dropped: 0, // births frames refused: out of step, or a vessel that did not decode
    connections: 0,
    camera: '',
    gpu: { size: 0, capacity: 0 },
    sources: [], // /api/sources' list as last read
};
window.wakeViewer = state;

function error(text) {
    state.errors.push(text);
    if (state.errors.length > maxErrors) state.errors.shift();
}

const params = new URLSearchParams(location.search);
const view = viewFromParams(params);
const camera = view.camera;
const input = { plain: false, panels: true, keys: false };

const canvas = document.getElementById('view');
const hud = new Hud(document.getElementById('overlay'));
hud.setAll(view.hud);
document.body.dataset.state = 'connecting';

const feed = new BirthsFeed();
let gl = null;
let renderer = null;
let particles = null;

function setUpGl() {
    // No alpha: the picture is opaque, and blended sprites must not let the page show through.
    // No multisampling, as wake-view's window and pictures have none.
    gl = canvas.getContext('webgl2', { alpha: false, antialias: false, depth: true });
    if (!gl) {
        fail('this browser gives the page no WebGL2');
        return false;
    }
    try {
        renderer = new Renderer(gl);
        particles = new ParticleBuffer(gl);
    } catch (e) {
        fail(`a shader did not build: ${e.message}`);
        return false;
    }
    return true;
}

function fail(text) {
    error(text);
    renderer = null;
    document.body.dataset.state = 'error';
    hud.status.hidden = false;
    hud.status.textContent = text;
}

// Stream figures, as wake-view's HUD: a second's worth at a time.
const rate = { since: performance.now(), bytesThen: 0, ticks: 0, bytesPerS: 0, ticksPerS: 0 };
let newestArrival = 0; // performance.now() of the newest births frame taken
let framesTaken = 0;

// Latency: FleetState.time_s is the server's clock (simulation seconds since it started), not
// the wall clock, so the page estimates it: the smallest (arrival − time_s) of the last ten
// seconds stands for a frame that came without delay, and a frame's latency is how much later
// than that it arrived, plus how long ago it arrived. A constant network delay does not show;
// queueing, a slow page and a stalled stream do.
const offsets = { buckets: [], bucketMs: 1000, keep: 10 };
let newestFleet = null; // {timeS, arrival}

function noteFleetTime(timeS, arrival) {
    const offset = arrival - timeS * 1000;
    const bucket = Math.floor(arrival / offsets.bucketMs);
    const last = offsets.buckets[offsets.buckets.length - 1];
    if (last && last.bucket === bucket) {
        last.min = Math.min(last.min, offset);
    } else {
        offsets.buckets.push({ bucket, min: offset });
        while (offsets.buckets.length > offsets.keep) offsets.buckets.shift();
    }
    newestFleet = { timeS, arrival };
}

function latencyMs(now) {
    if (!newestFleet || offsets.buckets.length === 0) return null;
    const best = Math.min(...offsets.buckets.map((b) => b.min));
    return Math.max(0, now - (newestFleet.timeS * 1000 + best));
}

// What this connection has put on the GPU since the last upload goes up in one call.
function upload() {
    if (!renderer) {
        feed.pending.clear();
        return;
    }
    if (feed.generationsChanged) {
        particles.setGenerations(feed.generations);
        feed.generationsChanged = false;
    }
    const live = feed.live();
    particles.append(feed.pending, feed.tick, live[0] + live[1] + live[2]);
    feed.pending.clear();
}

const connection = new StreamConnection(streamUrl(location), {
    onConnect() {
        // A new connection: what the old one drew goes; its first births frame is a live set.
        feed.reset();
        particles?.clear();
        state.connections = connection.connections;
        offsets.buckets = [];
        newestFleet = null;
    },
    onMessage(kind, message) {
        const now = performance.now();
        if (kind === 'fleet') {
            feed.takeFleet(message);
            noteFleetTime(message.timeS ?? 0, now);
        } else if (kind === 'births') {
            const outcome = feed.takeBirths(message);
            if (outcome === Outcome.outOfStep || outcome === Outcome.badMessage) {
                ++state.dropped;
                if (outcome === Outcome.badMessage) {
                    const e = feed.sync.lastError;
                    error(`births at tick ${feed.sync.tick}: vessel ${e.key}: ${e.error}`);
                }
            } else {
                ++framesTaken;
                ++state.ticks;
                ++rate.ticks;
                state.lastTick = feed.sync.tick;
                newestArrival = now;
            }
            upload();
        } else if (kind === 'particles') {
            // A server predating births mode sends full frames; this page draws births only.
            if (!state.errors.includes(noBirths)) error(noBirths);
        }
    },
    onError: error,
    onState() {
        state.connected = connection.connected;
        if (!connection.connected && document.body.dataset.state === 'streaming') {
            document.body.dataset.state = 'connecting';
        }
    },
});
const noBirths = 'the server sends particle frames, not births: it predates births mode';

// --- input -------------------------------------------------------------------------------

let urlTimer = null;
// The address follows the view, not every step of a drag: browsers throttle replaceState.
function viewChanged() {
    if (urlTimer !== null) clearTimeout(urlTimer);
    urlTimer = setTimeout(() => {
        urlTimer = null;
        const p = paramsForView(new URLSearchParams(location.search), camera);
        // ':' and ',' need no escaping in a query: follow:KEY and at=E,N stay readable.
        const query = p.toString().replace(/%3A/gi, ':').replace(/%2C/gi, ',');
        history.replaceState(history.state, '', `${location.pathname}?${query}${location.hash}`);
    }, 250);
}

function nextFollowed() {
    const vessels = feed.vessels;
    let at = 0;
    vessels.forEach((v, i) => {
        if (v.key === camera.followKey) at = i + 1;
    });
    for (let k = 0; k < vessels.length; ++k) {
        const v = vessels[(at + k) % vessels.length];
        if (v.hasPosition) {
            camera.followKey = v.key;
            return;
        }
    }
}

function follow(key) {
    camera.mode = 'follow';
    camera.followKey = key;
    viewChanged();
}
hud.onPick = follow;

document.addEventListener('keydown', (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    switch (event.key) {
        case '1': camera.mode = 'top'; break;
        case '2': camera.mode = 'orbit'; break;
        case '3': camera.mode = 'follow'; break;
        case 'Tab':
            camera.mode = 'follow';
            nextFollowed();
            break;
        case 'c': case 'C':
            camera.followView = camera.followView === 'chase' ? 'wing' : 'chase';
            break;
        case 'w': case 'W': input.plain = !input.plain; return;
        case 'h': case 'H':
            input.panels = !input.panels;
            if (view.hud) hud.setPanels(input.panels);
            return;
        case 'k': case 'K':
            input.keys = !input.keys;
            hud.showKeys(input.keys);
            return;
        default: return;
    }
    event.preventDefault();
    viewChanged();
});

let lastView = null; // the last frame's camera view, for panning by pixels
let cssSize = [1, 1];

function zoom(f) {
    camera.distanceM = Math.min(Math.max(camera.distanceM * f, 20), 20000);
    if (camera.topHalfHeightM <= 0) camera.topHalfHeightM = fleetExtent(feed.vessels).half;
    camera.topHalfHeightM = Math.min(Math.max(camera.topHalfHeightM * f, 10), 20000);
    viewChanged();
}

// A drag of (dx, dy) CSS pixels: the top view pans, the others turn (wake-view's drag).
function drag(dx, dy) {
    if (camera.mode === 'top' && lastView && lastView.orthoPxPerM > 0) {
        const m = (window.devicePixelRatio || 1) / lastView.orthoPxPerM;
        const at = camera.target ?? [lastView.look[0], lastView.look[1]];
        camera.target = [at[0] - dx * m, at[1] + dy * m];
    } else {
        camera.yawDeg += dx * 0.3;
        camera.pitchDeg = Math.min(Math.max(camera.pitchDeg + dy * 0.2, 3), 89);
    }
    viewChanged();
}

canvas.addEventListener('wheel', (event) => {
    event.preventDefault();
    // One notch of a wheel is about 100 pixels (or 3 lines): 0.85 per notch, as wake-view.
    const notches = event.deltaY / (event.deltaMode === 1 ? 3 : event.deltaMode === 2 ? 1 : 100);
    zoom(Math.pow(0.85, -notches));
}, { passive: false });

// One pointer drags, two pinch; mouse, pen and touch alike.
const pointers = new Map();
function spread() {
    const [a, b] = [...pointers.values()];
    return Math.hypot(a.x - b.x, a.y - b.y);
}
canvas.addEventListener('pointerdown', (event) => {
    if (event.pointerType === 'mouse' && event.button !== 0) return;
    canvas.setPointerCapture(event.pointerId);
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
});
canvas.addEventListener('pointermove', (event) => {
    const p = pointers.get(event.pointerId);
    if (!p) return;
    if (pointers.size === 1) {
        drag(event.clientX - p.x, event.clientY - p.y);
    } else if (pointers.size === 2) {
        const before = spread();
        p.x = event.clientX;
        p.y = event.clientY;
        const after = spread();
        if (before > 0 && after > 0) zoom(before / after);
        return;
    }
    p.x = event.clientX;
    p.y = event.clientY;
});
for (const type of ['pointerup', 'pointercancel']) {
    canvas.addEventListener(type, (event) => pointers.delete(event.pointerId));
}

// --- the sources' status -----------------------------------------------------------------

async function getJson(path) {
    try {
        const response = await fetch(path, { cache: 'no-store' });
        if (!response.ok) return null;
        return await response.json();
    } catch {
        return null;
    }
}

async function poll() {
    const sources = await getJson('/api/sources');
    state.sources = Array.isArray(sources?.sources)
        ? sources.sources.filter((s) => s && typeof s === 'object') : [];
    // Without the stream the list and hulls still show the fleet, from the JSON API.
    if (!connection.connected) {
        const before = connection.connections;
        const json = await getJson('/api/fleet');
        const fleet = fleetFromJson(json?.fleet);
        if (fleet && !connection.connected && connection.connections === before) feed.takeFleet(fleet);
    }
    setTimeout(poll, pollMs);
}

// --- drawing -----------------------------------------------------------------------------

let lastFrame = performance.now();
let frameMs = 0;
let listAt = 0;

function resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) {
        canvas.width = w;
        canvas.height = h;
    }
    cssSize = [canvas.clientWidth, canvas.clientHeight];
}

function frame(now) {
    requestAnimationFrame(frame);
    if (!renderer) return;
    try {
        draw(now);
    } catch (e) {
        fail(`drawing failed: ${e.message}`);
    }
}

function draw(now) {
    resize();
    const stepS = feed.stepS;
    let frac = 0;
    if (framesTaken > 0 && connection.connected) {
        // Between ticks, particles move on with the clock (up to one tick ahead).
        frac = Math.min(Math.max((now - newestArrival) / (stepS * 1000), 0), 0.999);
    }
    const v = cameraView(camera, feed.vessels, canvas.width, canvas.height);
    lastView = v;
    renderer.draw(feed.vessels, particles, v, canvas.width, canvas.height,
        { tick: feed.tick, frac, stepS, plain: input.plain });
    ++state.frames;
    if (connection.connected && feed.inStep && framesTaken > 0 &&
        document.body.dataset.state !== 'streaming') {
        document.body.dataset.state = 'streaming';
    }

    const dt = now - lastFrame;
    lastFrame = now;
    if (dt > 0) frameMs = frameMs === 0 ? dt : 0.9 * frameMs + 0.1 * dt;
    if (now - rate.since >= 1000) {
        const s = (now - rate.since) / 1000;
        // Every byte of the WebSocket messages, size prefixes included.
        rate.bytesPerS = (connection.bytes - rate.bytesThen) / s;
        rate.ticksPerS = rate.ticks / s;
        rate.bytesThen = connection.bytes;
        rate.ticks = 0;
        rate.since = now;
    }

    const live = feed.live();
    state.connected = connection.connected;
    state.vessels = feed.vessels.map((x) => x.key);
    for (let e = 0; e < 3; ++e) state.particles[emitterKeys[e]] = live[e];
    state.camera = cameraText(camera);
    state.gpu = { size: particles.size, capacity: particles.capacity };

    if (!view.hud) return;
    hud.update({
        source: connection.url,
        connected: connection.connected,
        connection: connection.state,
        fps: frameMs > 0 ? 1000 / frameMs : 0,
        frameMs,
        ticksPerS: rate.ticksPerS,
        bytesPerS: rate.bytesPerS,
        latencyMs: connection.connected ? latencyMs(performance.now()) : null,
        frames: framesTaken,
        dropped: state.dropped,
        live,
        gpu: state.gpu,
        camera: cameraDescription(camera, v, vesselLabel),
    });
    hud.updateLabels(feed.vessels, v, cssSize[0], cssSize[1]);
    if (now - listAt > 250) {
        listAt = now;
        hud.updateList(feed.vessels, state.sources,
            camera.mode === 'follow' ? (v.followed?.key ?? '') : '');
    }
}

/**
 * Every particle on the GPU drawn at the current tick, where the sprite shader puts it (frac 0),
 * read back by transform feedback: [{vessel, emitter, x, y, z}]. For tests, against the C++
 * reference or positionAt; it stalls the GPU, so nothing calls it in normal operation.
 */
state.probe = () => {
    if (!renderer) return [];
    const probed = renderer.probe(particles, { tick: feed.tick, frac: 0, stepS: feed.stepS });
    const keyOf = new Map([...feed.slots].map(([key, slot]) => [slot, key]));
    const u = particles.mirror.u32;
    const out = [];
    probed.forEach((p, i) => {
        if (!p.drawn) return;
        const w = i * recordWords;
        out.push({ vessel: keyOf.get(u[w + 9] >>> 16) ?? '', emitter: u[w + 10], x: p.x, y: p.y, z: p.z });
    });
    return out;
};

canvas.addEventListener('webglcontextlost', (event) => {
    // Keep the right to restore it; until then nothing is drawn.
    event.preventDefault();
    renderer = null;
    error('the WebGL context was lost');
});
canvas.addEventListener('webglcontextrestored', () => {
    if (!setUpGl()) return;
    // What was on the GPU is gone: a new connection starts from a live set.
    connection.socket?.close();
});

const bench = benchFromParams(params);
if (bench) {
    // ?bench=N: the sprite pass timed on synthetic particles (bench.js), with no stream.
    if (setUpGl()) {
        document.body.dataset.state = 'bench';
        runBench(gl, renderer, bench).then((result) => {
            state.bench = result;
            document.body.dataset.state = 'bench-done';
        }, (e) => fail(`the benchmark failed: ${e.message}`));
    }
} else {
    if (setUpGl()) requestAnimationFrame(frame);
    connection.start();
    poll();
}
