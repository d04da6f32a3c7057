//! The browser's GPU: a wgpu instance, a surface on the page's canvas, adapter, device and queue,
//! chosen WebGPU-first with the WebGL2 fallback (feature `webgl`), and the surface configuration.
//!
//! Nothing here panics on what a browser may refuse: every failure is a [`GpuError`] with a
//! sentence for the page. wgpu's default uncaptured-error handler (which panics on the GL backend)
//! is replaced by one that logs to the console.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use wasm_bindgen::JsValue;
use web_sys::HtmlCanvasElement;

/// Which browser API draws the frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WebBackend {
    /// `navigator.gpu`.
    WebGpu,
    /// WebGL2 through wgpu's GL backend (ANGLE in Chromium).
    WebGl2,
}

impl WebBackend {
    /// The page edge's name of this backend.
    pub fn page(self) -> rm501_teachbox::page::Backend {
        match self {
            Self::WebGpu => rm501_teachbox::page::Backend::Webgpu,
            Self::WebGl2 => rm501_teachbox::page::Backend::Webgl2,
        }
    }

    /// The name the page sees: "webgpu" or "webgl2" (spelled once, by the page edge).
    pub fn name(self) -> &'static str {
        self.page().name()
    }
}

/// Why the GPU could not be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum GpuError {
    /// Neither WebGPU nor (in this bundle) WebGL2 can be used.
    NoBackend { webgl_compiled: bool },
    /// The browser has `navigator.gpu` but gave no adapter.
    NoAdapter { backend: WebBackend, detail: String },
    /// The canvas refused a context / surface.
    Surface { backend: WebBackend, detail: String },
    /// The adapter refused a device with the limits the renderer needs.
    Device { backend: WebBackend, detail: String },
    /// The surface offers no format or configuration for this adapter.
    Configuration { backend: WebBackend },
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoBackend {
                webgl_compiled: true,
            } => {
                write!(
                    f,
                    "this browser offers neither WebGPU nor WebGL2: the 3D view cannot start"
                )
            }
            Self::NoBackend {
                webgl_compiled: false,
            } => write!(
                f,
                "WebGPU is not available in this browser (no navigator.gpu adapter) and this bundle has no \
                 WebGL2 fallback: load the webgl bundle"
            ),
            Self::NoAdapter { backend, detail } => {
                write!(f, "no {} adapter: {detail}", backend.name())
            }
            Self::Surface { backend, detail } => {
                write!(
                    f,
                    "cannot draw into the canvas with {}: {detail}",
                    backend.name()
                )
            }
            Self::Device { backend, detail } => {
                write!(
                    f,
                    "the {} adapter refused a device: {detail}",
                    backend.name()
                )
            }
            Self::Configuration { backend } => {
                write!(
                    f,
                    "the canvas offers no surface configuration for the {} adapter",
                    backend.name()
                )
            }
        }
    }
}

impl std::error::Error for GpuError {}

impl From<GpuError> for JsValue {
    fn from(error: GpuError) -> Self {
        JsValue::from_str(&error.to_string())
    }
}

/// Instance, adapter, device and queue, plus a surface when one was made on a canvas.
pub struct GpuContext {
    /// The API in use.
    pub backend: WebBackend,
    /// Kept alive for the surface and adapter.
    pub instance: wgpu::Instance,
    /// The adapter the device came from.
    pub adapter: wgpu::Adapter,
    /// The device (limits: `downlevel_webgl2_defaults` with the adapter's resolution).
    pub device: wgpu::Device,
    /// The device's queue.
    pub queue: wgpu::Queue,
    /// The canvas surface (always `Some` from [`GpuContext::on_canvas`]).
    pub surface: Option<wgpu::Surface<'static>>,
    /// Set by the device-lost callback.
    pub lost: Arc<AtomicBool>,
    /// Uncaptured wgpu errors seen so far (each is logged to the console).
    pub error_count: Arc<AtomicU32>,
}

impl GpuContext {
    /// Sets up a GPU for `canvas` with the first usable backend of `backends`: WebGPU when the
    /// browser has an adapter and device for it, otherwise WebGL2 when the `webgl` feature is
    /// compiled in.
    ///
    /// The WebGPU adapter and device are requested *before* the canvas gets a context (a canvas
    /// keeps the first context type it hands out), so a WebGPU failure leaves the canvas free for
    /// the WebGL2 fallback here, or for the page's WebGL2 bundle after a rejection.
    ///
    /// # Errors
    /// A [`GpuError`] saying which step the browser refused.
    pub async fn on_canvas(
        canvas: &HtmlCanvasElement,
        backends: wgpu::Backends,
    ) -> Result<Self, GpuError> {
        // What `wgpu::util::new_instance_with_webgpu_detection` does, made explicit so the
        // chosen backend is known before the canvas is touched.
        let gl_allowed = cfg!(feature = "webgl") && backends.contains(wgpu::Backends::GL);
        let webgpu_error = if backends.contains(wgpu::Backends::BROWSER_WEBGPU)
            && wgpu::util::is_browser_webgpu_supported().await
        {
            match Self::webgpu_on_canvas(canvas).await {
                Ok(gpu) => return Ok(gpu),
                Err(error) if gl_allowed && !matches!(error, GpuError::Surface { .. }) => {
                    web_sys::console::warn_1(&JsValue::from_str(&format!(
                        "rm501: {error}; trying WebGL2"
                    )));
                    Some(error)
                }
                Err(error) => return Err(error),
            }
        } else {
            None
        };
        if gl_allowed {
            return Self::webgl2_on_canvas(canvas)
                .await
                .map_err(|error| match webgpu_error {
                    Some(first) => GpuError::Device {
                        backend: WebBackend::WebGl2,
                        detail: format!("{error} (after: {first})"),
                    },
                    None => error,
                });
        }
        Err(GpuError::NoBackend {
            webgl_compiled: cfg!(feature = "webgl"),
        })
    }

    async fn webgpu_on_canvas(canvas: &HtmlCanvasElement) -> Result<Self, GpuError> {
        let backend = WebBackend::WebGpu;
        let instance = instance_for(wgpu::Backends::BROWSER_WEBGPU);
        let adapter = instance
            .request_adapter(&adapter_options(None))
            .await
            .map_err(|e| GpuError::NoAdapter {
                backend,
                detail: e.to_string(),
            })?;
        let mut gpu = Self::finish(backend, instance, adapter, None).await?;
        // Only now does the canvas get its (WebGPU) context.
        let surface = gpu
            .instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| GpuError::Surface {
                backend,
                detail: e.to_string(),
            })?;
        gpu.surface = Some(surface);
        Ok(gpu)
    }

    async fn webgl2_on_canvas(canvas: &HtmlCanvasElement) -> Result<Self, GpuError> {
        let backend = WebBackend::WebGl2;
        let instance = instance_for(wgpu::Backends::GL);
        // The GL backend on the web only finds an adapter through a surface.
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| GpuError::Surface {
                backend,
                detail: e.to_string(),
            })?;
        let adapter = instance
            .request_adapter(&adapter_options(Some(&surface)))
            .await
            .map_err(|e| GpuError::NoAdapter {
                backend,
                detail: e.to_string(),
            })?;
        Self::finish(backend, instance, adapter, Some(surface)).await
    }

    async fn finish(
        backend: WebBackend,
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        surface: Option<wgpu::Surface<'static>>,
    ) -> Result<Self, GpuError> {
        // The renderer stays within WebGL2's limits, so these work on every adapter.
        let required_limits =
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("rm501 device"),
                required_features: wgpu::Features::empty(),
                required_limits,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device {
                backend,
                detail: e.to_string(),
            })?;
        let lost = Arc::new(AtomicBool::new(false));
        let lost_flag = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            lost_flag.store(true, Ordering::SeqCst);
            web_sys::console::warn_1(&JsValue::from_str(&format!(
                "rm501: GPU device lost ({reason:?}): {message}"
            )));
        });
        let error_count = Arc::new(AtomicU32::new(0));
        let counter = error_count.clone();
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            counter.fetch_add(1, Ordering::SeqCst);
            web_sys::console::error_1(&JsValue::from_str(&format!("rm501: wgpu error: {error}")));
        }));
        Ok(Self {
            backend,
            instance,
            adapter,
            device,
            queue,
            surface,
            lost,
            error_count,
        })
    }

    /// Whether the device-lost callback fired.
    pub fn is_lost(&self) -> bool {
        self.lost.load(Ordering::SeqCst)
    }
}

fn instance_for(backends: wgpu::Backends) -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    })
}

fn adapter_options<'a>(
    surface: Option<&'a wgpu::Surface<'static>>,
) -> wgpu::RequestAdapterOptions<'a, 'static> {
    wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: surface,
        ..Default::default()
    }
}

/// The surface configuration and the format frames are drawn in.
#[derive(Debug, Clone)]
pub struct SurfaceSetup {
    /// What `surface.configure` gets.
    pub config: wgpu::SurfaceConfiguration,
    /// The format of the view the renderer draws into (the surface's own format).
    pub render_format: wgpu::TextureFormat,
}

impl SurfaceSetup {
    /// Picks format, alpha mode and present mode for `size_px` (clamped to 1…`max_px`).
    ///
    /// An sRGB format when the surface offers one (WebGL2: `Rgba8UnormSrgb`), otherwise the
    /// surface's preferred format (WebGPU canvases: `Bgra8Unorm`/`Rgba8Unorm`), for which the
    /// renderer's shader encodes to sRGB itself: colours then match on both backends. An sRGB
    /// *view* of a WebGPU canvas texture (`view_formats`) was tried and shows up too dark in
    /// Chromium (the writes are not encoded), so it is not used.
    ///
    /// # Errors
    /// [`GpuError::Configuration`] when the surface offers nothing for this adapter.
    pub fn choose(
        gpu: &GpuContext,
        surface: &wgpu::Surface<'_>,
        size_px: (u32, u32),
    ) -> Result<Self, GpuError> {
        let (width, height) = clamp_size(size_px, gpu.device.limits().max_texture_dimension_2d);
        let caps = surface.get_capabilities(&gpu.adapter);
        let backend = gpu.backend;
        let format = *caps
            .formats
            .iter()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first())
            .ok_or(GpuError::Configuration { backend })?;
        let alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) {
            wgpu::CompositeAlphaMode::Opaque
        } else {
            *caps
                .alpha_modes
                .first()
                .ok_or(GpuError::Configuration { backend })?
        };
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width,
            height,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            view_formats: Vec::new(),
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        Ok(Self {
            config,
            render_format: format,
        })
    }

    /// Resizes the configuration (clamped to 1…`max_px`); returns whether the size changed.
    pub fn resize(&mut self, size_px: (u32, u32), max_px: u32) -> bool {
        let (width, height) = clamp_size(size_px, max_px);
        let changed = (width, height) != (self.config.width, self.config.height);
        self.config.width = width;
        self.config.height = height;
        changed
    }
}

/// `size_px` with each side clamped to 1…`max_px`.
pub fn clamp_size(size_px: (u32, u32), max_px: u32) -> (u32, u32) {
    let max_px = max_px.max(1);
    (size_px.0.clamp(1, max_px), size_px.1.clamp(1, max_px))
}
