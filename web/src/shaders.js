// The page's GLSL (ES 3.00, WebGL2): wake-view's shaders (src/render/shaders.hpp) with the same
// constants and formulas, so that the page draws what wake-view draws.
//
// The differences are GLSL ES's: precision qualifiers, and the vessels' generations in a 2D
// integer texture (WebGL2 has no buffer textures), `generationsWidth` slots to a row. The
// particle shader evaluates every particle where it is drawn, from its launch state:
// p(t) = p0 + v·t + ½·(0, 0, az)·t² clamped to the surface, t the time since its birth tick,
// the evaluation of births.js's positionAt in float32.

/// Slots per row of the generations texture.
export const generationsWidth = 256;

// What every particle program reads: the record layout of feed.js and whether a particle is
// drawn at tick u_tick: alive (birth <= tick < death, as unsigned differences of the 32-bit
// ticks) and of its vessel's current generation.
const particleInputs = `
layout(location = 0) in vec3 a_p0;
layout(location = 1) in vec3 a_v;
layout(location = 2) in float a_az;
layout(location = 3) in uint a_birth;
layout(location = 4) in uint a_death;
layout(location = 5) in uint a_vessel;
layout(location = 6) in uint a_emitter;
uniform uint u_tick;
uniform highp usampler2D u_generations;

bool drawn() {
    int age = int(u_tick - a_birth);
    int left = int(a_death - u_tick);
    if (age < 0 || left <= 0) return false;
    int slot = int(a_vessel >> 16u);
    uint generation = texelFetch(u_generations,
                                 ivec2(slot % ${generationsWidth}, slot / ${generationsWidth}), 0).r;
    return generation == (a_vessel & 0xFFFFu);
}
`;

const vertexHeader = `#version 300 es
precision highp float;
precision highp int;
`;
const fragmentHeader = `#version 300 es
precision highp float;
`;

/// The particles as point sprites: size by distance and age, alpha fading with age, colour by
/// emitter (or white). u_ortho_px_per_m > 0: an orthographic camera with that scale.
export const spriteVertex = `${vertexHeader}${particleInputs}
uniform float u_frac;
uniform float u_step_s;
uniform mat4 u_view_proj;
uniform vec3 u_eye;
uniform vec3 u_shift;
uniform float u_px_per_m_at_1m;
uniform float u_ortho_px_per_m;
uniform int u_plain;
out vec4 v_color;
out float v_point_px;

// Per emitter (ship waves, bow spray, stern wash), chosen with selects rather than indexed
// arrays, which a software renderer runs through memory for every vertex.
vec3 emitter_color(bool bow, bool stern) {
    return bow ? vec3(1.00, 1.00, 1.00) : stern ? vec3(0.90, 0.96, 0.95) : vec3(0.82, 0.90, 1.00);
}

void main() {
    if (!drawn()) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: nothing drawn
        gl_PointSize = 0.0;
        v_color = vec4(0.0);
        v_point_px = 0.0;
        return;
    }
    float t = (float(int(u_tick - a_birth)) + u_frac) * u_step_s;
    float life = max(float(a_death - a_birth) * u_step_s, u_step_s);
    float f = clamp(t / life, 0.0, 1.0);
    vec3 p = a_p0 + a_v * t;
    p.z = max(a_p0.z + (a_v.z + 0.5 * a_az * t) * t, 0.0);
    vec3 world = p - u_shift;
    gl_Position = u_view_proj * vec4(world, 1.0);
    bool bow = a_emitter == 1u;
    bool stern = a_emitter >= 2u;
    // Foam spreads as it ages; spray stays small.
    float size_m = bow ? 0.45 : (stern ? 1.6 : 1.2) * (1.0 + 1.5 * f);
    float px = u_ortho_px_per_m > 0.0 ? size_m * u_ortho_px_per_m
                                      : size_m * u_px_per_m_at_1m / max(distance(world, u_eye), 1.0);
    gl_PointSize = clamp(px, 1.0, 64.0);
    v_point_px = gl_PointSize;
    // Fades in over its first tenth and out with age; a sprite under a pixel keeps its share.
    float base = bow ? 0.75 : stern ? 0.16 : 0.55;
    float alpha = base * smoothstep(0.0, 0.1, f) * (1.0 - f) * min(px * px, 1.0);
    v_color = vec4(u_plain != 0 ? vec3(1.0) : emitter_color(bow, stern), alpha);
}
`;

export const spriteFragment = `${fragmentHeader}
in vec4 v_color;
in float v_point_px;
out vec4 color;
void main() {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    float r = dot(c, c);
    if (r > 1.0) discard;
    // Round and soft: full at the centre, nothing at the rim.
    float soft = v_point_px < 2.0 ? 1.0 : 1.0 - smoothstep(0.25, 1.0, r);
    color = vec4(v_color.rgb, v_color.a * soft);
}
`;

/// Positions at u_tick + u_frac of every particle, as the sprite shader places them, with
/// whether each is drawn, captured by transform feedback: the page's check that the shader
/// and positionAt agree (wakeViewer.probe()).
export const probeVertex = `${vertexHeader}${particleInputs}
uniform float u_frac;
uniform float u_step_s;
out vec3 o_position;
flat out uint o_drawn;
void main() {
    float t = (float(int(u_tick - a_birth)) + u_frac) * u_step_s;
    vec3 p = a_p0 + a_v * t;
    p.z = max(a_p0.z + (a_v.z + 0.5 * a_az * t) * t, 0.0);
    o_position = p;
    o_drawn = drawn() ? 1u : 0u;
    gl_Position = vec4(0.0);
}
`;

// A transform-feedback program still needs a fragment shader in GLSL ES.
export const emptyFragment = `${fragmentHeader}
out vec4 color;
void main() { color = vec4(0.0); }
`;

/// The sea: a plane at z = 0 under a sun, with a ripple of a few sines in its normal for some
/// texture and fog towards the horizon.
export const seaVertex = `${vertexHeader}
layout(location = 0) in vec2 a_xy;
uniform mat4 u_view_proj;
uniform vec3 u_center;
uniform float u_half_m;
out vec3 v_world;
void main() {
    vec3 world = vec3(u_center.xy + a_xy * u_half_m, 0.0);
    v_world = world;
    gl_Position = u_view_proj * vec4(world, 1.0);
}
`;

export const seaFragment = `${fragmentHeader}
in vec3 v_world;
uniform vec3 u_eye;
uniform vec3 u_sun;
uniform vec3 u_fog;
uniform float u_fog_per_m;
uniform vec2 u_ripple_origin;
out vec4 color;
void main() {
    // Whole periods in 4,096 m, the span u_ripple_origin is taken modulo.
    const float k = 6.2831853 / 4096.0;
    vec2 q = (v_world.xy + u_ripple_origin) * k;
    vec3 n = normalize(vec3(0.020 * cos(8.0 * q.x + 5.0 * q.y) + 0.012 * cos(13.0 * q.y - 3.0 * q.x),
                            0.020 * sin(7.0 * q.y - 6.0 * q.x) + 0.012 * sin(11.0 * q.x + 2.0 * q.y),
                            1.0));
    vec3 view = normalize(u_eye - v_world);
    float diffuse = max(dot(n, u_sun), 0.0);
    float fresnel = pow(1.0 - max(dot(n, view), 0.0), 4.0);
    float glint = pow(max(dot(reflect(-u_sun, n), view), 0.0), 60.0);
    vec3 deep = vec3(0.05, 0.17, 0.30);
    vec3 lit = deep * (0.55 + 0.45 * diffuse) + fresnel * vec3(0.35, 0.45, 0.55) + glint * 0.25;
    float fog = 1.0 - exp(-distance(u_eye, v_world) * u_fog_per_m);
    color = vec4(mix(lit, u_fog, clamp(fog, 0.0, 1.0)), 1.0);
}
`;

/// The sky: a triangle over the whole screen, shaded by each pixel's ray elevation.
export const skyVertex = `${vertexHeader}
out vec2 v_ndc;
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
    v_ndc = p;
    gl_Position = vec4(p, 1.0, 1.0);
}
`;

export const skyFragment = `${fragmentHeader}
in vec2 v_ndc;
uniform mat4 u_inverse_view_proj;
uniform vec3 u_fog;
out vec4 color;
void main() {
    vec4 near = u_inverse_view_proj * vec4(v_ndc, -1.0, 1.0);
    vec4 far = u_inverse_view_proj * vec4(v_ndc, 1.0, 1.0);
    vec3 ray = normalize(far.xyz / far.w - near.xyz / near.w);
    float up = clamp(ray.z, 0.0, 1.0);
    vec3 zenith = vec3(0.18, 0.36, 0.64);
    color = vec4(mix(u_fog, zenith, pow(up, 0.6)), 1.0);
}
`;

/// Hulls: a lit mesh per vessel.
export const hullVertex = `${vertexHeader}
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
out vec3 v_world;
void main() {
    vec4 world = u_model * vec4(a_position, 1.0);
    v_world = world.xyz;
    v_normal = normalize(u_normal_matrix * a_normal);
    gl_Position = u_view_proj * world;
}
`;

export const hullFragment = `${fragmentHeader}
in vec3 v_normal;
in vec3 v_world;
uniform vec3 u_sun;
uniform vec3 u_color;
uniform vec3 u_eye;
uniform vec3 u_fog;
uniform float u_fog_per_m;
out vec4 color;
void main() {
    float diffuse = max(dot(normalize(v_normal), u_sun), 0.0);
    vec3 lit = u_color * (0.35 + 0.65 * diffuse);
    float fog = 1.0 - exp(-distance(u_eye, v_world) * u_fog_per_m);
    color = vec4(mix(lit, u_fog, clamp(fog, 0.0, 1.0)), 1.0);
}
`;
