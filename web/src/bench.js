// The page's frame time without waked, beside wake-view's (tests/bench/web_page_bench.sh):
// ?bench=N[&frames=F][&warm_ms=W] draws the particle set tests/bench/view_bench.cpp draws (its
// generator, seed and distribution, orbit camera and 1280×720 offscreen target) through the
// page's own buffer and sprite pass, and publishes the median frame in wakeViewer.bench.

import { RecordList, recordWords } from './feed.js';
import { ParticleBuffer } from './particle_buffer.js';
import { cameraView, defaultCamera } from './camera.js';

const width = 1280;
const height = 720;
const tick = 10000;

/// {particles, frames, warmMs} from URLSearchParams `params`, or null without ?bench=N.
export function benchFromParams(params) {
    const count = (name, fallback, lo, hi) => {
        const v = Number(params.get(name) ?? fallback);
        return Number.isInteger(v) && v >= lo && v <= hi ? v : null;
    };
    if (!params.has('bench')) return null;
    const particles = count('bench', '', 1, 16 << 20);
    const frames = count('frames', '9', 1, 1000);
    const warmMs = count('warm_ms', '1000', 0, 60000);
    if (particles === null || frames === null || warmMs === null) return null;
    return { particles, frames, warmMs };
}

/// std::mt19937 seeded with `seed`: a function returning its outputs, uint32, in order.
export function mt19937(seed) {
    const n = 624;
    const mt = new Uint32Array(n);
    mt[0] = seed >>> 0;
    for (let i = 1; i < n; ++i) mt[i] = Math.imul(1812433253, mt[i - 1] ^ (mt[i - 1] >>> 30)) + i;
    let at = n;
    return () => {
        if (at === n) {
            for (let i = 0; i < n; ++i) {
                const y = (mt[i] & 0x80000000) | (mt[(i + 1) % n] & 0x7fffffff);
                mt[i] = mt[(i + 397) % n] ^ (y >>> 1) ^ (y & 1 ? 0x9908b0df : 0);
            }
            at = 0;
        }
        let y = mt[at++];
        y ^= y >>> 11;
        y ^= (y << 7) & 0x9d2c5680;
        y ^= (y << 15) & 0xefc60000;
        y ^= y >>> 18;
        return y >>> 0;
    };
}

/// std::uniform_real_distribution<float>{lo, hi}(rng) as libstdc++ computes it: one 32-bit draw
/// over 2^32 in float (kept below 1), times (hi − lo), plus lo, each step rounded to float.
/// (Double then float rounds +, − and × of floats correctly: 53 ≥ 2·24 + 2 bits.)
function uniformFloat(rng, lo, hi) {
    let c = Math.fround(rng()) / 4294967296;
    if (c >= 1) c = 1 - 2 ** -24;
    return Math.fround(Math.fround(c * Math.fround(hi - lo)) + lo);
}

/// view_bench.cpp's `n` particles as records (feed.js's layout), the same values bit for bit:
/// spread over 1.5 km, drifting at up to 1.5 m/s, ages spread over lives of 1-20 s at `tick`.
export function benchRecords(n) {
    const rng = mt19937(n);
    const list = new RecordList(Math.max(n, 1));
    const { f32, u32 } = list;
    for (let i = 0; i < n; ++i) {
        const life = 60 + (rng() % 1140);
        const age = rng() % life;
        const w = i * recordWords;
        f32[w] = uniformFloat(rng, -750, 750);
        f32[w + 1] = uniformFloat(rng, -750, 750);
        f32[w + 2] = 0.3;
        f32[w + 3] = uniformFloat(rng, -1.5, 1.5);
        f32[w + 4] = uniformFloat(rng, -1.5, 1.5);
        f32[w + 5] = 1;
        f32[w + 6] = -9.81;
        u32[w + 7] = tick - age;
        u32[w + 8] = tick - age + life;
        u32[w + 9] = 0; // vesselTag(0, 0): slot 0, generation 0
        u32[w + 10] = i % 3;
    }
    list.size = n;
    return list;
}

function median(values) {
    const sorted = [...values].sort((a, b) => a - b);
    return sorted[Math.floor(sorted.length / 2)];
}

function rendererName(gl) {
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    return gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
}

/**
 * Times `b.particles` sprites as view_bench.cpp does: two untimed buffers of them first, then
 * a third; for each, untimed frames for at least `b.warmMs`, then `b.frames` timed ones (a
 * third as many, at least 3, from a million on). A frame is a clear and the sprite pass into a
 * 1280×720 framebuffer, timed to the return of a 1-pixel readPixels, which waits for it.
 */
export async function runBench(gl, renderer, b) {
    const target = gl.createFramebuffer();
    const color = gl.createRenderbuffer();
    const depth = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, color);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA8, width, height);
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, width, height);
    gl.bindFramebuffer(gl.FRAMEBUFFER, target);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, color);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);

    const camera = { ...defaultCamera(), mode: 'orbit', distanceM: 1800, pitchDeg: 35, target: [0, 0] };
    const view = cameraView(camera, [], width, height);
    const options = { tick, frac: 0, stepS: 1 / 60, plain: false };
    const records = benchRecords(b.particles);
    const pixel = new Uint8Array(4);
    // Between frames the page's event loop runs (outside the timing), as between a page's frames.
    const yieldToPage = () => new Promise((resolve) => setTimeout(resolve, 0));

    const result = { particles: b.particles, renderer: rendererName(gl), width, height };
    for (let run = 0; run < 3; ++run) {
        const timed = run === 2;
        const particles = new ParticleBuffer(gl, b.particles, b.particles);
        particles.setGenerations([0]);
        particles.append(records, tick, b.particles);
        const frame = () => {
            const t0 = performance.now();
            gl.bindFramebuffer(gl.FRAMEBUFFER, target);
            gl.viewport(0, 0, width, height);
            gl.clearColor(0.1, 0.2, 0.3, 1);
            gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
            renderer.drawSprites(particles, view, options);
            gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
            return performance.now() - t0;
        };
        const warm = [];
        const warmUntil = performance.now() + b.warmMs;
        do {
            warm.push(frame());
            await yieldToPage();
        } while (performance.now() < warmUntil);
        if (!timed) {
            (result.untimedMs ??= []).push(median(warm));
        } else {
            const count = b.particles >= 1000000 ? Math.max(3, Math.floor(b.frames / 3)) : b.frames;
            const ms = [];
            for (let i = 0; i < count; ++i) {
                ms.push(frame());
                await yieldToPage();
            }
            Object.assign(result, { warmFrames: warm.length, warmMs: median(warm), framesMs: ms,
                medianMs: median(ms) });
        }
        gl.deleteBuffer(particles.vbo);
        gl.deleteVertexArray(particles.vao);
        gl.deleteTexture(particles.generationsTexture);
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.deleteFramebuffer(target);
    gl.deleteRenderbuffer(color);
    gl.deleteRenderbuffer(depth);
    return result;
}
