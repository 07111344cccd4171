// Where the page looks from: wake-view's cameras (src/render/camera.cpp), with their defaults:
// a top view (north up, the paper's Fig. 7), an orbit about a point, and a camera that follows
// a vessel from astern (chase) or from its starboard bridge wing.
//
// The world is the stream's ENU frame in metres, z up. Matrices are made relative to a shift
// near the camera's target (the point looked at), so that positions kilometres from the origin
// keep their precision in float32 on the GPU; every position the renderer hands the GPU has the
// shift taken off (the shaders' u_shift). Pure: no DOM.

import { invert, lookAt, multiply, ortho, perspective, transform } from './mat4.js';

const deg = Math.PI / 180;
const fovYRad = 45 * deg;

/// A new camera state, wake-view's CameraState defaults.
export function defaultCamera() {
    return {
        mode: 'top', // 'top' | 'orbit' | 'follow'
        followView: 'chase', // 'chase' | 'wing'
        followKey: '', // follow: the vessel's key (else the first with a position)
        yawDeg: 200, // orbit: azimuth of the eye from the target, clockwise from north
        pitchDeg: 30,
        distanceM: 600,
        topHalfHeightM: 0, // top: half the view's height; 0: fit the fleet
        target: null, // orbit and top: [east, north] to look at instead of the fleet's centre
    };
}

/// "top", "orbit", "follow" or "follow:KEY" (wake-view's --camera), or null.
export function parseCamera(text) {
    const s = defaultCamera();
    if (text === 'top') return s;
    if (text === 'orbit') {
        s.mode = 'orbit';
        return s;
    }
    if (text === 'follow' || (typeof text === 'string' && text.startsWith('follow:'))) {
        s.mode = 'follow';
        if (text.length > 7) s.followKey = text.slice(7);
        return s;
    }
    return null;
}

/// The --camera text of a state: what ?camera= holds.
export function cameraText(s) {
    if (s.mode === 'follow') return s.followKey ? `follow:${s.followKey}` : 'follow';
    return s.mode;
}

/// A vessel's bow direction in the ENU frame from its true heading.
export function forwardOf(headingDeg) {
    return [Math.sin(headingDeg * deg), Math.cos(headingDeg * deg)];
}

function followed(s, vessels) {
    for (const v of vessels) {
        if (v.hasPosition && (!s.followKey || v.key === s.followKey)) return v;
    }
    return null;
}

/// The centre of the vessels with a position and half the extent that shows them all.
export function fleetExtent(vessels) {
    let lo = [Infinity, Infinity];
    let hi = [-Infinity, -Infinity];
    for (const v of vessels) {
        if (!v.hasPosition) continue;
        lo = [Math.min(lo[0], v.eastM), Math.min(lo[1], v.northM)];
        hi = [Math.max(hi[0], v.eastM), Math.max(hi[1], v.northM)];
    }
    if (lo[0] > hi[0]) return { centre: [0, 0], half: 300 };
    // Room for the wakes astern: a few hundred metres beyond the outermost vessels.
    return {
        centre: [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2],
        half: Math.max(hi[0] - lo[0], hi[1] - lo[1]) / 2 + 300,
    };
}

/**
 * The view of state `s` over `vessels` for a `width` × `height` picture (device pixels):
 * {viewProj, inverseViewProj, eye (shifted), shift [x, y, 0], pxPerMAt1m, orthoPxPerM,
 * followed, look (world)}.
 */
export function cameraView(s, vessels, width, height) {
    const aspect = Math.max(width, 1) / Math.max(height, 1);
    const { centre, half } = fleetExtent(vessels);
    let eye;
    let look;
    let up = [0, 0, 1];
    let proj;
    let pxPerMAt1m = 0;
    let orthoPxPerM = 0;
    const f = s.mode === 'follow' ? followed(s, vessels) : null;
    if (s.mode === 'top') {
        const target = s.target ?? centre;
        const h = s.topHalfHeightM > 0 ? s.topHalfHeightM : half;
        eye = [target[0], target[1], 2000];
        look = [target[0], target[1], 0];
        up = [0, 1, 0]; // north up
        const hf = Math.fround(h);
        proj = ortho(-hf * aspect, hf * aspect, -hf, hf, 1, 4000);
        orthoPxPerM = height / (2 * hf);
    } else {
        const t = s.target ?? centre;
        const target = [t[0], t[1], 0];
        let distance = s.distanceM;
        if (f !== null) {
            const fwd = forwardOf(f.hasHeading ? f.headingDeg : 0);
            const starboard = [fwd[1], -fwd[0]];
            const length = Math.max(f.lengthM, 10);
            const beam = Math.max(f.beamM, 3);
            const at = [f.eastM, f.northM, 0];
            if (s.followView === 'chase') {
                const back = 1.5 * length + 40;
                eye = [at[0] - fwd[0] * back, at[1] - fwd[1] * back, 0.4 * length + 15];
                look = [at[0] + fwd[0] * 0.5 * length, at[1] + fwd[1] * 0.5 * length, 0];
            } else {
                // On the starboard bridge wing, a little forward of amidships, looking aft
                // along the side at the wake.
                eye = [
                    at[0] + fwd[0] * 0.1 * length + starboard[0] * 0.6 * beam,
                    at[1] + fwd[1] * 0.1 * length + starboard[1] * 0.6 * beam,
                    Math.max(0.08 * length, 6),
                ];
                look = [
                    at[0] - fwd[0] * 1.5 * length + starboard[0] * 0.8 * beam,
                    at[1] - fwd[1] * 1.5 * length + starboard[1] * 0.8 * beam,
                    0,
                ];
            }
        } else {
            if (s.mode === 'orbit' && s.distanceM <= 0) distance = half * 2;
            const cp = Math.cos(s.pitchDeg * deg);
            eye = [
                target[0] + distance * cp * Math.sin(s.yawDeg * deg),
                target[1] + distance * cp * Math.cos(s.yawDeg * deg),
                target[2] + distance * Math.sin(s.pitchDeg * deg),
            ];
            look = target;
        }
        proj = perspective(fovYRad, aspect, 1, 30000);
        pxPerMAt1m = height / (2 * Math.tan(fovYRad / 2));
    }
    const shift = [look[0], look[1], 0];
    const eyeShifted = [eye[0] - shift[0], eye[1] - shift[1], eye[2]];
    const lookShifted = [look[0] - shift[0], look[1] - shift[1], look[2]];
    const viewProj = multiply(proj, lookAt(eyeShifted, lookShifted, up));
    return {
        viewProj,
        inverseViewProj: invert(viewProj),
        eye: eyeShifted,
        shift,
        look,
        pxPerMAt1m,
        orthoPxPerM,
        followed: f,
    };
}

/// Where world position `p` lands in a `width` × `height` picture, [x, y] from its top left;
/// null behind the camera.
export function project(view, p, width, height) {
    const clip = transform(view.viewProj, [p[0] - view.shift[0], p[1] - view.shift[1], p[2], 1]);
    if (clip[3] <= 0) return null;
    return [
        ((clip[0] / clip[3] + 1) * 0.5) * width,
        ((1 - clip[1] / clip[3]) * 0.5) * height,
    ];
}

/// "top", "orbit", "follow, chase: NAME", "follow, bridge wing: NAME", as wake-view's HUD says
/// it; the orbit's yaw, pitch and distance, and the top view's scale once zoomed, after a comma.
export function cameraDescription(s, view, label) {
    let text = s.mode === 'top' ? 'top'
        : s.mode === 'orbit' ? 'orbit'
        : s.followView === 'chase' ? 'follow, chase' : 'follow, bridge wing';
    if (view.followed) text += `: ${label(view.followed)}`;
    if (s.mode === 'orbit' && !view.followed) {
        const yaw = ((s.yawDeg % 360) + 360) % 360;
        text += `, yaw ${yaw.toFixed(0)}°, pitch ${s.pitchDeg.toFixed(0)}°, ${s.distanceM.toFixed(0)} m`;
    } else if (s.mode === 'top' && s.topHalfHeightM > 0) {
        text += `, ${s.topHalfHeightM.toFixed(0)} m to the top edge`;
    }
    return text;
}
