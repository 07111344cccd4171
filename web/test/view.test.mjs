// The page's pure parts besides decoding: the view in the address, the cameras' matrices, the
// GPU feed's slots and generations, and the CPU compaction of the particle records.

import { test } from 'node:test';
import assert from 'node:assert/strict';

import { cameraView, defaultCamera, parseCamera, project } from '../src/camera.js';
import { invert, multiply } from '../src/mat4.js';
import { paramsForView, viewFromParams } from '../src/view_url.js';
import { BirthsFeed, RecordList, recordWords, vesselTag } from '../src/feed.js';
import { compactRecords } from '../src/particle_buffer.js';
import { ParticleBatch } from '../src/births.js';

test('the address: wake-view\'s options in, the same view out', () => {
    const cases = [
        ['camera=top&half=160', { mode: 'top', topHalfHeightM: 160 }, 'camera=top&half=160'],
        ['camera=follow:244789000', { mode: 'follow', followKey: '244789000' }, 'camera=follow%3A244789000'],
        ['camera=follow&view=wing', { mode: 'follow', followKey: '', followView: 'wing' }, 'camera=follow&view=wing'],
        ['camera=orbit&yaw=-20&pitch=45&dist=900', { mode: 'orbit', yawDeg: -20, pitchDeg: 45, distanceM: 900 },
            'camera=orbit&yaw=340&pitch=45&dist=900'],
        ['camera=nonsense&half=-3&pitch=95', { mode: 'top', topHalfHeightM: 0, pitchDeg: 30 }, 'camera=top'],
        ['', { mode: 'top' }, 'camera=top'],
    ];
    for (const [query, expected, back] of cases) {
        const { camera, hud } = viewFromParams(new URLSearchParams(query));
        assert.equal(hud, true, query);
        for (const [k, v] of Object.entries(expected)) assert.equal(camera[k], v, `${query}: ${k}`);
        assert.equal(paramsForView(new URLSearchParams(), camera).toString(), back, query);
    }
    assert.equal(viewFromParams(new URLSearchParams('hud=0')).hud, false);
    const kept = paramsForView(new URLSearchParams('hud=0&camera=orbit'), parseCamera('top'));
    assert.equal(kept.toString(), 'hud=0&camera=top', 'other parameters stay');
});

const fleet = [
    { key: 'a', hasPosition: true, eastM: 100, northM: -50, hasHeading: true, headingDeg: 90, lengthM: 60, beamM: 14 },
    { key: 'b', hasPosition: true, eastM: 300, northM: 150, hasHeading: false, headingDeg: 0, lengthM: 0, beamM: 0 },
    { key: 'c', hasPosition: false },
];

test('the top view: north up, the fleet\'s centre in the middle, the scale of --top-half-m', () => {
    const s = defaultCamera();
    s.topHalfHeightM = 160;
    const v = cameraView(s, fleet, 640, 480);
    assert.deepEqual(v.shift, [200, 50, 0]);
    assert.equal(v.orthoPxPerM, 480 / 320);
    const centre = project(v, [200, 50, 0], 640, 480);
    assert.ok(Math.abs(centre[0] - 320) < 1e-6 && Math.abs(centre[1] - 240) < 1e-6);
    const north = project(v, [200, 50 + 160, 0], 640, 480);
    assert.ok(Math.abs(north[1]) < 1e-3, '160 m north is the top edge');
    const east = project(v, [210, 50, 0], 640, 480);
    assert.ok(Math.abs(east[0] - 335) < 1e-3, 'east to the right');
    // Fitting the fleet: half the larger extent and 300 m.
    assert.equal(cameraView(defaultCamera(), fleet, 640, 480).orthoPxPerM, 480 / (2 * (100 + 300)));
});

test('the follow camera: from astern, looking past the bow; the orbit about the centre', () => {
    const chase = cameraView(parseCamera('follow:a'), fleet, 800, 600);
    assert.equal(chase.followed.key, 'a');
    // Heading 090: astern is west of the ship, the eye 1.5 × 60 + 40 m back, 0.4 × 60 + 15 up.
    assert.deepEqual(chase.look, [100 + 30, -50, 0]);
    const eyeWorld = [chase.eye[0] + chase.shift[0], chase.eye[1] + chase.shift[1], chase.eye[2]];
    assert.ok(Math.abs(eyeWorld[0] - (100 - 130)) < 1e-9 && Math.abs(eyeWorld[1] + 50) < 1e-9);
    assert.ok(Math.abs(eyeWorld[2] - 39) < 1e-9);
    assert.ok(project(chase, [100, -50, 0], 800, 600), 'the ship is in front of the camera');
    const missing = cameraView(parseCamera('follow:zzz'), fleet, 800, 600);
    assert.equal(missing.followed, null, 'an unknown key follows nobody');
    const orbit = cameraView(parseCamera('orbit'), fleet, 800, 600);
    const d = Math.hypot(...orbit.eye);
    assert.ok(Math.abs(d - 600) < 1e-9, 'the eye 600 m from the target');
});

test('the inverse of a view-projection matrix', () => {
    const v = cameraView(parseCamera('orbit'), fleet, 800, 600);
    const p = multiply(v.viewProj, invert(v.viewProj));
    p.forEach((x, i) => assert.ok(Math.abs(x - (i % 5 === 0 ? 1 : 0)) < 1e-9, `element ${i}`));
});

function batch(particles) {
    const b = new ParticleBatch(particles.length);
    particles.forEach((p, i) => {
        b.x0[i] = i;
        b.birth[i] = p.birth;
        b.death[i] = p.death;
        b.emitter[i] = p.emitter ?? 0;
    });
    return b;
}

test('the GPU feed: a vessel\'s own live set and its leaving the fleet retire its records', () => {
    const feed = new BirthsFeed();
    feed.takeFleet({ tick: 10, vessels: [{ key: 'a' }, { key: 'b' }] });
    const take = (key, liveSet, particles, inSnapshot = false) => feed.takeVessel({
        key, liveSet, inSnapshot, batch: batch(particles), runs: [],
    });
    take('a', true, [{ birth: 5, death: 20 }, { birth: 8, death: 11, emitter: 2 }], true);
    take('b', true, [{ birth: 9, death: 30, emitter: 1 }], true);
    assert.deepEqual(feed.live(), [1, 1, 1]);
    assert.equal(feed.pending.size, 3);
    const records = feed.pending;
    const slotA = feed.slots.get('a');
    const slotB = feed.slots.get('b');
    assert.equal(records.u32[9], vesselTag(slotA, 0));
    assert.equal(records.u32[recordWords * 2 + 9], vesselTag(slotB, 0));
    // Tick 11: the stern particle of a has died.
    feed.advanceTo(11);
    assert.deepEqual(feed.live(), [1, 1, 0]);
    // a's particles replaced by a live set of its own: its generation moves on.
    take('a', true, [{ birth: 11, death: 40 }]);
    assert.equal(feed.generations[slotA], 1);
    // b leaves the fleet: its slot is free, its generation moves on too.
    feed.takeFleet({ tick: 11, vessels: [{ key: 'a' }] });
    assert.equal(feed.generations[slotB], 1);
    assert.equal(feed.slots.has('b'), false);
    const kept = compactRecords(records, records.size, 11, feed.generations);
    assert.equal(kept, 1, 'only a\'s new particle is drawn');
    assert.equal(records.f32[0], 0);
    assert.equal(records.u32[7], 11);
});

test('compaction keeps the drawn records in order, by runs, with 32-bit tick arithmetic', () => {
    const list = new RecordList(8);
    const put = (birth, death, tag, x) => {
        const w = list.size * recordWords;
        list.f32[w] = x;
        list.u32[w + 7] = birth >>> 0;
        list.u32[w + 8] = death >>> 0;
        list.u32[w + 9] = tag;
        ++list.size;
    };
    const near = 2 ** 32 - 5; // ticks wrap past 2^32 between birth and death
    put(near, near + 20, vesselTag(0, 3), 1); // alive across the wrap
    put(near, near + 20, vesselTag(0, 2), 2); // an older generation
    put(near + 1, near + 3, vesselTag(1, 0), 3); // dead by the tick
    put(near + 2, near + 30, vesselTag(1, 0), 4);
    put(near + 4, near + 30, vesselTag(1, 0), 5);
    put(near + 9, near + 30, vesselTag(1, 0), 6); // not born yet
    put(near, near + 20, vesselTag(7, 0), 7); // a slot beyond the generations
    const kept = compactRecords(list, list.size, near + 5, [3, 0]);
    assert.equal(kept, 3);
    assert.deepEqual([0, 1, 2].map((i) => list.f32[i * recordWords]), [1, 4, 5]);
});
