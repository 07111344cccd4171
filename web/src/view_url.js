// The view in the page's address, so that a link reopens the same view: wake-view's options as
// query parameters. camera=top|orbit|follow|follow:KEY (--camera), half=M (--top-half-m: the
// top view's half-height in metres), hud=0 (--no-hud: no panels or labels, for pictures), and
// what the mouse changed: the orbit's yaw, pitch and dist(ance), the follow camera's view=wing,
// and at=EAST,NORTH where the top view or the orbit was panned off the fleet's centre. Pure.

import { cameraText, defaultCamera, parseCamera } from './camera.js';

function number(params, name, lo, hi) {
    const text = params.get(name);
    if (text === null || text === '') return null;
    const v = Number(text);
    return Number.isFinite(v) && v >= lo && v <= hi ? v : null;
}

/// {camera, hud} from URLSearchParams `params`; what is missing or bad keeps its default.
export function viewFromParams(params) {
    const camera = parseCamera(params.get('camera') ?? 'top') ?? defaultCamera();
    const half = number(params, 'half', 0, 1e6);
    if (half !== null) camera.topHalfHeightM = half;
    const yaw = number(params, 'yaw', -1e6, 1e6);
    if (yaw !== null) camera.yawDeg = yaw;
    const pitch = number(params, 'pitch', 3, 89);
    if (pitch !== null) camera.pitchDeg = pitch;
    const dist = number(params, 'dist', 20, 20000);
    if (dist !== null) camera.distanceM = dist;
    if (params.get('view') === 'wing') camera.followView = 'wing';
    const at = (params.get('at') ?? '').split(',').map(Number);
    if (at.length === 2 && at.every(Number.isFinite)) camera.target = at;
    return { camera, hud: params.get('hud') !== '0' };
}

/// `params` (URLSearchParams, changed in place) with `camera`'s parameters; others stay.
export function paramsForView(params, camera) {
    for (const name of ['camera', 'half', 'yaw', 'pitch', 'dist', 'view', 'at']) params.delete(name);
    params.set('camera', cameraText(camera));
    if (camera.mode === 'top' && camera.topHalfHeightM > 0) {
        params.set('half', String(Math.round(camera.topHalfHeightM * 10) / 10));
    }
    if (camera.mode === 'orbit') {
        params.set('yaw', String(Math.round(((camera.yawDeg % 360) + 360) % 360)));
        params.set('pitch', String(Math.round(camera.pitchDeg)));
        params.set('dist', String(Math.round(camera.distanceM)));
    }
    if (camera.mode === 'follow' && camera.followView === 'wing') params.set('view', 'wing');
    if (camera.mode !== 'follow' && camera.target) {
        params.set('at', camera.target.map((v) => v.toFixed(1)).join(','));
    }
    return params;
}
