// One shader for every layer: flat colour where the normal is zero (2D,
// lines, markers), Lambert shading with an ambient floor where it is not
// (3D boxes and balls).

struct Globals {
    clip_from_world: mat4x4<f32>,
    // xyz: unit direction towards the light.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_main(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.position = globals.clip_from_world * vec4<f32>(position, 1.0);
    out.color = color;
    out.normal = normal;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    if (dot(in.normal, in.normal) < 0.25) {
        return in.color;
    }
    let n = normalize(in.normal);
    let diffuse = max(dot(n, globals.light.xyz), 0.0);
    let shade = 0.42 + 0.58 * diffuse;
    return vec4<f32>(in.color.rgb * shade, in.color.a);
}
