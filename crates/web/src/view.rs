//! The GPU view on the page's canvas and its recovery: device, surface, renderer; a lost device
//! (WebGPU) or context (WebGL2) is noticed in `frame()` and the view is re-created
//! asynchronously on the same canvas and backend while the teachbox keeps running.

use crate::context_loss::{self, ContextLossWatch};
use crate::gpu::{GpuContext, GpuError, SurfaceSetup, WebBackend, clamp_size};
use crate::recovery::{RECOVERY_ATTEMPTS_MAX, RECOVERY_RETRY_MS, RecoveryBudget};
use rm501_render::{InsetView, OrbitCamera, Renderer, SceneInput, TopInset};
use std::sync::atomic::Ordering;
use web_sys::HtmlCanvasElement;

/// How long `loseDeviceForTest` keeps a WebGL2 context lost, milliseconds.
const SIMULATED_CONTEXT_LOSS_MS: i32 = 100;

/// What the renderer draws into: the GPU, its canvas surface and configuration, the renderer.
pub struct View {
    gpu: GpuContext,
    surface: wgpu::Surface<'static>,
    setup: SurfaceSetup,
    renderer: Renderer,
    /// The scene and camera of the frame on the canvas; `None` after a (re)configuration. A
    /// frame with the same ones draws nothing: the canvas keeps its picture, and an arm at rest
    /// costs no GPU time (the browser's other canvases and tabs share the GPU process).
    on_canvas: Option<(SceneInput, OrbitCamera)>,
}

impl View {
    /// Device, surface (configured for `size_px`) and renderer on `canvas`.
    ///
    /// # Errors
    /// When no backend of `backends` gives a device and a usable surface.
    pub async fn create(
        canvas: &HtmlCanvasElement,
        backends: wgpu::Backends,
        size_px: (u32, u32),
    ) -> Result<Self, GpuError> {
        let mut gpu = GpuContext::on_canvas(canvas, backends).await?;
        let backend = gpu.backend;
        let surface = gpu
            .surface
            .take()
            .ok_or(GpuError::Configuration { backend })?;
        let setup = SurfaceSetup::choose(&gpu, &surface, size_px)?;
        surface.configure(&gpu.device, &setup.config);
        let renderer = Renderer::new(
            &gpu.device,
            setup.render_format,
            rm501_render::DEFAULT_SAMPLE_COUNT,
        );
        Ok(Self {
            gpu,
            surface,
            setup,
            renderer,
            on_canvas: None,
        })
    }

    /// The surface format and the (sRGB) format the renderer draws in.
    pub fn formats(&self) -> (wgpu::TextureFormat, wgpu::TextureFormat) {
        (self.setup.config.format, self.setup.render_format)
    }

    fn max_texture_px(&self) -> u32 {
        self.gpu.device.limits().max_texture_dimension_2d
    }

    /// Draws one frame into the canvas unless it already shows `scene` from `camera`.
    fn draw(&mut self, scene: &SceneInput, camera: &OrbitCamera) -> Drawn {
        use wgpu::CurrentSurfaceTexture as Current;
        if self
            .on_canvas
            .as_ref()
            .is_some_and(|(s, c)| s == scene && c == camera)
        {
            return Drawn::Unchanged;
        }
        let (frame, suboptimal) = match self.surface.get_current_texture() {
            Current::Success(frame) => (frame, false),
            Current::Suboptimal(frame) => (frame, true),
            Current::Timeout | Current::Occluded | Current::Validation => return Drawn::Skipped,
            Current::Outdated | Current::Lost => {
                self.configure();
                return Drawn::Skipped;
            }
        };
        let target = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.setup.render_format),
            ..Default::default()
        });
        let size_px = (frame.texture.width(), frame.texture.height());
        self.renderer.render(
            &self.gpu.device,
            &self.gpu.queue,
            &target,
            size_px,
            scene,
            camera,
        );
        self.gpu.queue.present(frame);
        self.on_canvas = Some((scene.clone(), *camera));
        if suboptimal {
            self.configure();
        }
        Drawn::Yes
    }

    /// Configures the surface anew (size, a lost or outdated surface): the next frame draws.
    fn configure(&mut self) {
        self.surface.configure(&self.gpu.device, &self.setup.config);
        self.on_canvas = None;
    }
}

/// What [`View::draw`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drawn {
    /// A new picture is on the canvas.
    Yes,
    /// The scene and camera are those of the picture on the canvas: nothing to draw.
    Unchanged,
    /// The surface gave no texture this frame (timeout, occluded, reconfigured).
    Skipped,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Recovery {
    /// The view works (or was never lost).
    Idle,
    /// A re-creation is on its way.
    Running,
    /// The last re-creation failed; try again at this `performance.now()` time.
    RetryAt(f64),
    /// The WebGL2 context is lost: wait for the browser's `webglcontextrestored`.
    WaitForContext,
    /// Too many failed attempts in a row ([`RecoveryBudget`]): no more tries.
    GaveUp,
}

/// What a frame did with the GPU.
pub struct FrameOutcome {
    /// A view was in place and tried to draw.
    pub had_view: bool,
    /// A frame was drawn into the canvas.
    pub drawn: bool,
    /// The canvas already showed this scene and camera: nothing was drawn, nothing skipped.
    pub unchanged: bool,
    /// A re-creation should start now (the caller spawns [`GpuView::create_view`]).
    pub start_recovery: bool,
}

/// The canvas, its backend and the view on it (if any), with the recovery state.
pub struct GpuView {
    canvas: HtmlCanvasElement,
    backend: WebBackend,
    view: Option<View>,
    recovery: Recovery,
    recoveries: u32,
    budget: RecoveryBudget,
    /// WebGL2 only: the canvas' context-loss events.
    context_loss: Option<ContextLossWatch>,
    /// The canvas' drawing-buffer size, physical pixels (clamped to the device limit).
    size_px: (u32, u32),
    max_texture_px: u32,
    /// The top-view inset the renderer draws (`None`: off).
    inset: Option<TopInset>,
}

impl GpuView {
    /// Creates the first view on `canvas` (WebGPU, else WebGL2 when allowed and compiled in).
    ///
    /// # Errors
    /// When no backend gives a device and surface.
    pub async fn create(
        canvas: HtmlCanvasElement,
        backends: wgpu::Backends,
    ) -> Result<Self, GpuError> {
        let size_px = (canvas.width().max(1), canvas.height().max(1));
        let mut view = View::create(&canvas, backends, size_px).await?;
        let backend = view.gpu.backend;
        // The inset is a second render pass that loads the multisampled target again: cheap on
        // WebGPU, but on WebGL2 (SwiftShader) it took the frame from under 8 ms to ~190 ms
        // (`frame_cpu_time_on_webgl2`), so WebGL2 goes without it (the wheel still zooms
        // toward the TCP).
        let inset = (backend == WebBackend::WebGpu).then(TopInset::default);
        view.renderer.set_inset(inset);
        let size_px = (view.setup.config.width, view.setup.config.height);
        let max_texture_px = view.max_texture_px();
        let context_loss = match backend {
            WebBackend::WebGl2 => ContextLossWatch::on(&canvas),
            WebBackend::WebGpu => None,
        };
        Ok(Self {
            canvas,
            backend,
            view: Some(view),
            recovery: Recovery::Idle,
            recoveries: 0,
            budget: RecoveryBudget::default(),
            context_loss,
            size_px,
            max_texture_px,
            inset,
        })
    }

    pub fn backend(&self) -> WebBackend {
        self.backend
    }

    /// The drawing-buffer size, physical pixels.
    pub fn size_px(&self) -> (u32, u32) {
        self.size_px
    }

    pub fn recoveries(&self) -> u32 {
        self.recoveries
    }

    /// The view in place right now (none during a recovery).
    pub fn view(&self) -> Option<&View> {
        self.view.as_ref()
    }

    /// The device or context is lost and the view not yet re-created.
    pub fn is_lost(&self) -> bool {
        self.view.is_none()
    }

    /// Draws `scene` if a view exists; otherwise says whether a recovery is due at `now_ms`.
    pub fn frame(&mut self, scene: &SceneInput, camera: &OrbitCamera, now_ms: f64) -> FrameOutcome {
        let context_lost = self
            .context_loss
            .as_ref()
            .is_some_and(ContextLossWatch::is_lost);
        if self.view.is_some() && context_lost {
            self.view = None;
            self.recovery = self.after_loss(Recovery::WaitForContext, now_ms);
        } else if self.view.as_ref().is_some_and(|v| v.gpu.is_lost()) {
            self.view = None;
            self.recovery = self.after_loss(Recovery::Idle, now_ms);
        }
        if let Some(view) = &mut self.view {
            self.budget.view_working(now_ms);
            // wgpu-core backends (WebGL2) run callbacks and notice a destroyed device here;
            // on WebGPU this is a no-op.
            let _ = view.gpu.device.poll(wgpu::PollType::Poll);
            let drawn = view.draw(scene, camera);
            return FrameOutcome {
                had_view: true,
                drawn: drawn == Drawn::Yes,
                unchanged: drawn == Drawn::Unchanged,
                start_recovery: false,
            };
        }
        let due = match self.recovery {
            Recovery::Idle => true,
            Recovery::Running | Recovery::GaveUp => false,
            Recovery::RetryAt(at_ms) => now_ms >= at_ms,
            Recovery::WaitForContext => self
                .context_loss
                .as_ref()
                .is_none_or(ContextLossWatch::is_restored),
        };
        if due {
            if let Some(watch) = &self.context_loss {
                watch.reset();
            }
            self.recovery = Recovery::Running;
        }
        FrameOutcome {
            had_view: false,
            drawn: false,
            unchanged: false,
            start_recovery: due,
        }
    }

    /// Sets the drawing-buffer size (physical pixels, clamped to 1…the device's largest texture).
    pub fn resize(&mut self, width_px: f64, height_px: f64) {
        let side = |v: f64| {
            if v.is_finite() {
                v.round().clamp(1.0, f64::from(u32::MAX)) as u32
            } else {
                1
            }
        };
        let size_px = clamp_size((side(width_px), side(height_px)), self.max_texture_px);
        if size_px == self.size_px {
            return;
        }
        self.size_px = size_px;
        self.canvas.set_width(size_px.0);
        self.canvas.set_height(size_px.1);
        if let Some(view) = &mut self.view {
            let max_px = view.max_texture_px();
            view.setup.resize(size_px, max_px);
            view.configure();
        }
    }

    /// What a re-creation needs: the same canvas, backend and size.
    pub fn recovery_request(&self) -> (HtmlCanvasElement, wgpu::Backends, (u32, u32)) {
        // A canvas keeps its context type: WebGPU stays WebGPU, WebGL2 stays WebGL2.
        let backends = match self.backend {
            WebBackend::WebGpu => wgpu::Backends::BROWSER_WEBGPU,
            WebBackend::WebGl2 => wgpu::Backends::GL,
        };
        (self.canvas.clone(), backends, self.size_px)
    }

    /// Takes the result of a re-creation: the new view, or a retry later.
    pub fn recovered(&mut self, result: Result<View, GpuError>, now_ms: f64) {
        match result {
            Ok(mut view) => {
                self.max_texture_px = view.max_texture_px();
                view.renderer.set_inset(self.inset);
                self.view = Some(view);
                self.recovery = Recovery::Idle;
                self.recoveries += 1;
                self.budget.recreated(now_ms);
                web_sys::console::info_1(&"rm501: GPU re-created after a device loss".into());
            }
            Err(error) => {
                let retry = self.budget.failed();
                self.recovery = if retry {
                    Recovery::RetryAt(now_ms + RECOVERY_RETRY_MS)
                } else {
                    Recovery::GaveUp
                };
                web_sys::console::error_1(
                    &format!(
                        "rm501: GPU re-creation failed ({} of {RECOVERY_ATTEMPTS_MAX} in a row{}): {error}",
                        self.budget.failed_in_a_row(),
                        if retry { "" } else { "; giving up" }
                    )
                    .into(),
                );
            }
        }
    }

    /// Loses the GPU as a browser would (tests): WebGPU destroys the device; WebGL2 loses the
    /// context and restores it 100 ms later. `Err` says why nothing was lost.
    /// The loss is the test's, not the GPU's: it does not count toward giving up.
    pub fn lose_for_test(&mut self) -> Result<(), &'static str> {
        match (self.backend, &self.view) {
            (_, None) => Err("no GPU to lose: a recovery is under way"),
            (WebBackend::WebGpu, Some(view)) => {
                view.gpu.device.destroy();
                self.budget.expect_test_loss();
                Ok(())
            }
            (WebBackend::WebGl2, Some(_)) => {
                if context_loss::simulate_loss(&self.canvas, SIMULATED_CONTEXT_LOSS_MS) {
                    self.budget.expect_test_loss();
                    Ok(())
                } else {
                    Err("WEBGL_lose_context is not available")
                }
            }
        }
    }

    /// The recovery stopped after [`RECOVERY_ATTEMPTS_MAX`] failed attempts in a row: the view
    /// stays empty until the page is reloaded.
    pub fn gave_up(&self) -> bool {
        self.budget.gave_up()
    }

    /// What follows a loss noticed at `now_ms`: `next`, unless the budget is spent.
    fn after_loss(&mut self, next: Recovery, now_ms: f64) -> Recovery {
        if self.budget.lost(now_ms) {
            next
        } else {
            web_sys::console::error_1(
                &format!(
                    "rm501: the GPU was lost again within seconds of its re-creation, {RECOVERY_ATTEMPTS_MAX} times in a row; giving up"
                )
                .into(),
            );
            Recovery::GaveUp
        }
    }

    /// Switches the top-view inset of the Δ construction on or off (on by default; see
    /// [`rm501_render::TopInset`]). Kept across a GPU re-creation.
    pub fn set_inset(&mut self, on: bool) {
        self.inset = on.then(TopInset::default);
        if let Some(view) = &mut self.view {
            view.renderer.set_inset(self.inset);
            view.on_canvas = None;
        }
    }

    /// The inset drawn for `scene` and `camera` (its rectangle in the canvas' physical pixels
    /// and its camera), for the page's caption and compass; `None` when there is none.
    pub fn inset_view(&self, scene: &SceneInput, camera: &OrbitCamera) -> Option<InsetView> {
        self.inset
            .and_then(|inset| inset.view(scene, camera, self.size_px))
    }

    /// Uncaptured wgpu errors of the present device.
    pub fn gpu_error_count(&self) -> u32 {
        self.view
            .as_ref()
            .map_or(0, |v| v.gpu.error_count.load(Ordering::SeqCst))
    }
}
