//! The renderer's offscreen path in the browser: WebGPU (and WebGL2 with feature `webgl`), async
//! readback through the buffer-mapping promise. Runs under `wasm-bindgen-test-runner` in headless
//! Chromium with WebGPU enabled (see `webdriver.json`). It lives in the web crate because WebGL2
//! needs a canvas, and the renderer crate has no DOM.
#![cfg(target_arch = "wasm32")]
use glam::DVec3;
use rm501_render::{OrbitCamera, SceneInput, palette, render_offscreen_rgba};
use rm501_teachbox::kinematics::{Geometry, Joints};
use wasm_bindgen_test::wasm_bindgen_test;

/// Every browser backend compiled in (WebGPU always, WebGL2 with `wgpu/webgl`) renders
/// the home pose and reads it back.
#[wasm_bindgen_test]
async fn offscreen_render_reads_back_in_the_browser() {
    let compiled = wgpu::Instance::enabled_backend_features();
    let mut tested = 0;
    for backends in [wgpu::Backends::BROWSER_WEBGPU, wgpu::Backends::GL] {
        if compiled.contains(backends) {
            render_home_and_check(backends).await;
            tested += 1;
        }
    }
    assert!(tested > 0, "no browser backend compiled in");
}

async fn render_home_and_check(backends: wgpu::Backends) {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let surface = (backends == wgpu::Backends::GL).then(|| {
        use wasm_bindgen::JsCast;
        let canvas: web_sys::HtmlCanvasElement = web_sys::window()
            .and_then(|window| window.document())
            .and_then(|document| document.create_element("canvas").ok())
            .and_then(|element| element.dyn_into().ok())
            .expect("a canvas element");
        instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .expect("a WebGL2 surface")
    });
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: surface.as_ref(),
            ..Default::default()
        })
        .await
        .unwrap_or_else(|e| {
            panic!("no {backends:?} adapter ({e}): run in Chromium with --enable-unsafe-webgpu")
        });
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("render wasm test"),
            required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                .using_resolution(adapter.limits()),
            ..Default::default()
        })
        .await
        .expect("device with WebGL2 limits");
    let joints = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 0.0]).expect("finite");
    let scene = SceneInput::new(Geometry::default(), joints);
    let camera = OrbitCamera::default();
    let size_px = (128, 96);
    let rgba = render_offscreen_rgba(&device, &queue, size_px, &scene, &camera)
        .await
        .expect("offscreen render");
    assert_eq!(rgba.len(), 128 * 96 * 4);
    let background = palette::BACKGROUND.map(|c| (c * 255.0).round() as i32);
    let is_background = |p: &[u8]| {
        p.iter()
            .zip(background)
            .all(|(&a, b)| (i32::from(a) - b).abs() <= 3)
    };
    let drawn = rgba.chunks_exact(4).filter(|p| !is_background(p)).count();
    assert!(
        drawn > rgba.len() / 4 / 5,
        "{backends:?}: only {drawn} pixels differ from the background"
    );
    // The cream upper arm is where the camera says it is.
    let frames = rm501_teachbox::kinematics::link_frames(&scene.geometry, &scene.joints);
    let arm_mm =
        frames
            .shoulder
            .transform_point3(DVec3::new(0.5 * scene.geometry.upper_arm_mm, 0.0, 0.0));
    let at = camera
        .project_to_px(arm_mm, size_px)
        .expect("in front of the camera");
    let i = ((at.y.round() as usize) * 128 + at.x.round() as usize) * 4;
    let [r, g, b] = [rgba[i], rgba[i + 1], rgba[i + 2]].map(i32::from);
    assert!(
        r > 120 && r - b > 10,
        "{backends:?}: upper arm pixel at {at} is ({r}, {g}, {b}), not cream"
    );
}
