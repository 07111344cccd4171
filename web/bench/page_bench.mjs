// Loads the page's benchmark (?bench=N, src/bench.js) in Debian's Chromium and prints its
// median frame, for tests/bench/web_page_bench.sh to set beside wake-bench-view's:
//
//   node bench/page_bench.mjs --particles N [--frames F] [--warm-ms W] [--backend B]
//
// B picks how Chromium draws: `swiftshader` (headless, ANGLE on SwiftShader's Vulkan, what
// tools/smoke.mjs uses), `llvmpipe` (a window on the X server of tests/render/xvfb.sh, ANGLE
// on Mesa's desktop GL through GLX: llvmpipe, as wake-view under xvfb.sh) or `llvmpipe-egl`
// (headless, ANGLE on Mesa's GLES through EGL). Chromium's GPU blocklist gives the page no
// WebGL2 on llvmpipe without --ignore-gpu-blocklist, and a browser may fall back to another GL
// unasked, so the renderer WebGL reports is checked against the backend asked for. Prints one
// tab-separated line: particles, median ms, frames timed, the median of the warm-up frames,
// WebGL's renderer. Exits 1 on any failure. WAKE_CHROMIUM_ARGS adds Chromium switches (space
// separated), e.g. --enable-features=PartitionAllocLargeEmptySlotSpanRing.

import puppeteer from 'puppeteer-core';
import { spawn } from 'node:child_process';
import { readFileSync, readdirSync } from 'node:fs';
import { createInterface } from 'node:readline';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const option = (name, fallback) => {
    const i = args.indexOf(name);
    return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const particles = Number(option('--particles', '54000'));
const frames = Number(option('--frames', '9'));
const warmMs = Number(option('--warm-ms', '1000'));
const backend = option('--backend', 'swiftshader');

const backends = {
    swiftshader: { headless: true, renderer: /SwiftShader/,
        args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] },
    llvmpipe: { headless: false, renderer: /llvmpipe.*OpenGL \d/,
        args: ['--use-gl=angle', '--use-angle=gl', '--ignore-gpu-blocklist'] },
    'llvmpipe-egl': { headless: true, renderer: /llvmpipe.*OpenGL ES/,
        args: ['--use-gl=angle', '--use-angle=gl-egl', '--ignore-gpu-blocklist'] },
};
const chosen = backends[backend];
if (!chosen) {
    console.error(`page_bench.mjs: unknown --backend ${backend} (${Object.keys(backends).join(', ')})`);
    process.exit(2);
}
if (!chosen.headless && !process.env.DISPLAY) {
    console.error(`page_bench.mjs: --backend ${backend} needs an X server: run it under tests/render/xvfb.sh`);
    process.exit(2);
}

// serve.mjs serves dist/ with waked's headers; the benchmark needs no stream.
const server = spawn(process.execPath, [join(web, 'tools', 'serve.mjs'), '--port', '0', '--no-stream'],
    { stdio: ['ignore', 'pipe', 'inherit'] });
const origin = await new Promise((resolve, reject) => {
    const lines = createInterface({ input: server.stdout });
    lines.on('line', (line) => {
        const m = /^serving (http:\/\/\S+)/.exec(line);
        if (m) resolve(m[1]);
    });
    server.on('exit', (code) => reject(new Error(`serve.mjs exited (${code})`)));
});

/// CPU seconds used so far by process `root` and its descendants (Linux's /proc).
function cpuSeconds(root) {
    const procs = new Map();
    for (const name of readdirSync('/proc')) {
        if (!/^\d+$/.test(name)) continue;
        try {
            const stat = readFileSync(`/proc/${name}/stat`, 'utf8');
            const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
            procs.set(Number(name), { parent: Number(f[1]), ticks: Number(f[11]) + Number(f[12]) });
        } catch {
            // Gone since the listing.
        }
    }
    const tree = new Set([root]);
    for (let grew = true; grew;) {
        grew = false;
        for (const [pid, p] of procs) {
            if (!tree.has(pid) && tree.has(p.parent)) {
                tree.add(pid);
                grew = true;
            }
        }
    }
    let ticks = 0;
    for (const pid of tree) ticks += procs.get(pid)?.ticks ?? 0;
    return ticks / 100; // USER_HZ
}

// A browser just started keeps about one core busy for two seconds or so (its own start-up
// work, measured here on Chromium 156), which on a small machine lands on the benchmark's
// frames: wait until it uses under a tenth of a core, for at most 15 s.
async function settle(browser) {
    const pid = browser.process().pid;
    const stepMs = 500;
    let before = cpuSeconds(pid);
    for (let waited = 0; waited < 15000; waited += stepMs) {
        await new Promise((resolve) => setTimeout(resolve, stepMs));
        const now = cpuSeconds(pid);
        if (now - before < 0.1 * stepMs / 1000) return;
        before = now;
    }
}

let status = 1;
const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: chosen.headless,
    args: [...chosen.args, ...(process.env.WAKE_CHROMIUM_ARGS ? process.env.WAKE_CHROMIUM_ARGS.split(' ') : []), '--no-sandbox', '--disable-dev-shm-usage', '--window-size=1280,800'],
});
try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 720 });
    page.on('pageerror', (e) => console.error(`page_bench.mjs: page error: ${e.message}`));
    await page.goto('about:blank');
    await settle(browser);
    await page.goto(`${origin}?bench=${particles}&frames=${frames}&warm_ms=${warmMs}`, { waitUntil: 'load' });
    await page.waitForFunction(() => ['bench-done', 'error'].includes(document.body.dataset.state),
        { timeout: 600000, polling: 500 });
    const { state, bench, errors } = await page.evaluate(() => ({
        state: document.body.dataset.state,
        bench: window.wakeViewer.bench,
        errors: window.wakeViewer.errors,
    }));
    if (state !== 'bench-done') {
        console.error(`page_bench.mjs: the page says ${state}: ${errors.join('; ')}`);
    } else if (!chosen.renderer.test(bench.renderer)) {
        console.error(`page_bench.mjs: asked for ${backend}, Chromium drew with ${bench.renderer}`);
    } else {
        console.log([bench.particles, bench.medianMs.toFixed(2), bench.framesMs.length,
            bench.warmMs.toFixed(2), bench.renderer].join('\t'));
        status = 0;
    }
} finally {
    await browser.close();
    server.kill();
}
process.exit(status);
