//! Golden-image tests of the 3D renderer (native, wgpu Vulkan backend: lavapipe on CPU).
//!
//! Real teachbox snapshots (home, the zero pose typed in, a Δ-corrected jog in mid-move, a
//! close-up of the closed gripper, the worked example, the antiparallel jog with the comparison
//! arm — each mapped by `rm501_render::scene_input` as the page maps it) are rendered offscreen
//! at 256×192 (or the page's and a screen's size) and compared with `tests/golden/*.png`
//! (mean absolute difference per channel < [`MAX_MEAN_ABS_DIFF`], fewer than
//! [`MAX_OUTLIER_FRACTION`] of the pixels off by more than [`OUTLIER_THRESHOLD`]). Regenerate
//! with `RM501_UPDATE_GOLDEN=1 cargo test -p rm501-render --test golden`; on a mismatch the
//! actual frame is written next to the golden as `*.actual.png`. Pixel properties that a
//! broken scene cannot pass sit beside the comparisons. No adapter → the tests fail.
#![cfg(not(target_arch = "wasm32"))]

#[path = "support/pixels.rs"]
mod pixels;
use glam::{DVec2, DVec3};
use pixels::{fraction, is_background, is_body, window, window_in};
use rm501_render::{
    OFFSCREEN_FORMAT, OrbitCamera, Renderer, SceneInput, TopInset, ViewPreset, finger_tips_mm,
    render_offscreen_rgba, scene_input,
};
use rm501_teachbox::correction::{Axis, CorrectionCase};
use rm501_teachbox::kinematics::{Joints, link_frames};
use rm501_teachbox::movemaster::Gripper;
use rm501_teachbox::situations::{SituationName, situation};
use rm501_teachbox::teachbox::{Command, JogKey, Mode, Teachbox};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

const SIZE_PX: (u32, u32) = pixels::RENDER_PX;
const MAX_MEAN_ABS_DIFF: f64 = 2.0;
const OUTLIER_THRESHOLD: u8 = 32;
const MAX_OUTLIER_FRACTION: f64 = 0.01;
/// The renderer's CPU budget per frame (the brief: far below 2 ms).
const CPU_BUDGET_SECS: f64 = 2e-3;

/// The positive twins of the core's `compile_fail` doc tests (`src/lib.rs`): the paths they `use`
/// resolve here, where the dependency exists, so there they fail only because the core lacks it
/// (a renamed item would make this file fail to compile, and the twin be fixed with it).
#[allow(unused_imports)]
mod layering_paths_resolve_there {
    use rm501_render::Renderer;
    use wgpu::Device;
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_name: String,
}

/// One device for all tests, restricted to WebGL2's limits so that anything the browser
/// fallback could not do fails here as a validation error.
fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let request = |force_fallback_adapter| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                force_fallback_adapter,
                ..Default::default()
            }))
        };
        // Prefer the CPU adapter (lavapipe): the golden images were made with it.
        let adapter = request(true).or_else(|_| request(false)).unwrap_or_else(|error| {
            panic!(
                "no wgpu Vulkan adapter found ({error}); the golden tests need one: install Mesa's \
                 lavapipe (Debian package mesa-vulkan-drivers)"
            )
        });
        let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("golden tests"),
            required_limits: limits,
            ..Default::default()
        }))
        .unwrap_or_else(|error| panic!("requesting a device with WebGL2 limits failed: {error}"));
        Gpu {
            device,
            queue,
            adapter_name: adapter.get_info().name,
        }
    })
}

fn render(scene: &SceneInput, camera: &OrbitCamera) -> Vec<u8> {
    render_sized(scene, camera, SIZE_PX)
}

/// [`render`] at another size (the page-sized goldens).
fn render_sized(scene: &SceneInput, camera: &OrbitCamera, size_px: (u32, u32)) -> Vec<u8> {
    let gpu = gpu();
    if let Some(dir) = std::env::var_os("RM501_GOLDEN_PREVIEW") {
        // A large frame of the same scene, for a person to look at (not compared).
        let size = if size_px == SIZE_PX {
            (4 * SIZE_PX.0, 4 * SIZE_PX.1)
        } else {
            size_px
        };
        let rgba = pollster::block_on(render_offscreen_rgba(
            &gpu.device,
            &gpu.queue,
            size,
            scene,
            camera,
        ))
        .expect("preview render");
        let name = format!(
            "{:016x}.png",
            rgba.iter()
                .fold(0xcbf29ce484222325_u64, |h, &b| (h ^ u64::from(b))
                    .wrapping_mul(0x100000001b3))
        );
        write_png_sized(&Path::new(&dir).join(name), &rgba, size);
    }
    pollster::block_on(render_offscreen_rgba(
        &gpu.device,
        &gpu.queue,
        size_px,
        scene,
        camera,
    ))
    .unwrap_or_else(|error| panic!("offscreen render on {} failed: {error}", gpu.adapter_name))
}

fn joints(deg: [f64; 5]) -> Joints {
    Joints::from_deg(deg).expect("finite test angles")
}

/// The pendant as it opens: a real teachbox snapshot at home, mapped as the page maps it.
fn home() -> SceneInput {
    scene_input(&Teachbox::default().snapshot())
}

/// A fresh teachbox after `commands`, each accepted and run until both the arm and the
/// comparison arm are at rest.
fn at_rest_after(commands: impl IntoIterator<Item = Command>) -> Teachbox {
    let mut teachbox = Teachbox::default();
    for command in commands {
        teachbox.handle(command).expect("accepted");
        for _ in 0..6000 {
            let snapshot = teachbox.snapshot();
            if !snapshot.moving && snapshot.comparison.as_ref().is_none_or(|c| !c.moving) {
                break;
            }
            teachbox.step(0.01);
        }
        assert!(!teachbox.snapshot().moving, "still moving after 60 s");
    }
    teachbox
}

/// The zero pose typed in on a real teachbox (θ = 0: the arm level and stretched, the tool
/// horizontal), the move from home finished: its TCP path and straight line stay drawn, as on the
/// page.
fn zero_scene() -> SceneInput {
    let scene = scene_input(&at_rest_after([Command::MoveToDeg([0.0; 5])]).snapshot());
    assert_eq!(scene.joints, Joints::ZERO);
    assert!(scene.ghost_joints.is_none() && scene.correction.is_none());
    assert!(!scene.tcp_path_mm.is_empty(), "the last move's path");
    scene
}

/// A +y XYZ jog with the Δ correction (docs/ROBOT.md §5) on a real teachbox, drawn from its
/// snapshot as the page draws it: from θ = (−20, 60, −60, −60, 15)° 100 mm in +y, 60 % of the
/// way through the joint-interpolated move — the ghost at the target, the curved TCP path, the
/// straight start → target line and the Δ overlay.
fn jog_scene() -> SceneInput {
    let mut teachbox = Teachbox::default();
    let commands = [
        Command::MoveToDeg([-20.0, 60.0, -60.0, -60.0, 15.0]),
        Command::SetMode(Mode::Xyz),
        Command::SetStep(100.0),
    ];
    for command in commands {
        teachbox.handle(command).expect("accepted");
        for _ in 0..1000 {
            teachbox.step(0.01);
        }
    }
    teachbox
        .handle(Command::Jog {
            key: JogKey::Axis(Axis::Y),
            sign: 1.0,
        })
        .expect("the jog is reachable");
    let duration_secs = teachbox
        .snapshot()
        .motion
        .expect("a move runs")
        .planned
        .plan
        .duration_secs();
    teachbox.step(0.6 * duration_secs);
    let snapshot = teachbox.snapshot();
    assert!(snapshot.moving, "still on its way");
    scene_input(&snapshot)
}

/// The pendant at home with its gripper at `opening` (1 open … 0 closed): a real snapshot whose
/// gripper fields are set as the core's 0.3 s animation leaves them (the gripper commands are
/// still being written), mapped as the page maps it.
fn gripper_scene(opening: f64) -> SceneInput {
    let mut snapshot = Teachbox::default().snapshot();
    snapshot.gripper = if opening < 1.0 {
        Gripper::Closed
    } else {
        Gripper::Open
    };
    snapshot.gripper_opening = opening;
    scene_input(&snapshot)
}

/// A close-up of the gripper: aimed at the middle of the fingers from the side o points to
/// (the fingers close along n, so the gap faces the camera), turned a little and from above,
/// so the table is behind the gap.
fn gripper_camera(scene: &SceneInput) -> OrbitCamera {
    let frames = link_frames(&scene.geometry, &scene.joints);
    let middle = frames
        .flange
        .translation
        .lerp(frames.tool.translation, 0.55);
    let o = frames.tool.matrix3.y_axis;
    OrbitCamera {
        target_mm: middle.as_vec3(),
        yaw_rad: o.y.atan2(o.x) as f32 + 25f32.to_radians(),
        pitch_rad: 35f32.to_radians(),
        distance_mm: 480.0,
        ..perspective()
    }
}

fn perspective() -> OrbitCamera {
    OrbitCamera::from_preset(ViewPreset::Perspective)
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
}

fn write_png_sized(path: &Path, rgba: &[u8], size_px: (u32, u32)) {
    let file =
        std::fs::File::create(path).unwrap_or_else(|e| panic!("create {}: {e}", path.display()));
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), size_px.0, size_px.1);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().expect("png header");
    writer.write_image_data(rgba).expect("png data");
}

fn read_png(path: &Path, size_px: (u32, u32)) -> Option<Vec<u8>> {
    let file = std::fs::File::open(path).ok()?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .ok()?;
    let mut buf = vec![0; reader.output_buffer_size()?];
    let info = reader.next_frame(&mut buf).ok()?;
    let expected = (
        size_px.0,
        size_px.1,
        png::ColorType::Rgba,
        png::BitDepth::Eight,
    );
    ((info.width, info.height, info.color_type, info.bit_depth) == expected).then(|| {
        buf.truncate(info.buffer_size());
        buf
    })
}

/// (mean absolute difference per channel, fraction of pixels with a channel off by more than
/// [`OUTLIER_THRESHOLD`]).
fn difference(a: &[u8], b: &[u8]) -> (f64, f64) {
    let total: u64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    let outliers = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| {
            p.iter()
                .zip(q.iter())
                .any(|(x, y)| x.abs_diff(*y) > OUTLIER_THRESHOLD)
        })
        .count();
    (
        total as f64 / a.len() as f64,
        outliers as f64 / (a.len() / 4) as f64,
    )
}

#[track_caller]
fn check_golden(name: &str, rgba: &[u8]) {
    check_golden_sized(name, rgba, SIZE_PX);
}

#[track_caller]
fn check_golden_sized(name: &str, rgba: &[u8], size_px: (u32, u32)) {
    let write_png = |path: &Path, rgba: &[u8]| write_png_sized(path, rgba, size_px);
    let dir = golden_dir();
    let golden_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}.actual.png"));
    if std::env::var_os("RM501_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(&dir).expect("create tests/golden");
        write_png(&golden_path, rgba);
        let _ = std::fs::remove_file(&actual_path);
        return;
    }
    let Some(golden) = read_png(&golden_path, size_px) else {
        write_png(&actual_path, rgba);
        panic!(
            "golden image {} is missing or not {}×{} RGBA8; the actual frame is in {}; \
             regenerate with RM501_UPDATE_GOLDEN=1",
            golden_path.display(),
            size_px.0,
            size_px.1,
            actual_path.display()
        );
    };
    let (mean, outliers) = difference(&golden, rgba);
    if mean >= MAX_MEAN_ABS_DIFF || outliers >= MAX_OUTLIER_FRACTION {
        write_png(&actual_path, rgba);
        panic!(
            "{name}: differs from {} (mean |Δ| {mean:.3} per channel, limit {MAX_MEAN_ABS_DIFF}; \
             {:.2} % of pixels off by > {OUTLIER_THRESHOLD}, limit {:.0} %); actual frame in {}",
            golden_path.display(),
            outliers * 100.0,
            MAX_OUTLIER_FRACTION * 100.0,
            actual_path.display()
        );
    }
    let _ = std::fs::remove_file(&actual_path);
}

fn is_axis_red(p: [u8; 3]) -> bool {
    let [r, g, b] = p.map(i32::from);
    r >= 120 && g <= 80 && b <= 80
}

#[track_caller]
fn assert_body_at(rgba: &[u8], camera: &OrbitCamera, point_mm: DVec3, what: &str) {
    let at = camera
        .project_to_px(point_mm, SIZE_PX)
        .unwrap_or_else(|| panic!("{what} is behind the camera"));
    let pixels = window(rgba, at, 3);
    assert!(
        pixels.iter().any(|&p| is_body(p)),
        "{what}: no body-coloured pixel near {at} (found {:?})",
        &pixels[..pixels.len().min(6)]
    );
}

/// Checks every picture must pass: not just background, some sky, body colour on the arm.
#[track_caller]
fn assert_scene_basics(rgba: &[u8], scene: &SceneInput, camera: &OrbitCamera) {
    assert_eq!(rgba.len(), (SIZE_PX.0 * SIZE_PX.1 * 4) as usize);
    let background = fraction(rgba, is_background);
    assert!(
        background < 0.85,
        "{:.1} % of the frame is background",
        background * 100.0
    );
    let frames = link_frames(&scene.geometry, &scene.joints);
    let a2 = scene.geometry.upper_arm_mm;
    let a3 = scene.geometry.forearm_mm;
    assert_body_at(
        rgba,
        camera,
        frames
            .shoulder
            .transform_point3(DVec3::new(0.5 * a2, 0.0, 0.0)),
        "upper arm",
    );
    assert_body_at(
        rgba,
        camera,
        frames
            .elbow
            .transform_point3(DVec3::new(0.5 * a3, 0.0, 0.0)),
        "forearm",
    );
    let tcp = frames.tool.translation;
    let tcp_px = camera
        .project_to_px(tcp, SIZE_PX)
        .expect("TCP in front of the camera");
    let not_background = window(rgba, tcp_px, 3)
        .into_iter()
        .filter(|&p| !is_background(p))
        .count();
    assert!(not_background > 10, "nothing drawn at the TCP ({tcp_px})");
}

#[test]
fn home_pose() {
    let (scene, camera) = (home(), perspective());
    let rgba = render(&scene, &camera);
    assert_scene_basics(&rgba, &scene, &camera);
    check_golden("home", &rgba);
}

#[test]
fn zero_pose() {
    let (scene, camera) = (zero_scene(), perspective());
    let rgba = render(&scene, &camera);
    assert_scene_basics(&rgba, &scene, &camera);
    check_golden("zero", &rgba);
}

#[test]
fn jog_with_correction_and_ghost() {
    let (scene, camera) = (jog_scene(), perspective());
    let rgba = render(&scene, &camera);
    assert_scene_basics(&rgba, &scene, &camera);
    check_golden("jog", &rgba);
}

#[test]
fn jog_top_view_shows_p0_a0_and_the_delta_arc() {
    let (scene, camera) = (jog_scene(), OrbitCamera::from_preset(ViewPreset::Top));
    let rgba = render(&scene, &camera);
    let background = fraction(&rgba, is_background);
    assert!(background < 0.85, "{:.1} % background", background * 100.0);
    let overlay = scene.correction.expect("jog has an overlay");
    // The corrected a⁰ arrow (cyan) is visible half-way along it.
    let half = overlay.p0_new_mm
        + overlay.a0_corrected * 0.5 * f64::from(rm501_render::A0_ARROW_MM_PER_UNIT);
    let at = camera
        .project_to_px(half.extend(6.0), SIZE_PX)
        .expect("visible");
    let cyan = window(&rgba, at, 3)
        .into_iter()
        .filter(|&[r, g, b]| r < 90 && g > 150 && b > 170)
        .count();
    assert!(cyan >= 2, "no corrected-a⁰ cyan near {at}");
    check_golden("jog_top", &rgba);
}

/// In the front view (x right, z up) the home pose shows the convention: θ2 > 0 lifts the upper
/// arm, θ3 < 0 bends the elbow down (forearm level at θ2 + θ3 = 0), the gripper points down-forward.
#[test]
fn front_view_shows_the_joint_convention() {
    let (scene, camera) = (home(), OrbitCamera::from_preset(ViewPreset::Front));
    let rgba = render(&scene, &camera);
    assert_scene_basics(&rgba, &scene, &camera);
    let frames = link_frames(&scene.geometry, &scene.joints);
    let px = |p: DVec3| camera.project_to_px(p, SIZE_PX).expect("visible");
    let (shoulder, elbow) = (
        px(frames.shoulder.translation),
        px(frames.elbow.translation),
    );
    let (wrist, tcp) = (px(frames.wrist.translation), px(frames.tool.translation));
    assert!(
        elbow.y < shoulder.y - 20.0 && elbow.x > shoulder.x,
        "upper arm up and forward"
    );
    assert!(
        (wrist.y - elbow.y).abs() < 3.0 && wrist.x > elbow.x + 20.0,
        "forearm level"
    );
    assert!(
        tcp.y > wrist.y + 20.0 && tcp.x > wrist.x,
        "gripper down and forward"
    );
    // Along the gripper, between wrist and TCP, something is drawn.
    let mid = (wrist + tcp) * 0.5;
    assert!(
        window(&rgba, mid, 2).into_iter().any(|p| !is_background(p)),
        "gripper missing at {mid}"
    );
}

/// The closed gripper in close-up (golden `gripper_closed`); against the open one from the same
/// camera the jaws are drawn where `finger_tips_mm` puts them: on the centre line of each closed
/// and each open finger the two frames differ (finger in one, the table through the gap or
/// beside the closed jaws in the other).
#[test]
fn closed_gripper_close_up() {
    let (closed, open) = (gripper_scene(0.0), gripper_scene(1.0));
    assert_eq!(closed.gripper_opening, 0.0);
    let camera = gripper_camera(&closed);
    let (closed_rgba, open_rgba) = (render(&closed, &camera), render(&open, &camera));
    let background = fraction(&closed_rgba, is_background);
    assert!(background < 0.85, "{:.1} % background", background * 100.0);
    // A finger's centre line 25 mm above its tip: the tip shifted half a finger outwards.
    let finger_points = |scene: &SceneInput| {
        let frames = link_frames(&scene.geometry, &scene.joints);
        let (tcp, a) = (frames.tool.translation, frames.tool.matrix3.z_axis);
        finger_tips_mm(scene).map(|tip| {
            let tip = tip.as_dvec3();
            let outwards = (tip - tcp).normalize();
            tip + outwards * 4.5 - a * 25.0
        })
    };
    let px = |p: DVec3| {
        camera
            .project_to_px(p, SIZE_PX)
            .expect("in front of the camera")
    };
    let changed_near = |at| {
        let (a, b) = (window(&closed_rgba, at, 1), window(&open_rgba, at, 1));
        a.iter()
            .zip(&b)
            .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 24))
            .count()
    };
    for (what, scene) in [("closed", &closed), ("open", &open)] {
        for point in finger_points(scene) {
            let at = px(point);
            assert!(
                (0.0..SIZE_PX.0 as f32).contains(&at.x) && (0.0..SIZE_PX.1 as f32).contains(&at.y),
                "{what} finger at {at} off the frame"
            );
            let changed = changed_near(at);
            assert!(
                changed >= 5,
                "{what} finger at {at}: only {changed} of 9 pixels differ between open and closed"
            );
        }
    }
    check_golden("gripper_closed", &closed_rgba);
}

#[test]
fn turning_the_waist_moves_the_robot() {
    let camera = perspective();
    let home = home();
    let mut turned = home.clone();
    let mut deg = home.joints.deg();
    deg[0] += 90.0;
    turned.joints = joints(deg);
    let (a, b) = (render(&home, &camera), render(&turned, &camera));
    let (_, changed) = difference(&a, &b);
    assert!(
        changed > 0.04,
        "θ1 + 90° changed only {:.2} % of the pixels",
        changed * 100.0
    );
    assert_scene_basics(&b, &turned, &camera);
    // With p⁰ along +y, the red BKS x axis is visible from the origin out along +x (at θ1 = 0
    // p⁰ lies on top of it).
    let axis_px = camera
        .project_to_px(DVec3::new(250.0, 0.0, 4.0), SIZE_PX)
        .expect("visible");
    let red = window(&b, axis_px, 4)
        .into_iter()
        .filter(|&p| is_axis_red(p))
        .count();
    assert!(red >= 3, "no red x-axis pixels near {axis_px}");
}

#[test]
fn resize_and_reuse_a_renderer() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT, 4);
    let (scene, camera) = (home(), perspective());
    for size in [(128, 96), SIZE_PX, (64, 64)] {
        let rgba = pollster::block_on(renderer.render_offscreen_rgba(
            &gpu.device,
            &gpu.queue,
            size,
            &scene,
            &camera,
        ))
        .expect("render");
        assert_eq!(rgba.len(), (size.0 * size.1 * 4) as usize);
        assert!(
            rgba.chunks_exact(4)
                .any(|p| !is_background([p[0], p[1], p[2]]))
        );
    }
    let empty = pollster::block_on(renderer.render_offscreen_rgba(
        &gpu.device,
        &gpu.queue,
        (0, 10),
        &scene,
        &camera,
    ));
    assert!(empty.is_err());
    // Without MSAA (sample count 1) the frame is the same picture, with harder edges.
    let mut single = Renderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    assert_eq!(single.sample_count(), 1);
    let aliased = pollster::block_on(single.render_offscreen_rgba(
        &gpu.device,
        &gpu.queue,
        SIZE_PX,
        &scene,
        &camera,
    ))
    .expect("render without MSAA");
    let (mean, _) = difference(&aliased, &render(&scene, &camera));
    assert!(
        mean < 3.0,
        "sample count 1 differs by {mean:.2} per channel from 4× MSAA"
    );
    // A renderer for another format refuses the RGBA readback instead of returning BGRA bytes.
    let mut bgra = Renderer::new(&gpu.device, wgpu::TextureFormat::Bgra8Unorm, 4);
    let refused = pollster::block_on(bgra.render_offscreen_rgba(
        &gpu.device,
        &gpu.queue,
        SIZE_PX,
        &scene,
        &camera,
    ));
    assert!(matches!(
        refused,
        Err(rm501_render::RenderError::NotRgba8(_))
    ));
}

/// CPU time per frame: the instance build alone, and build + encode + submit. Prints the numbers
/// (`cargo test --features render --test golden cpu_time -- --nocapture`).
#[test]
fn cpu_time_per_frame_is_far_below_two_ms() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT, 4);
    let scene = jog_scene();
    let camera = perspective();
    let iterations = 500;
    let start = Instant::now();
    let mut instances = 0;
    for _ in 0..iterations {
        instances = renderer.build_instances(std::hint::black_box(&scene));
    }
    let build_secs = start.elapsed().as_secs_f64() / f64::from(iterations);

    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("cpu timing target"),
        size: wgpu::Extent3d {
            width: SIZE_PX.0,
            height: SIZE_PX.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: OFFSCREEN_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    renderer.render(&gpu.device, &gpu.queue, &view, SIZE_PX, &scene, &camera);
    let mut render_secs: Vec<f64> = (0..60)
        .map(|_| {
            let start = Instant::now();
            renderer.render(&gpu.device, &gpu.queue, &view, SIZE_PX, &scene, &camera);
            let secs = start.elapsed().as_secs_f64();
            // Wait outside the timed part so the GPU (lavapipe, on the same CPU) does not pile up.
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("poll");
            secs
        })
        .collect();
    render_secs.sort_by(f64::total_cmp);
    let median_secs = render_secs[render_secs.len() / 2];
    let p90_secs = render_secs[render_secs.len() * 9 / 10];
    println!(
        "renderer CPU per frame: build {:.1} µs ({instances} instances); build + encode + submit \
         median {:.0} µs, p90 {:.0} µs (lavapipe's submit included)",
        build_secs * 1e6,
        median_secs * 1e6,
        p90_secs * 1e6
    );
    assert!(
        build_secs < CPU_BUDGET_SECS / 10.0,
        "instance build takes {:.3} ms",
        build_secs * 1e3
    );
    assert!(
        median_secs < CPU_BUDGET_SECS / 2.0,
        "build + encode + submit takes {:.3} ms",
        median_secs * 1e3
    );
}

// ---------------------------------------------------------------------------------------------
// The Δ construction readable at a glance, and the literal-Δ comparison arm (issue 9)

/// The page's canvas at its size in a 1280×800 window is about 640×430; a screenshot-sized
/// render is what the issue asks for ("a 3° Δ must be visible at 1280×800").
const SCREEN_PX: (u32, u32) = (1280, 800);

/// The task's worked example on a real teachbox: from θ = (0, 60, −60, −60, 15)° +20 mm in y
/// (Δ = 3.0327°), the move finished, mapped as the page maps it.
fn worked_example_scene() -> SceneInput {
    let teachbox = at_rest_after([
        Command::MoveToDeg([0.0, 60.0, -60.0, -60.0, 15.0]),
        Command::SetMode(Mode::Xyz),
        Command::SetStep(20.0),
        Command::Jog {
            key: JogKey::Axis(Axis::Y),
            sign: 1.0,
        },
    ]);
    let scene = scene_input(&teachbox.snapshot());
    let overlay = scene
        .correction
        .expect("the jog's Δ overlay stays after the move");
    assert!((overlay.delta_rad.to_degrees() - 3.0327).abs() < 1e-4);
    scene
}

fn is_arc_yellow([r, g, b]: [u8; 3]) -> bool {
    r > 200 && g > 160 && b < 110
}

fn is_cyan([r, g, b]: [u8; 3]) -> bool {
    r < 80 && g > 190 && b > 200
}

/// The pale lavender of a⁰ before the correction (not the cream body, the metal fingers or the
/// blue a⁰ of now).
fn is_lavender([r, g, b]: [u8; 3]) -> bool {
    r > 170 && g > 165 && b > 235 && b > r + 30
}

fn is_magenta([r, g, b]: [u8; 3]) -> bool {
    r > 180 && g < 130 && b > 160
}

/// The comparison's orange, opaque (its a⁰ and arc) or translucent over the scene (its arm).
fn is_orange([r, g, b]: [u8; 3]) -> bool {
    let [r, g, b] = [r, g, b].map(i32::from);
    // The cream body has r − g ≤ 24, the table and the background are grey-blue.
    r > 120 && r >= g + 30 && r >= b + 30
}

/// Pixels of `rgba` (a `size_px` frame) within `radius_px` of `point_mm` seen by `camera` that
/// `predicate` accepts.
fn count_near(
    rgba: &[u8],
    size_px: (u32, u32),
    camera: &OrbitCamera,
    point_mm: DVec3,
    radius_px: i64,
    predicate: impl Fn([u8; 3]) -> bool,
) -> usize {
    let at = camera
        .project_to_px(point_mm, size_px)
        .expect("in front of the camera");
    window_in(rgba, size_px, at, radius_px)
        .into_iter()
        .filter(|&p| predicate(p))
        .count()
}

/// The top view of the worked example at screenshot size: p⁰, a⁰ before (lavender, dashed) and
/// after (cyan) the 3° correction and the yellow Δ arc are drawn on top of the arm (none of them
/// is hidden under the gripper or the tool-frame arrows) and the 3° opens visibly: the arc is more
/// than 10 px long and the two rays stand more than 10 px apart where they cross it.
#[test]
fn worked_example_top_view_shows_the_3_degree_arc() {
    let scene = worked_example_scene();
    let camera = OrbitCamera::from_preset(ViewPreset::Top);
    let rgba = render_sized(&scene, &camera, SCREEN_PX);
    let overlay = scene.correction.expect("overlay");
    let (centre, radius_mm) = overlay.arc_centre_and_radius_mm();
    let px = |p: DVec3| camera.project_to_px(p, SCREEN_PX).expect("visible");
    let arc_point = |fraction: f64| {
        let start = overlay.a0_uncorrected.y.atan2(overlay.a0_uncorrected.x);
        centre + (DVec2::from_angle(start + fraction * overlay.delta_rad) * radius_mm).extend(0.0)
    };
    let arc_px = px(arc_point(0.0)).distance(px(arc_point(1.0)));
    assert!(arc_px > 10.0, "the 3° arc is only {arc_px:.1} px long");
    let yellow = count_near(&rgba, SCREEN_PX, &camera, arc_point(0.5), 3, is_arc_yellow);
    assert!(
        yellow >= 20,
        "{yellow} yellow pixels at the middle of the Δ arc"
    );
    // Along both a⁰ (to scale, from p⁰_new): before lavender, after cyan; the TCP stands right
    // above p⁰_new, so the gripper and the tool frame would cover them if drawn in the scene.
    let scale = f64::from(rm501_render::A0_ARROW_MM_PER_UNIT);
    let along = |a0: DVec2, t: f64| (overlay.p0_new_mm + a0 * scale * t).extend(6.0);
    for t in [0.12, 0.3, 0.6] {
        let cyan = count_near(
            &rgba,
            SCREEN_PX,
            &camera,
            along(overlay.a0_corrected, t),
            2,
            is_cyan,
        );
        assert!(
            cyan >= 3,
            "no cyan a⁰ after the correction at {t} of its length"
        );
    }
    let lavender = (1..10)
        .map(|k| {
            let t = 0.08 * f64::from(k);
            count_near(
                &rgba,
                SCREEN_PX,
                &camera,
                along(overlay.a0_uncorrected, t),
                3,
                is_lavender,
            )
        })
        .sum::<usize>();
    assert!(
        lavender >= 20,
        "{lavender} lavender pixels along the a⁰ before the correction"
    );
    let p0_mid = (overlay.p0_new_mm * 0.6).extend(6.0);
    let magenta = count_near(&rgba, SCREEN_PX, &camera, p0_mid, 3, is_magenta);
    assert!(magenta >= 6, "p⁰ is hidden: {magenta} magenta pixels");
    check_golden_sized("worked_example_top", &rgba, SCREEN_PX);
}

/// The worked example in the default perspective view at the page's canvas size: the inset in the
/// bottom-right corner shows the construction from above, the arc with it.
#[test]
fn worked_example_perspective_has_the_top_view_inset() {
    let size_px = (640, 430);
    let scene = worked_example_scene();
    let camera = perspective();
    let rgba = render_sized(&scene, &camera, size_px);
    let inset = TopInset::default()
        .view(&scene, &camera, size_px)
        .expect("an inset");
    let [x, y, w, h] = inset.rect_px;
    assert!(x > size_px.0 / 2 && y < size_px.1 / 2 && w == h && w > 150);
    let overlay = scene.correction.expect("overlay");
    let (centre, radius_mm) = overlay.arc_centre_and_radius_mm();
    let start = overlay.a0_uncorrected.y.atan2(overlay.a0_uncorrected.x);
    let middle =
        centre + (DVec2::from_angle(start + 0.5 * overlay.delta_rad) * radius_mm).extend(0.0);
    let in_inset = inset.camera.project_to_px(middle, (w, h)).expect("visible")
        + glam::Vec2::new(x as f32, y as f32);
    let yellow = window_in(&rgba, size_px, in_inset, 3)
        .into_iter()
        .filter(|&p| is_arc_yellow(p))
        .count();
    assert!(
        yellow >= 8,
        "{yellow} yellow pixels at the arc in the inset ({in_inset})"
    );
    check_golden_sized("worked_example_inset", &rgba, size_px);
}

/// The antiparallel case with the comparison arm on a real teachbox: from θ = (−35, 70, −10, 65,
/// 0)° (the tool leans back towards the waist axis, 32 mm from it) 10 mm in −x with the
/// comparison on, both arms at rest, mapped as the page maps the snapshot. The corrected Δ
/// (−13.6°) keeps the waist branch; the task's literal Δ (166.4°) turns a⁰ round, and the IK of
/// Rz(Δ_literal)·RS at p_new is in range only on the other waist branch: the comparison arm has
/// θ1 turned by 180° and reaches over the top (θ2 ≈ 90°), the tool pointing away from the axis.
fn antiparallel_scene() -> SceneInput {
    let teachbox = at_rest_after([
        Command::MoveToDeg([-35.0, 70.0, -10.0, 65.0, 0.0]),
        Command::SetMode(Mode::Xyz),
        Command::SetStep(10.0),
        Command::SetComparison(true),
        Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: -1.0,
        },
    ]);
    let snapshot = teachbox.snapshot();
    let c = snapshot.correction.as_ref().expect("the jog's correction");
    assert_eq!(c.case, CorrectionCase::Antiparallel);
    assert!((c.delta_rad.to_degrees() + 13.6).abs() < 0.1, "{c:?}");
    let scene = scene_input(&snapshot);
    let literal = scene
        .comparison_joints
        .expect("the comparison arm stands apart");
    let [t1, t2, ..] = literal.deg();
    let main_t1 = scene.joints.deg()[0];
    assert!(
        (t1 - (main_t1 + 180.0)).abs() < 1.0,
        "the other waist branch: θ1 {t1} against {main_t1}"
    );
    // Over the top: the upper arm leans back beyond the vertical; the tool keeps its pitch and
    // roll relative to the arm, the whole arm has turned round.
    assert!(t2 > 88.0, "the literal arm reaches over: θ2 {t2}");
    let (main, other) = (
        scene.correction.expect("the corrected Δ overlay"),
        scene.comparison_correction.expect("the literal Δ overlay"),
    );
    assert!(
        (other.delta_rad.to_degrees() - 166.4).abs() < 0.1,
        "{other:?}"
    );
    assert!((main.delta_rad - c.delta_rad).abs() < 1e-12);
    scene
}

/// The literal Δ beside the corrected one: the comparison arm (translucent orange) reaches over
/// the waist axis where the main arm stays on its side, and the orange a⁰ of the literal Δ points
/// the other way round from the cyan corrected one.
#[test]
fn antiparallel_comparison_arm_shows_the_flip() {
    let size_px = (640, 430);
    let scene = antiparallel_scene();
    // Square onto the plane both arms lie in (θ1 of the main arm + 90°), a little from above.
    let plane_yaw = scene.joints.deg()[0] as f32 + 90.0;
    let camera = OrbitCamera {
        target_mm: glam::Vec3::new(0.0, 0.0, 390.0),
        yaw_rad: plane_yaw.to_radians(),
        pitch_rad: 16f32.to_radians(),
        distance_mm: 1800.0,
        ..perspective()
    };
    let rgba = render_sized(&scene, &camera, size_px);
    let (comparison, first) = scene.comparison_arm().expect("the arms differ");
    assert_eq!(first, 0, "θ1 differs: the whole arm is drawn");
    // The comparison's upper arm is drawn orange (translucent over the background).
    let frames = link_frames(&scene.geometry, &comparison);
    let upper =
        frames
            .shoulder
            .transform_point3(DVec3::new(0.5 * scene.geometry.upper_arm_mm, 0.0, 0.0));
    let orange = count_near(&rgba, size_px, &camera, upper, 3, is_orange);
    assert!(
        orange >= 10,
        "{orange} orange pixels at the comparison's upper arm"
    );
    // The main arm is still there, cream, on its side of the axis (its upper arm lies partly
    // behind the comparison's, which stands nearly upright).
    let main = link_frames(&scene.geometry, &scene.joints);
    let main_forearm =
        main.elbow
            .transform_point3(DVec3::new(0.5 * scene.geometry.forearm_mm, 0.0, 0.0));
    let at = camera
        .project_to_px(main_forearm, size_px)
        .expect("visible");
    let cream = window_in(&rgba, size_px, at, 3)
        .into_iter()
        .filter(|&p| is_body(p))
        .count();
    assert!(
        cream >= 5,
        "{cream} cream pixels at the main forearm ({at})"
    );
    check_golden_sized("antiparallel_comparison", &rgba, size_px);
}

/// The same comparison from above at screenshot size: the literal a⁰ (orange) turned by 166°
/// against the corrected one (cyan, −13.6°), both arcs drawn.
#[test]
fn antiparallel_comparison_top_view() {
    let scene = antiparallel_scene();
    let camera = OrbitCamera::from_preset(ViewPreset::Top);
    let rgba = render_sized(&scene, &camera, SCREEN_PX);
    let literal = scene.comparison_correction.expect("set");
    let (centre, radius_mm) = literal.arc_centre_and_radius_mm();
    let radius_mm = radius_mm * rm501_render::COMPARISON_ARC_RADIUS_FRACTION;
    let start = literal.a0_uncorrected.y.atan2(literal.a0_uncorrected.x);
    let middle =
        centre + (DVec2::from_angle(start + 0.5 * literal.delta_rad) * radius_mm).extend(0.0);
    let orange = count_near(&rgba, SCREEN_PX, &camera, middle, 3, is_orange);
    assert!(
        orange >= 10,
        "{orange} orange pixels at the middle of the literal Δ arc"
    );
    check_golden_sized("antiparallel_top", &rgba, SCREEN_PX);
}

/// The core's antiparallel situation on a real teachbox with the comparison on: from
/// θ = (0, 45, −10, 75, 0)° (the tool 110° up, leaning back towards the waist axis) +20 mm in y,
/// the main arm with the corrected Δ (≈ +5°) and the comparison arm with the task's literal Δ
/// (≈ −175°), both at rest, mapped as the page maps the snapshot.
fn antiparallel_situation_scene() -> SceneInput {
    let armed = situation(SituationName::Antiparallel);
    let teachbox = at_rest_after([
        Command::Situation(SituationName::Antiparallel),
        Command::SetComparison(true),
        Command::Jog {
            key: JogKey::Axis(armed.axis),
            sign: armed.sign,
        },
    ]);
    let scene = scene_input(&teachbox.snapshot());
    assert!(scene.comparison_arm().is_some(), "the arms stand apart");
    scene
}

/// The antiparallel situation seen square onto the arm's plane: the comparison arm (translucent
/// orange, the literal Δ) folded over beside the main arm (the corrected Δ), its orange a⁰ and
/// arc of ≈ −175° beside the small yellow one, and the inset from above.
#[test]
fn antiparallel_situation_shows_both_arms() {
    let size_px = (640, 430);
    let scene = antiparallel_situation_scene();
    let camera = OrbitCamera {
        target_mm: glam::Vec3::new(120.0, 0.0, 330.0),
        yaw_rad: (-78f32).to_radians(),
        pitch_rad: 14f32.to_radians(),
        distance_mm: 1550.0,
        ..perspective()
    };
    let rgba = render_sized(&scene, &camera, size_px);
    let (comparison, _) = scene.comparison_arm().expect("drawn");
    let frames = link_frames(&scene.geometry, &comparison);
    let forearm =
        frames
            .elbow
            .transform_point3(DVec3::new(0.5 * scene.geometry.forearm_mm, 0.0, 0.0));
    let orange = count_near(&rgba, size_px, &camera, forearm, 3, is_orange);
    assert!(
        orange >= 8,
        "{orange} orange pixels at the comparison's forearm"
    );
    check_golden_sized("antiparallel_situation", &rgba, size_px);
}
