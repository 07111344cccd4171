// Every particle the page draws, in GPU memory, appended once at its birth (wake-view's
// render::ParticleBuffer, src/render/particle_buffer.cpp, with compaction on the CPU).
//
// Births go to the end of one vertex buffer, a frame's worth in one bufferSubData; the
// vertex shader skips the dead and the replaced (shaders.js, drawn()). So that the buffer,
// and what each frame draws, stays near the live count, it is compacted when it holds well
// over what is alive, or is full. wake-view compacts on the GPU with a geometry shader that
// drops what is not drawn into transform feedback; WebGL2 has no geometry shader (transform
// feedback writes every vertex) and reading a buffer back stalls the pipeline, so the page
// keeps a CPU copy of the records it uploaded (44 bytes a particle, as much again as the GPU
// holds) and compacts that: runs of kept records move down with copyWithin, a chunk at a
// time rather than a particle at a time, and the kept range goes up in one bufferSubData.

import { recordWords, recordBytes, RecordList } from './feed.js';
import { generationsWidth } from './shaders.js';

/// The vertex attributes of a record, on the bound vertex array and ARRAY_BUFFER.
export function particleAttributes(gl) {
    const f = (loc, n, word) => {
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, n, gl.FLOAT, false, recordBytes, word * 4);
    };
    const u = (loc, word) => {
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribIPointer(loc, 1, gl.UNSIGNED_INT, recordBytes, word * 4);
    };
    f(0, 3, 0); // a_p0
    f(1, 3, 3); // a_v
    f(2, 1, 6); // a_az
    u(3, 7); // a_birth
    u(4, 8); // a_death
    u(5, 9); // a_vessel
    u(6, 10); // a_emitter
}

/**
 * Which of `size` records of `list` are drawn at `tick` with `generations`, moved to the front
 * in order; returns how many. Pure (tests run it without GL).
 */
export function compactRecords(list, size, tick, generations) {
    const u = list.u32;
    const t = tick >>> 0;
    let kept = 0;
    let runStart = -1; // first record of the run of kept records under way
    const flush = (end) => {
        if (runStart < 0) return;
        const n = end - runStart;
        if (runStart !== kept) {
            u.copyWithin(kept * recordWords, runStart * recordWords, end * recordWords);
        }
        kept += n;
        runStart = -1;
    };
    for (let i = 0; i < size; ++i) {
        const w = i * recordWords;
        // int(u_tick - a_birth) and int(a_death - u_tick) as the shader computes them.
        const age = (t - u[w + 7]) | 0;
        const left = (u[w + 8] - t) | 0;
        const tag = u[w + 9];
        const slot = tag >>> 16;
        const keep = age >= 0 && left > 0 && slot < generations.length &&
            generations[slot] === (tag & 0xffff);
        if (keep) {
            if (runStart < 0) runStart = i;
        } else {
            flush(i);
        }
    }
    flush(size);
    return kept;
}

export class ParticleBuffer {
    /// `maxParticles` bounds the memory: 44 bytes each on the GPU and as much on the CPU.
    constructor(gl, maxParticles = 4 << 20, initial = 65536) {
        this.gl = gl;
        this.maxParticles = Math.max(maxParticles, 1);
        this.mirror = new RecordList(Math.min(Math.max(initial, 1024), this.maxParticles));
        this.stats = { uploaded: 0, refused: 0, compactions: 0, grown: 0, lastCompactedTo: 0 };
        this.vbo = gl.createBuffer();
        this.vao = gl.createVertexArray();
        gl.bindVertexArray(this.vao);
        gl.bindBuffer(gl.ARRAY_BUFFER, this.vbo);
        gl.bufferData(gl.ARRAY_BUFFER, this.mirror.capacity * recordBytes, gl.DYNAMIC_DRAW);
        particleAttributes(gl);
        gl.bindVertexArray(null);
        gl.bindBuffer(gl.ARRAY_BUFFER, null);
        this.generations = [0];
        this.generationsTexture = gl.createTexture();
        this.setGenerations(this.generations);
    }

    get size() {
        return this.mirror.size;
    }
    get capacity() {
        return this.mirror.capacity;
    }

    /// Forgets every particle (a new connection).
    clear() {
        this.mirror.clear();
    }

    /// The generations of every vessel slot (BirthsFeed.generations).
    setGenerations(generations) {
        const gl = this.gl;
        this.generations = generations.slice();
        const rows = Math.max(1, Math.ceil(generations.length / generationsWidth));
        const texels = new Uint32Array(rows * generationsWidth);
        texels.set(generations);
        gl.bindTexture(gl.TEXTURE_2D, this.generationsTexture);
        // An integer texture is complete only with NEAREST filtering and no mipmaps.
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32UI, generationsWidth, rows, 0, gl.RED_INTEGER,
            gl.UNSIGNED_INT, texels);
        gl.bindTexture(gl.TEXTURE_2D, null);
    }

    bindGenerations(unit) {
        const gl = this.gl;
        gl.activeTexture(gl.TEXTURE0 + unit);
        gl.bindTexture(gl.TEXTURE_2D, this.generationsTexture);
    }

    /// Compacts now: keeps the particles drawn at `tick`, and uploads them.
    compact(tick) {
        const m = this.mirror;
        m.size = compactRecords(m, m.size, tick, this.generations);
        this.upload(0, m.size);
        ++this.stats.compactions;
        this.stats.lastCompactedTo = m.size;
    }

    upload(from, to) {
        if (to <= from) return;
        const gl = this.gl;
        gl.bindBuffer(gl.ARRAY_BUFFER, this.vbo);
        gl.bufferSubData(gl.ARRAY_BUFFER, from * recordBytes,
            new Uint8Array(this.mirror.bytes, from * recordBytes, (to - from) * recordBytes));
        gl.bindBuffer(gl.ARRAY_BUFFER, null);
    }

    grow(capacity) {
        const gl = this.gl;
        this.mirror.allocate(capacity);
        gl.bindBuffer(gl.ARRAY_BUFFER, this.vbo);
        gl.bufferData(gl.ARRAY_BUFFER, capacity * recordBytes, gl.DYNAMIC_DRAW);
        gl.bindBuffer(gl.ARRAY_BUFFER, null);
        this.upload(0, this.mirror.size);
        ++this.stats.grown;
    }

    /**
     * Appends `births` (a RecordList) for drawing from `tick` on; `liveEstimate` (particles
     * alive now, BirthsFeed.live()) decides when compacting pays.
     */
    append(births, tick, liveEstimate) {
        const m = this.mirror;
        let n = births.size;
        // Compacting costs a pass over what the buffer holds, so it waits until half as much
        // again as is alive is dead (and for a floor, below which the pass costs more than it
        // saves), as wake-view's does.
        const mostlyDead = m.size > liveEstimate + Math.floor(liveEstimate / 2) + 65536;
        if (m.size + n > m.capacity || mostlyDead) this.compact(tick);
        if (m.size + n > m.capacity && m.capacity < this.maxParticles) {
            this.grow(Math.min(this.maxParticles, Math.max(m.capacity * 2, m.size + n)));
        }
        if (m.size + n > m.capacity) {
            this.stats.refused += m.size + n - m.capacity;
            n = m.capacity - m.size;
        }
        if (n <= 0) return;
        const from = m.size;
        m.u32.set(births.u32.subarray(0, n * recordWords), from * recordWords);
        m.size += n;
        this.upload(from, m.size);
        this.stats.uploaded += n;
    }
}
