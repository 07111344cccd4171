// What the page writes over the picture, as HTML: each vessel's label (name or MMSI, speed and
// heading), the figures wake-view's HUD shows (src/render/hud.cpp), the vessel list with the
// status of each source (/api/sources), the connection's state and the keys.
//
// Elements are made once and their text set only when it changes, so that a frame costs a few
// comparisons rather than a layout of the whole panel.

import { project } from './camera.js';
import { vesselLabel } from './feed.js';

export const keyHelp = [
    ['1', 'top view (drag: pan, wheel or pinch: zoom)'],
    ['2', 'orbit (drag: turn, wheel or pinch: zoom)'],
    ['3', 'follow a vessel (Tab: the next one; or click it in the list)'],
    ['C', 'follow: chase or bridge wing'],
    ['W', 'plain white spray'],
    ['H', 'hide or show the panels'],
    ['K', 'this list'],
];

const emitterNames = ['ship waves', 'bow spray', 'stern wash'];

function el(tag, className, parent) {
    const e = document.createElement(tag);
    if (className) e.className = className;
    if (parent) parent.appendChild(e);
    return e;
}

function setText(e, text) {
    if (e.textContent !== text) e.textContent = text;
}

function heading(v) {
    return v.hasHeading ? `${Math.round(v.headingDeg).toString().padStart(3, '0')}°` : '-';
}

function vesselState(v) {
    return v.stale ? 'stale' : v.emitting ? 'under way' : 'no wake';
}

/// A source's state word: its own "state", else from "up".
function sourceState(s) {
    if (typeof s.state === 'string' && s.state) return s.state;
    if (s.up === true) return 'up';
    if (s.up === false) return 'down';
    return 'unknown';
}

/// How a source's state looks: good, bad or neither.
function sourceClass(state) {
    if (state === 'live' || state === 'up') return 'good';
    if (state === 'down' || state === 'stale' || state === 'reconnecting' || state === 'failed') {
        return 'bad';
    }
    return 'neutral';
}

export class Hud {
    constructor(root) {
        this.labelsLayer = el('div', 'labels', root);
        this.status = el('div', 'status', root);
        this.panel = el('div', 'panel hud', root);
        this.lines = {};
        for (const name of ['source', 'frame', 'stream']) this.lines[name] = el('div', '', this.panel);
        this.emitters = emitterNames.map(() => el('div', 'figure', this.panel));
        this.lines.gpu = el('div', '', this.panel);
        this.lines.camera = el('div', '', this.panel);
        this.keys = el('div', 'keys', this.panel);
        this.showKeys(false);

        this.list = el('div', 'panel list', root);
        this.vesselTitle = el('div', 'title', this.list);
        this.vesselTable = el('table', 'vessels', this.list);
        this.sourceTitle = el('div', 'title', this.list);
        this.sourceTable = el('table', 'sources', this.list);
        this.labels = new Map(); // key → {root, name, readout}
        this.listKey = '';
        this.sourcesKey = '';
        /// Called with a vessel's key when it is clicked in the list.
        this.onPick = null;
        this.vesselTable.addEventListener('click', (event) => {
            const row = event.target.closest('tr[data-key]');
            if (row && this.onPick) this.onPick(row.dataset.key);
        });
    }

    showKeys(on) {
        this.keysShown = on;
        this.keys.replaceChildren();
        if (!on) {
            el('div', 'dim', this.keys).textContent = 'K: keys';
            return;
        }
        for (const [key, what] of keyHelp) {
            const line = el('div', '', this.keys);
            el('span', 'key', line).textContent = key;
            line.append(what);
        }
    }

    /// Panels (the figures and the list) shown or not; labels stay (H).
    setPanels(on) {
        this.panel.hidden = !on;
        this.list.hidden = !on;
    }

    /// Everything shown or not (?hud=0: pictures to compare, as wake-view --no-hud).
    setAll(on) {
        this.setPanels(on);
        this.labelsLayer.hidden = !on;
        this.status.hidden = !on;
    }

    /**
     * One frame's figures: {source, connected, connection, fps, frameMs, ticksPerS, bytesPerS,
     * latencyMs (null: none yet), frames, dropped, live: [3], gpu: {size, capacity}, camera}.
     */
    update(f) {
        setText(this.lines.source, `${f.source}  ${f.connected ? 'connected' : f.connection}`);
        setText(this.lines.frame, `${f.fps.toFixed(1)} fps  ${f.frameMs.toFixed(1)} ms a frame`);
        const latency = f.latencyMs === null ? '-' : `${f.latencyMs.toFixed(0)} ms`;
        setText(this.lines.stream,
            `stream ${f.ticksPerS.toFixed(1)} ticks/s, ${(f.bytesPerS / 1e6).toFixed(2)} MB/s, ` +
            `latency ${latency}, ${f.frames} frames, ${f.dropped} dropped`);
        for (let e = 0; e < 3; ++e) {
            setText(this.emitters[e], `${emitterNames[e].padEnd(11)} ${String(f.live[e]).padStart(9)}`);
        }
        setText(this.lines.gpu, `on the GPU ${f.gpu.size} of ${f.gpu.capacity}`);
        setText(this.lines.camera, `camera ${f.camera}`);
        setText(this.status, f.connected ? '' : f.connection || 'connecting…');
    }

    /// The vessel list, rebuilt when what it shows changes. `sources`: /api/sources' list.
    updateList(vessels, sources, followKey) {
        const stateOf = new Map(sources.map((s) => [s.uri, sourceState(s)]));
        const rows = vessels.map((v) => [
            v.key, vesselLabel(v), v.hasSpeed ? `${v.speedKn.toFixed(1)} kn` : '-', heading(v),
            vesselState(v),
            // Worst of the vessel's sources, as far as /api/sources says.
            (v.sources ?? []).map((u) => sourceClass(stateOf.get(u) ?? 'unknown')).sort()[0] ?? '',
            v.key === followKey ? 'followed' : '',
        ]);
        const key = JSON.stringify(rows);
        if (key !== this.listKey) {
            this.listKey = key;
            setText(this.vesselTitle, `${vessels.length} vessel${vessels.length === 1 ? '' : 's'}`);
            const body = document.createDocumentFragment();
            for (const [k, label, speed, hdg, state, health, followed] of rows) {
                const tr = el('tr', followed, body);
                tr.dataset.key = k;
                tr.title = `follow ${label}`;
                const name = el('td', 'name', tr);
                el('span', `dot ${health || 'neutral'}`, name);
                name.append(label);
                el('td', 'dim', tr).textContent = k === label ? '' : k;
                el('td', 'number', tr).textContent = speed;
                el('td', 'number', tr).textContent = hdg;
                el('td', 'dim', tr).textContent = state;
            }
            this.vesselTable.replaceChildren(body);
        }
        const srcRows = sources.map((s) => {
            const metrics = s.metrics && typeof s.metrics === 'object' ? s.metrics : {};
            const tip = Object.entries(metrics).map(([m, v]) => `${m} ${v}`).join('\n');
            return [String(s.uri ?? '?'), sourceState(s), tip];
        });
        const srcKey = JSON.stringify(srcRows);
        if (srcKey !== this.sourcesKey) {
            this.sourcesKey = srcKey;
            setText(this.sourceTitle, `${sources.length} source${sources.length === 1 ? '' : 's'}`);
            const body = document.createDocumentFragment();
            for (const [uri, state, tip] of srcRows) {
                const tr = el('tr', '', body);
                tr.title = tip;
                const name = el('td', 'name', tr);
                el('span', `dot ${sourceClass(state)}`, name);
                name.append(uri);
                el('td', 'dim', tr).textContent = state;
            }
            this.sourceTable.replaceChildren(body);
        }
    }

    /// Each vessel's name and readout over its hull, in CSS pixels of a `width` × `height` view.
    updateLabels(vessels, view, width, height) {
        const seen = new Set();
        for (const v of vessels) {
            if (!v.hasPosition) continue;
            const at = project(view, [v.eastM, v.northM, Math.max(v.lengthM * 0.08, 4)], width, height);
            if (!at || at[0] < -100 || at[1] < -40 || at[0] > width + 100 || at[1] > height + 40) {
                continue;
            }
            seen.add(v.key);
            let label = this.labels.get(v.key);
            if (!label) {
                const root = el('div', 'label', this.labelsLayer);
                label = { root, name: el('div', 'name', root), readout: el('div', 'readout', root) };
                this.labels.set(v.key, label);
            }
            setText(label.name, vesselLabel(v));
            const readout = v.hasSpeed && v.hasHeading
                ? `${v.speedKn.toFixed(1)} kn  ${heading(v)}${v.stale ? '  stale' : ''}`
                : v.stale ? 'stale' : '';
            setText(label.readout, readout);
            label.root.classList.toggle('stale', v.stale);
            label.root.style.transform =
                `translate(${(at[0] + 6).toFixed(1)}px, ${(at[1] - 30).toFixed(1)}px)`;
        }
        for (const [key, label] of this.labels) {
            if (seen.has(key)) continue;
            label.root.remove();
            this.labels.delete(key);
        }
    }
}
