// RM-501 scene shader: instanced unit meshes with Lambert + ambient light, an unlit line list, and
// unlit screen-space triangles (the inset's frame).
// Colours arrive in sRGB and are lit in linear light; `camera.params.x = 1` encodes the output
// to sRGB for targets without an *Srgb format. No storage buffers: runs on WebGL2.

struct Camera {
    clip_from_world: mat4x4<f32>,
    // xyz: unit direction towards the key light (world).
    light_dir: vec4<f32>,
    // x: 1.0 when the shader must sRGB-encode its output.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> camera: Camera;

struct MeshIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
    @location(6) color: vec4<f32>,
};

struct MeshOut {
    // Invariant: the comparison arm is drawn twice (depth, then colour where equal).
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) normal_world: vec3<f32>,
    @location(1) color: vec4<f32>,
};

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@vertex
fn vs_mesh(v: MeshIn) -> MeshOut {
    let model = mat4x4<f32>(v.model_0, v.model_1, v.model_2, v.model_3);
    let world = model * vec4<f32>(v.position, 1.0);
    // Models are rotation · positive scale, so the inverse transpose maps the normal to
    // sum_i c_i n_i / |c_i|^2 with c_i the model's columns.
    let c0 = v.model_0.xyz;
    let c1 = v.model_1.xyz;
    let c2 = v.model_2.xyz;
    let n = c0 * (v.normal.x / max(dot(c0, c0), 1e-12))
          + c1 * (v.normal.y / max(dot(c1, c1), 1e-12))
          + c2 * (v.normal.z / max(dot(c2, c2), 1e-12));
    var out: MeshOut;
    out.clip = camera.clip_from_world * world;
    out.normal_world = n;
    out.color = vec4<f32>(srgb_to_linear(v.color.rgb), v.color.a);
    return out;
}

fn finish(linear_rgb: vec3<f32>, alpha: f32) -> vec4<f32> {
    let rgb = clamp(linear_rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    if (camera.params.x > 0.5) {
        return vec4<f32>(linear_to_srgb(rgb), alpha);
    }
    return vec4<f32>(rgb, alpha);
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal_world);
    let key = max(dot(n, camera.light_dir.xyz), 0.0);
    // A weak fill light from the opposite side keeps shadowed faces readable.
    let fill_dir = normalize(vec3<f32>(-camera.light_dir.x, -camera.light_dir.y, 0.35));
    let fill = max(dot(n, fill_dir), 0.0);
    let light = 0.30 + 0.68 * key + 0.22 * fill;
    return finish(in.color.rgb * light, in.color.a);
}

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(v: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = camera.clip_from_world * vec4<f32>(v.position, 1.0);
    out.color = vec4<f32>(srgb_to_linear(v.color.rgb), v.color.a);
    return out;
}

// The inset's frame and background: positions are clip-space already (x, y in −1…1).
@vertex
fn vs_screen(v: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = vec4<f32>(v.position.xy, 0.0, 1.0);
    out.color = vec4<f32>(srgb_to_linear(v.color.rgb), v.color.a);
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return finish(in.color.rgb, in.color.a);
}
