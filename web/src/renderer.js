// One picture of the fleet with WebGL2: sky, sea, hulls and the wakes' point sprites, as
// wake-view draws it (src/render/renderer.cpp): the same passes, order, blending and constants.

import * as shaders from './shaders.js';
import { forwardOf } from './camera.js';
import { normalMatrix } from './mat4.js';

const sun = (() => {
    const v = [0.4, -0.3, 0.85];
    const n = Math.hypot(...v);
    return v.map((x) => x / n);
})();
const fog = [0.66, 0.75, 0.82];
const fogPerM = 1 / 7000;
const seaHalfM = 30000;

/// Fog towards the horizon; none looking straight down (the top view's eye is high above).
function fogDensity(view) {
    return view.orthoPxPerM > 0 ? 0 : fogPerM;
}

function addQuad(out, a, b, c, d) {
    const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    const v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    const len = Math.hypot(...n);
    for (const p of [a, b, c, a, c, d]) out.push(...p, n[0] / len, n[1] / len, n[2] / len);
}

/// A hull one unit long and one wide (x forward, y to port, z up; the waterline at 0): a
/// straight-sided hull with a pointed bow and a transom, its deck at 1, a deckhouse aft. The
/// mesh of wake-view's hull_mesh(), as position and normal per vertex.
function hullMesh() {
    const outline = [
        [-0.5, -0.44], [-0.46, -0.5], [0.22, -0.5], [0.4, -0.3], [0.5, 0.0],
        [0.4, 0.3], [0.22, 0.5], [-0.46, 0.5], [-0.5, 0.44],
    ];
    const keel = -0.5;
    const deck = 1.0;
    const out = [];
    for (let i = 0; i < outline.length; ++i) {
        const a = outline[i];
        const b = outline[(i + 1) % outline.length];
        addQuad(out, [a[0], a[1], keel], [b[0], b[1], keel], [b[0], b[1], deck], [a[0], a[1], deck]);
    }
    for (let i = 1; i + 1 < outline.length; ++i) {
        for (const p of [outline[0], outline[i], outline[i + 1]]) out.push(p[0], p[1], deck, 0, 0, 1);
    }
    // The deckhouse: a box over the after third.
    const lo = [-0.4, -0.32, deck];
    const hi = [-0.18, 0.32, deck + 2.2];
    addQuad(out, [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [hi[0], hi[1], hi[2]], [hi[0], lo[1], hi[2]]);
    addQuad(out, [lo[0], hi[1], lo[2]], [lo[0], lo[1], lo[2]], [lo[0], lo[1], hi[2]], [lo[0], hi[1], hi[2]]);
    addQuad(out, [lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], lo[1], hi[2]], [lo[0], lo[1], hi[2]]);
    addQuad(out, [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]], [lo[0], hi[1], hi[2]], [hi[0], hi[1], hi[2]]);
    addQuad(out, [lo[0], lo[1], hi[2]], [hi[0], lo[1], hi[2]], [hi[0], hi[1], hi[2]], [lo[0], hi[1], hi[2]]);
    return new Float32Array(out);
}

/// A program from two sources, or throws an Error saying which shader failed and why.
function buildProgram(gl, name, vertex, fragment, varyings = null) {
    const compile = (type, source) => {
        const s = gl.createShader(type);
        gl.shaderSource(s, source);
        gl.compileShader(s);
        if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
            throw new Error(`${name}: ${gl.getShaderInfoLog(s)}`);
        }
        return s;
    };
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl.VERTEX_SHADER, vertex));
    gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fragment));
    if (varyings) gl.transformFeedbackVaryings(p, varyings, gl.INTERLEAVED_ATTRIBS);
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
        throw new Error(`${name}: ${gl.getProgramInfoLog(p)}`);
    }
    const uniforms = new Map();
    const count = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < count; ++i) {
        const info = gl.getActiveUniform(p, i);
        uniforms.set(info.name, gl.getUniformLocation(p, info.name));
    }
    // An unknown or optimized-out uniform reads as null, which GL's setters ignore.
    return { id: p, u: (n) => uniforms.get(n) ?? null };
}

export class Renderer {
    /// Needs a WebGL2 context; throws if a shader does not build.
    constructor(gl) {
        this.gl = gl;
        const s = shaders;
        this.sky = buildProgram(gl, 'sky', s.skyVertex, s.skyFragment);
        this.sea = buildProgram(gl, 'sea', s.seaVertex, s.seaFragment);
        this.hull = buildProgram(gl, 'hull', s.hullVertex, s.hullFragment);
        this.sprites = buildProgram(gl, 'sprites', s.spriteVertex, s.spriteFragment);
        this.probeProgram = buildProgram(gl, 'probe', s.probeVertex, s.emptyFragment,
            ['o_position', 'o_drawn']);

        this.emptyVao = gl.createVertexArray();
        this.seaVao = gl.createVertexArray();
        gl.bindVertexArray(this.seaVao);
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
        gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1]),
            gl.STATIC_DRAW);
        gl.enableVertexAttribArray(0);
        gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);

        const mesh = hullMesh();
        this.hullVertices = mesh.length / 6;
        this.hullVao = gl.createVertexArray();
        gl.bindVertexArray(this.hullVao);
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
        gl.bufferData(gl.ARRAY_BUFFER, mesh, gl.STATIC_DRAW);
        gl.enableVertexAttribArray(0);
        gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 24, 0);
        gl.enableVertexAttribArray(1);
        gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 24, 12);
        gl.bindVertexArray(null);
        gl.bindBuffer(gl.ARRAY_BUFFER, null);
    }

    /**
     * Clears and draws the whole picture at `width` × `height` into the canvas. `options`:
     * {tick (uint32), frac (ticks past it, [0, 1)), stepS, plain}.
     */
    draw(vessels, particles, view, width, height, options) {
        const gl = this.gl;
        gl.viewport(0, 0, width, height);
        gl.clearColor(fog[0], fog[1], fog[2], 1);
        gl.depthMask(true);
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
        gl.disable(gl.BLEND);

        // Sky, behind everything.
        gl.disable(gl.DEPTH_TEST);
        gl.depthMask(false);
        gl.useProgram(this.sky.id);
        gl.uniformMatrix4fv(this.sky.u('u_inverse_view_proj'), false, view.inverseViewProj);
        gl.uniform3fv(this.sky.u('u_fog'), fog);
        gl.bindVertexArray(this.emptyVao);
        gl.drawArrays(gl.TRIANGLES, 0, 3);

        // Sea, then hulls, writing depth.
        gl.enable(gl.DEPTH_TEST);
        gl.depthFunc(gl.LEQUAL);
        gl.depthMask(true);
        const sea = this.sea;
        gl.useProgram(sea.id);
        gl.uniformMatrix4fv(sea.u('u_view_proj'), false, view.viewProj);
        gl.uniform3fv(sea.u('u_center'), [0, 0, 0]);
        gl.uniform1f(sea.u('u_half_m'), seaHalfM);
        gl.uniform3fv(sea.u('u_eye'), view.eye);
        gl.uniform3fv(sea.u('u_sun'), sun);
        gl.uniform3fv(sea.u('u_fog'), fog);
        gl.uniform1f(sea.u('u_fog_per_m'), fogDensity(view));
        // The ripple stays put in the world as the shift moves (modulo its longest period).
        gl.uniform2fv(sea.u('u_ripple_origin'), [view.shift[0] % 4096, view.shift[1] % 4096]);
        gl.bindVertexArray(this.seaVao);
        gl.drawArrays(gl.TRIANGLES, 0, 6);
        this.drawHulls(vessels, view);

        this.drawSprites(particles, view, options);
        gl.bindVertexArray(null);
        gl.useProgram(null);
    }

    drawHulls(vessels, view) {
        const gl = this.gl;
        const h = this.hull;
        gl.useProgram(h.id);
        gl.uniformMatrix4fv(h.u('u_view_proj'), false, view.viewProj);
        gl.uniform3fv(h.u('u_sun'), sun);
        gl.uniform3fv(h.u('u_eye'), view.eye);
        gl.uniform3fv(h.u('u_fog'), fog);
        gl.uniform1f(h.u('u_fog_per_m'), fogDensity(view));
        gl.bindVertexArray(this.hullVao);
        for (const v of vessels) {
            if (!v.hasPosition) continue;
            const fwd = forwardOf(v.hasHeading ? v.headingDeg : 0);
            const port = [-fwd[1], fwd[0]];
            const length = v.lengthM > 0 ? v.lengthM : 20;
            const beam = v.beamM > 0 ? v.beamM : length / 5;
            const freeboard = Math.min(Math.max(0.05 * length, 0.8), 12);
            const model = [
                fwd[0] * length, fwd[1] * length, 0, 0,
                port[0] * beam, port[1] * beam, 0, 0,
                0, 0, freeboard, 0,
                v.eastM - view.shift[0], v.northM - view.shift[1], 0, 1,
            ];
            gl.uniformMatrix4fv(h.u('u_model'), false, model);
            gl.uniformMatrix3fv(h.u('u_normal_matrix'), false, normalMatrix(model));
            const color = v.stale ? [0.5, 0.5, 0.5]
                : v.emitting ? [0.62, 0.16, 0.12] : [0.28, 0.3, 0.36];
            gl.uniform3fv(h.u('u_color'), color);
            gl.drawArrays(gl.TRIANGLES, 0, this.hullVertices);
        }
        gl.bindVertexArray(null);
    }

    setParticleUniforms(p, particles, options) {
        const gl = this.gl;
        gl.uniform1ui(p.u('u_tick'), options.tick >>> 0);
        gl.uniform1f(p.u('u_frac'), options.frac);
        gl.uniform1f(p.u('u_step_s'), options.stepS);
        particles.bindGenerations(0);
        gl.uniform1i(p.u('u_generations'), 0);
    }

    /// The particles alone, over what the canvas holds: blended, depth-tested against the hulls
    /// without writing depth, sizes from the vertex shader.
    drawSprites(particles, view, options) {
        if (particles.size === 0) return;
        const gl = this.gl;
        const p = this.sprites;
        gl.enable(gl.BLEND);
        gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
        gl.enable(gl.DEPTH_TEST);
        gl.depthMask(false);
        gl.useProgram(p.id);
        this.setParticleUniforms(p, particles, options);
        gl.uniformMatrix4fv(p.u('u_view_proj'), false, view.viewProj);
        gl.uniform3fv(p.u('u_eye'), view.eye);
        gl.uniform3fv(p.u('u_shift'), view.shift);
        gl.uniform1f(p.u('u_px_per_m_at_1m'), view.pxPerMAt1m);
        gl.uniform1f(p.u('u_ortho_px_per_m'), view.orthoPxPerM);
        gl.uniform1i(p.u('u_plain'), options.plain ? 1 : 0);
        gl.bindVertexArray(particles.vao);
        gl.drawArrays(gl.POINTS, 0, particles.size);
        gl.depthMask(true);
        gl.disable(gl.BLEND);
        gl.bindVertexArray(null);
        gl.useProgram(null);
    }

    /**
     * Positions of the particles [0, particles.size) at options.tick + frac as the sprite
     * shader evaluates them, with whether each is drawn: [{x, y, z, drawn}] (transform
     * feedback; the tests compare them with positionAt).
     */
    probe(particles, options) {
        const gl = this.gl;
        const n = particles.size;
        if (n === 0) return [];
        const p = this.probeProgram;
        const buffer = gl.createBuffer();
        gl.bindBuffer(gl.TRANSFORM_FEEDBACK_BUFFER, buffer);
        gl.bufferData(gl.TRANSFORM_FEEDBACK_BUFFER, n * 16, gl.STREAM_READ);
        gl.bindBuffer(gl.TRANSFORM_FEEDBACK_BUFFER, null);
        gl.useProgram(p.id);
        this.setParticleUniforms(p, particles, options);
        gl.bindVertexArray(particles.vao);
        const tf = gl.createTransformFeedback();
        gl.bindTransformFeedback(gl.TRANSFORM_FEEDBACK, tf);
        gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, buffer);
        gl.enable(gl.RASTERIZER_DISCARD);
        gl.beginTransformFeedback(gl.POINTS);
        gl.drawArrays(gl.POINTS, 0, n);
        gl.endTransformFeedback();
        gl.disable(gl.RASTERIZER_DISCARD);
        gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, null);
        gl.bindTransformFeedback(gl.TRANSFORM_FEEDBACK, null);
        gl.deleteTransformFeedback(tf);
        const bytes = new ArrayBuffer(n * 16);
        gl.bindBuffer(gl.TRANSFORM_FEEDBACK_BUFFER, buffer);
        gl.getBufferSubData(gl.TRANSFORM_FEEDBACK_BUFFER, 0, new Uint8Array(bytes));
        gl.bindBuffer(gl.TRANSFORM_FEEDBACK_BUFFER, null);
        gl.deleteBuffer(buffer);
        gl.bindVertexArray(null);
        gl.useProgram(null);
        const f = new Float32Array(bytes);
        const u = new Uint32Array(bytes);
        const out = [];
        for (let i = 0; i < n; ++i) {
            out.push({ x: f[i * 4], y: f[i * 4 + 1], z: f[i * 4 + 2], drawn: u[i * 4 + 3] === 1 });
        }
        return out;
    }
}
