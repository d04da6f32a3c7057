//! GPU side: pipelines, unit-mesh buffers, the per-frame instance buffer, MSAA and depth
//! targets, and the offscreen readback. Works with WebGPU, Vulkan and WebGL2 limits: uniform
//! buffers (one per view), vertex/instance buffers only, no storage buffers, no compute.
//!
//! A frame is one render pass, or two with the top-view inset ([`TopInset`]): the scene, then
//! (load, depth cleared, viewport in the corner) its frame line, background and the scene again
//! from the inset's camera. Within a pass: the grid, the opaque instances, the comparison arm
//! (depth, then colour), the ghost, the x-ray copies, and last the construction without depth
//! test in its stacking order.

use super::mesh::{MeshKind, MeshVertex, unit_mesh};
use super::scene::{Instance, Layer, LineVertex, SceneInstances, grid_lines, palette};
use super::{InsetView, OrbitCamera, RenderError, SceneInput, TopInset};
use bytemuck::{Pod, Zeroable};
use std::future::Future;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::task::{Context, Poll, Waker};
use wgpu::util::DeviceExt;

/// Depth buffer format (WebGPU guarantees it, WebGL2 has it).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// Colour format of [`render_offscreen_rgba`]'s target: bytes come back sRGB-encoded.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// MSAA sample count of [`render_offscreen_rgba`] (and the recommended one).
pub const DEFAULT_SAMPLE_COUNT: u32 = 4;
/// Direction towards the key light, world (front-right, high).
const LIGHT_DIR: [f32; 3] = [0.36, -0.48, 0.80];
/// Depth bias of the comparison arm (towards the eye, in depth units and per unit of slope): it
/// wins a tie with a main-arm surface it lies on instead of flickering.
const COMPARISON_DEPTH_BIAS: wgpu::DepthBiasState = wgpu::DepthBiasState {
    constant: -4,
    slope_scale: -1.0,
    clamp: 0.0,
};

/// The camera uniform, as the shader's `Camera` struct.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct CameraUniform {
    clip_from_world: [[f32; 4]; 4],
    light_dir: [f32; 4],
    /// x: 1 when the shader must sRGB-encode (non-sRGB target).
    params: [f32; 4],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// MSAA colour (when sampling) and depth attachments of one size.
struct FrameTargets {
    size_px: (u32, u32),
    msaa_color: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// A camera uniform buffer and its bind group (one per view: the main one and the inset's).
struct CameraBinding {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// How a pipeline treats colour and depth.
#[derive(Clone, Copy)]
struct PipelineSpec {
    label: &'static str,
    /// What it draws: instanced meshes, the grid's line list, screen-space triangles.
    kind: PipelineKind,
    /// Alpha blending (else replace).
    blended: bool,
    /// Write colour at all (the comparison's depth-only pass does not).
    color: bool,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    bias: wgpu::DepthBiasState,
}

#[derive(Clone, Copy, PartialEq)]
enum PipelineKind {
    Mesh,
    Line,
    Screen,
}

/// Draws [`SceneInput`]s into a colour target of a fixed format.
pub struct Renderer {
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    comparison_depth_pipeline: wgpu::RenderPipeline,
    comparison_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    xray_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    screen_pipeline: wgpu::RenderPipeline,
    main_camera: CameraBinding,
    inset_camera: CameraBinding,
    meshes: Vec<GpuMesh>,
    grid_vertices: wgpu::Buffer,
    grid_vertex_count: u32,
    /// The inset's frame line (first 6 vertices) and background (next 6), clip space.
    inset_backdrop: wgpu::Buffer,
    instance_buffer: wgpu::Buffer,
    instance_capacity: usize,
    targets: Option<FrameTargets>,
    scene: SceneInstances,
    packed: Vec<Instance>,
    inset: Option<TopInset>,
}

impl Renderer {
    /// Creates pipelines and static buffers for targets of `color_format` with `sample_count`
    /// samples (1 = no MSAA; any other value means 4×, the count WebGPU and WebGL2 guarantee).
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let sample_count = if sample_count <= 1 {
            1
        } else {
            DEFAULT_SAMPLE_COUNT
        };
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rm501 scene shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let camera_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("rm501 camera layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<CameraUniform>() as u64),
                },
                count: None,
            }],
        });
        let camera_binding = |label: &str| {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size_of::<CameraUniform>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: &camera_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            });
            CameraBinding { buffer, bind_group }
        };
        let (main_camera, inset_camera) = (
            camera_binding("rm501 camera"),
            camera_binding("rm501 inset camera"),
        );
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rm501 layout"),
            bind_group_layouts: &[Some(&camera_layout)],
            immediate_size: 0,
        });

        let mesh_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attributes = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4
        ];
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<Instance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attributes,
            }),
        ];
        let line_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &line_attributes,
        })];

        let pipeline = |spec: PipelineSpec| {
            let (vs, fs, buffers): (_, _, &[Option<wgpu::VertexBufferLayout>]) = match spec.kind {
                PipelineKind::Mesh => ("vs_mesh", "fs_mesh", &mesh_buffers),
                PipelineKind::Line => ("vs_line", "fs_line", &line_buffers),
                PipelineKind::Screen => ("vs_screen", "fs_line", &line_buffers),
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: if spec.kind == PipelineKind::Line {
                        wgpu::PrimitiveTopology::LineList
                    } else {
                        wgpu::PrimitiveTopology::TriangleList
                    },
                    cull_mode: (spec.kind == PipelineKind::Mesh).then_some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(spec.depth_write),
                    depth_compare: Some(spec.depth_compare),
                    stencil: Default::default(),
                    bias: spec.bias,
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: color_format,
                        blend: Some(if spec.blended {
                            wgpu::BlendState::ALPHA_BLENDING
                        } else {
                            wgpu::BlendState::REPLACE
                        }),
                        write_mask: if spec.color {
                            wgpu::ColorWrites::ALL
                        } else {
                            wgpu::ColorWrites::empty()
                        },
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        use wgpu::CompareFunction::{Always, Less, LessEqual};
        let opaque = PipelineSpec {
            label: "rm501 opaque meshes",
            kind: PipelineKind::Mesh,
            blended: false,
            color: true,
            depth_write: true,
            depth_compare: Less,
            bias: Default::default(),
        };
        // Translucent: no depth writes.
        let blended = PipelineSpec {
            blended: true,
            depth_write: false,
            ..opaque
        };
        let mesh_pipeline = pipeline(opaque);
        let comparison_depth_pipeline = pipeline(PipelineSpec {
            label: "rm501 comparison depth",
            color: false,
            bias: COMPARISON_DEPTH_BIAS,
            ..opaque
        });
        let comparison_pipeline = pipeline(PipelineSpec {
            label: "rm501 comparison",
            depth_compare: LessEqual,
            bias: COMPARISON_DEPTH_BIAS,
            ..blended
        });
        let ghost_pipeline = pipeline(PipelineSpec {
            label: "rm501 ghost meshes",
            ..blended
        });
        // No depth test: the x-ray copies and the construction's translucent wedge.
        let xray_pipeline = pipeline(PipelineSpec {
            label: "rm501 x-ray meshes",
            depth_compare: Always,
            ..blended
        });
        let overlay_pipeline = pipeline(PipelineSpec {
            label: "rm501 construction",
            depth_write: false,
            depth_compare: Always,
            ..opaque
        });
        let line_pipeline = pipeline(PipelineSpec {
            label: "rm501 grid lines",
            kind: PipelineKind::Line,
            ..opaque
        });
        let screen_pipeline = pipeline(PipelineSpec {
            label: "rm501 inset frame",
            kind: PipelineKind::Screen,
            depth_write: false,
            depth_compare: Always,
            ..opaque
        });

        let meshes = MeshKind::ALL
            .iter()
            .map(|&kind| {
                let data = unit_mesh(kind);
                GpuMesh {
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("rm501 mesh vertices"),
                        contents: bytemuck::cast_slice(&data.vertices),
                        usage: wgpu::BufferUsages::VERTEX,
                    }),
                    indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("rm501 mesh indices"),
                        contents: bytemuck::cast_slice(&padded_indices(&data.indices)),
                        usage: wgpu::BufferUsages::INDEX,
                    }),
                    index_count: data.indices.len() as u32,
                }
            })
            .collect();
        let grid = grid_lines();
        let grid_vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("rm501 grid"),
            contents: bytemuck::cast_slice(&grid),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let inset_backdrop = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("rm501 inset frame"),
            contents: bytemuck::cast_slice(&inset_backdrop_vertices()),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let instance_capacity = 1024;
        let instance_buffer = create_instance_buffer(device, instance_capacity);
        Self {
            color_format,
            sample_count,
            mesh_pipeline,
            comparison_depth_pipeline,
            comparison_pipeline,
            ghost_pipeline,
            xray_pipeline,
            overlay_pipeline,
            line_pipeline,
            screen_pipeline,
            main_camera,
            inset_camera,
            meshes,
            grid_vertices,
            grid_vertex_count: grid.len() as u32,
            inset_backdrop,
            instance_buffer,
            instance_capacity,
            targets: None,
            scene: SceneInstances::default(),
            packed: Vec::new(),
            inset: Some(TopInset::default()),
        }
    }

    /// Whether frames get the top-view inset of the Δ construction (on by default): `None`
    /// switches it off.
    pub fn set_inset(&mut self, inset: Option<TopInset>) {
        self.inset = inset;
    }

    /// The inset this renderer draws for `scene` seen by `camera` in a frame of `size_px` (for
    /// an HTML caption of the inset, say): `None` when it draws none.
    pub fn inset_view(
        &self,
        scene: &SceneInput,
        camera: &OrbitCamera,
        size_px: (u32, u32),
    ) -> Option<InsetView> {
        self.inset
            .and_then(|inset| inset.view(scene, camera, size_px))
    }

    /// The colour format this renderer draws into.
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    /// The MSAA sample count in use (1 or 4).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Encode and submit one frame into `target` (a view of a single-sample texture of
    /// [`Self::color_format`] and exactly `size_px` physical pixels). An empty size draws
    /// nothing; a size beyond the device's texture limit draws nothing either (size the
    /// canvas within `device.limits().max_texture_dimension_2d`).
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::TextureView,
        size_px: (u32, u32),
        scene: &SceneInput,
        camera: &OrbitCamera,
    ) {
        let max_px = device.limits().max_texture_dimension_2d;
        if size_px.0 == 0 || size_px.1 == 0 || size_px.0 > max_px || size_px.1 > max_px {
            return;
        }
        self.ensure_targets(device, size_px);
        let Some(targets) = &self.targets else { return };

        // CPU part of the frame: instances for this scene, packed layer by layer in drawing order.
        self.scene.build(scene);
        self.packed.clear();
        let mut draws: Vec<Draw> = Vec::with_capacity(24);
        for layer in Layer::ALL {
            for (mesh_index, list) in self.scene.layer(layer).iter().enumerate() {
                if list.is_empty() {
                    continue;
                }
                let start = self.packed.len() as u64;
                self.packed.extend_from_slice(list);
                draws.push(Draw {
                    layer,
                    mesh_index,
                    instances: start..self.packed.len() as u64,
                });
            }
        }
        if self.packed.len() > self.instance_capacity {
            self.instance_capacity = self.packed.len().next_power_of_two();
            self.instance_buffer = create_instance_buffer(device, self.instance_capacity);
        }
        if !self.packed.is_empty() {
            queue.write_buffer(&self.instance_buffer, 0, bytemuck::cast_slice(&self.packed));
        }
        let encode_srgb = if self.color_format.is_srgb() {
            0.0
        } else {
            1.0
        };
        let uniform = |camera: &OrbitCamera, aspect: f32| CameraUniform {
            clip_from_world: camera.view_proj(aspect).to_cols_array_2d(),
            light_dir: glam::Vec3::from(LIGHT_DIR)
                .normalize()
                .extend(0.0)
                .to_array(),
            params: [encode_srgb, 0.0, 0.0, 0.0],
        };
        let aspect = size_px.0 as f32 / size_px.1 as f32;
        queue.write_buffer(
            &self.main_camera.buffer,
            0,
            bytemuck::bytes_of(&uniform(camera, aspect)),
        );
        let inset = self.inset_view(scene, camera, size_px);
        if let Some(inset) = &inset {
            queue.write_buffer(
                &self.inset_camera.buffer,
                0,
                bytemuck::bytes_of(&uniform(&inset.camera, 1.0)),
            );
        }

        let background = palette::BACKGROUND.map(|c| {
            let c = f64::from(c);
            if self.color_format.is_srgb() {
                srgb_to_linear(c)
            } else {
                c
            }
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("rm501 frame"),
        });
        // The MSAA target resolves into `target` at the end of the frame's last pass.
        let pass_targets = |last: bool| match &targets.msaa_color {
            Some(msaa) => (msaa, last.then_some(target)),
            None => (target, None),
        };
        {
            let (view, resolve_target) = pass_targets(inset.is_none());
            let mut pass = begin_pass(
                &mut encoder,
                "rm501 scene",
                view,
                resolve_target,
                &targets.depth,
                wgpu::LoadOp::Clear(wgpu::Color {
                    r: background[0],
                    g: background[1],
                    b: background[2],
                    a: 1.0,
                }),
            );
            self.encode_scene(&mut pass, &draws, &self.main_camera.bind_group);
        }
        if let Some(inset) = &inset {
            let (view, resolve_target) = pass_targets(true);
            let mut pass = begin_pass(
                &mut encoder,
                "rm501 inset",
                view,
                resolve_target,
                &targets.depth,
                wgpu::LoadOp::Load,
            );
            let [x, y, width, height] = inset.rect_px;
            let border = inset.border_px;
            pass.set_bind_group(0, &self.inset_camera.bind_group, &[]);
            pass.set_pipeline(&self.screen_pipeline);
            pass.set_vertex_buffer(0, self.inset_backdrop.slice(..));
            pass.set_viewport(
                (x - border) as f32,
                (y - border) as f32,
                (width + 2 * border) as f32,
                (height + 2 * border) as f32,
                0.0,
                1.0,
            );
            pass.draw(0..6, 0..1);
            pass.set_viewport(x as f32, y as f32, width as f32, height as f32, 0.0, 1.0);
            pass.set_scissor_rect(x, y, width, height);
            pass.draw(6..12, 0..1);
            self.encode_scene(&mut pass, &draws, &self.inset_camera.bind_group);
        }
        queue.submit([encoder.finish()]);
    }

    /// The draws of one view: the grid, then every layer in drawing order with its pipeline(s).
    fn encode_scene(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &[Draw],
        camera: &wgpu::BindGroup,
    ) {
        pass.set_bind_group(0, camera, &[]);
        pass.set_pipeline(&self.line_pipeline);
        pass.set_vertex_buffer(0, self.grid_vertices.slice(..));
        pass.draw(0..self.grid_vertex_count, 0..1);

        let stride = size_of::<Instance>() as u64;
        let mut start = 0;
        while start < draws.len() {
            let layer = draws[start].layer;
            let end = start
                + draws[start..]
                    .iter()
                    .take_while(|draw| draw.layer == layer)
                    .count();
            let pipelines: &[&wgpu::RenderPipeline] = match layer {
                Layer::Opaque => &[&self.mesh_pipeline],
                Layer::Comparison => &[&self.comparison_depth_pipeline, &self.comparison_pipeline],
                Layer::Ghost => &[&self.ghost_pipeline],
                Layer::Xray => &[&self.xray_pipeline],
                Layer::Annotation(level) if level.is_translucent() => &[&self.xray_pipeline],
                Layer::Annotation(_) => &[&self.overlay_pipeline],
            };
            for pipeline in pipelines {
                pass.set_pipeline(pipeline);
                for draw in &draws[start..end] {
                    let mesh = &self.meshes[draw.mesh_index];
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    // Offsetting the buffer (instead of first_instance) works on WebGL2 too.
                    let range = &draw.instances;
                    pass.set_vertex_buffer(
                        1,
                        self.instance_buffer
                            .slice(range.start * stride..range.end * stride),
                    );
                    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
                    pass.draw_indexed(0..mesh.index_count, 0, 0..(range.end - range.start) as u32);
                }
            }
            start = end;
        }
    }

    /// Builds the instances of `scene` without touching the GPU (the CPU part of [`Self::render`]);
    /// returns their number. For benchmarks and tests.
    pub fn build_instances(&mut self, scene: &SceneInput) -> usize {
        self.scene.build(scene);
        self.scene.len()
    }

    /// (Re)creates MSAA colour and depth textures when the size changes.
    fn ensure_targets(&mut self, device: &wgpu::Device, size_px: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size_px == size_px) {
            return;
        }
        let size = wgpu::Extent3d {
            width: size_px.0,
            height: size_px.1,
            depth_or_array_layers: 1,
        };
        let attachment = |label: &str, format: wgpu::TextureFormat| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa_color =
            (self.sample_count > 1).then(|| attachment("rm501 msaa colour", self.color_format));
        let depth = attachment("rm501 depth", DEPTH_FORMAT);
        self.targets = Some(FrameTargets {
            size_px,
            msaa_color,
            depth,
        });
    }
}

/// One instanced draw: a layer's instances of one mesh, a range of the packed instance buffer.
struct Draw {
    layer: Layer,
    mesh_index: usize,
    instances: std::ops::Range<u64>,
}

/// A render pass into `view` (resolving into `resolve_target` when given) that loads or clears
/// the colour as `load` says, always clears the depth, and keeps the colour for a next pass.
fn begin_pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    resolve_target: Option<&wgpu::TextureView>,
    depth: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The inset's frame line (a quad over the whole viewport it is drawn in) and its background
/// (the same quad, drawn in the inner viewport), clip space.
fn inset_backdrop_vertices() -> Vec<LineVertex> {
    let quad = [
        (-1.0, -1.0),
        (1.0, -1.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (1.0, 1.0),
        (-1.0, 1.0),
    ];
    [palette::INSET_BORDER, palette::INSET_BACKGROUND]
        .iter()
        .flat_map(|rgb| {
            quad.iter().map(move |&(x, y)| LineVertex {
                position: [x, y, 0.0],
                color: [rgb[0], rgb[1], rgb[2], 1.0],
            })
        })
        .collect()
}

/// Index data padded to a multiple of 4 bytes (wgpu's copy alignment).
fn padded_indices(indices: &[u16]) -> Vec<u16> {
    let mut padded = indices.to_vec();
    if padded.len() % 2 == 1 {
        padded.push(0);
    }
    padded
}

fn create_instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("rm501 instances"),
        size: (capacity * size_of::<Instance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Bytes per pixel of [`OFFSCREEN_FORMAT`].
const BYTES_PER_PIXEL: u32 = 4;

/// Offscreen render → tightly packed RGBA8 rows (sRGB, top row first), for tests on native
/// and wasm. Creates its own [`Renderer`] with [`OFFSCREEN_FORMAT`] and 4× MSAA.
///
/// Natively the readback blocks in `device.poll`. In the browser it never blocks: it awaits
/// the WebGPU mapping promise, or (WebGL2, feature `web`) polls once per event-loop turn; so
/// await it from an async context (`wasm_bindgen_futures::spawn_local`, an async
/// `wasm_bindgen_test`).
///
/// # Errors
/// [`RenderError::EmptyViewport`], [`RenderError::TooLarge`], [`RenderError::NotRgba8`] (the
/// method on a renderer of another format), [`RenderError::Gpu`] for a validation error,
/// [`RenderError::Readback`] when mapping the buffer fails.
pub async fn render_offscreen_rgba(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    size_px: (u32, u32),
    scene: &SceneInput,
    camera: &OrbitCamera,
) -> Result<Vec<u8>, RenderError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let mut renderer = Renderer::new(device, OFFSCREEN_FORMAT, DEFAULT_SAMPLE_COUNT);
    let result = renderer
        .render_offscreen_rgba(device, queue, size_px, scene, camera)
        .await;
    if let Some(error) = scope.pop().await {
        return Err(RenderError::Gpu(error.to_string()));
    }
    result
}

impl Renderer {
    /// Like the free [`render_offscreen_rgba`], reusing this renderer, whose colour format must
    /// be `Rgba8UnormSrgb` ([`OFFSCREEN_FORMAT`]) or `Rgba8Unorm` (both give sRGB bytes).
    ///
    /// # Errors
    /// As [`render_offscreen_rgba`].
    pub async fn render_offscreen_rgba(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size_px: (u32, u32),
        scene: &SceneInput,
        camera: &OrbitCamera,
    ) -> Result<Vec<u8>, RenderError> {
        let (width, height) = size_px;
        if !matches!(
            self.color_format,
            wgpu::TextureFormat::Rgba8UnormSrgb | wgpu::TextureFormat::Rgba8Unorm
        ) {
            return Err(RenderError::NotRgba8(self.color_format));
        }
        if width == 0 || height == 0 {
            return Err(RenderError::EmptyViewport { width, height });
        }
        let max_px = device.limits().max_texture_dimension_2d;
        if width > max_px || height > max_px {
            return Err(RenderError::TooLarge {
                width,
                height,
                max_px,
            });
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("rm501 offscreen"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.color_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        self.render(device, queue, &view, size_px, scene, camera);

        let unpadded_row = width * BYTES_PER_PIXEL;
        let padded_row = unpadded_row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("rm501 readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("rm501 readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            size,
        );
        queue.submit([encoder.finish()]);

        let mapped = MapFuture::default();
        let slot = mapped.slot.clone();
        readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |result| {
                MapFuture::complete(&slot, result)
            });
        wait_for_map(device, mapped).await?;

        let mut rgba = Vec::with_capacity((unpadded_row * height) as usize);
        {
            let bytes = readback
                .slice(..)
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for row in bytes.chunks_exact(padded_row as usize) {
                rgba.extend_from_slice(&row[..unpadded_row as usize]);
            }
        }
        readback.unmap();
        Ok(rgba)
    }
}

/// Natively: block in `device.poll` (it runs the mapping callback), then the future is ready.
#[cfg(not(target_arch = "wasm32"))]
async fn wait_for_map(device: &wgpu::Device, mapped: MapFuture) -> Result<(), RenderError> {
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    mapped
        .await
        .map_err(|e| RenderError::Readback(e.to_string()))
}

/// Most macrotask turns [`wait_for_map`] waits in the browser before giving up (about 20 s).
#[cfg(target_arch = "wasm32")]
const MAX_MAP_WAIT_TURNS: u32 = 5_000;

/// In the browser: poll without blocking and yield a macrotask (`setTimeout(0)`)
/// between polls. WebGPU resolves the mapping promise by itself; WebGL2 (wgpu-core) only sees
/// its fence signalled after the page returns to the event loop, and only a poll maps.
#[cfg(target_arch = "wasm32")]
async fn wait_for_map(device: &wgpu::Device, mapped: MapFuture) -> Result<(), RenderError> {
    for _ in 0..MAX_MAP_WAIT_TURNS {
        let _ = device.poll(wgpu::PollType::Poll);
        if mapped.is_complete() {
            return mapped
                .await
                .map_err(|e| RenderError::Readback(e.to_string()));
        }
        yield_to_event_loop().await?;
    }
    Err(RenderError::Readback(format!(
        "the frame was not mapped after {MAX_MAP_WAIT_TURNS} event-loop turns"
    )))
}

/// One macrotask turn: awaits `new Promise(r => setTimeout(r, 0))` (window or worker global).
#[cfg(target_arch = "wasm32")]
async fn yield_to_event_loop() -> Result<(), RenderError> {
    use wasm_bindgen::{JsCast, JsValue};
    let set_timeout = js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("setTimeout"))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .ok_or_else(|| RenderError::Readback("no setTimeout in this JavaScript global".into()))?;
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let _ = set_timeout.call2(&JsValue::NULL, &resolve, &JsValue::from_f64(0.0));
    });
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .map(|_| ())
        .map_err(|_| RenderError::Readback("setTimeout promise rejected".into()))
}

/// Shared state of a buffer-mapping callback and the future awaiting it.
#[derive(Default)]
struct MapSlot {
    result: Option<Result<(), wgpu::BufferAsyncError>>,
    waker: Option<Waker>,
}

/// A oneshot future for `map_async` that works natively (already complete after
/// `device.poll`) and in the browser (woken by the WebGPU promise's callback).
#[derive(Default)]
struct MapFuture {
    slot: Arc<Mutex<MapSlot>>,
}

impl MapFuture {
    /// True once the callback has delivered its result.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn is_complete(&self) -> bool {
        self.slot
            .lock()
            .map(|slot| slot.result.is_some())
            .unwrap_or(true)
    }

    fn complete(slot: &Mutex<MapSlot>, result: Result<(), wgpu::BufferAsyncError>) {
        let waker = match slot.lock() {
            Ok(mut slot) => {
                slot.result = Some(result);
                slot.waker.take()
            }
            Err(_) => None,
        };
        if let Some(waker) = waker {
            waker.wake();
        }
    }
}

impl Future for MapFuture {
    type Output = Result<(), wgpu::BufferAsyncError>;

    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Self::Output> {
        let Ok(mut slot) = self.slot.lock() else {
            return Poll::Ready(Err(wgpu::BufferAsyncError));
        };
        match slot.result.take() {
            Some(result) => Poll::Ready(result),
            None => {
                slot.waker = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    }
}
