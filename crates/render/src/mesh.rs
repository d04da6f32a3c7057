//! The unit meshes every shape of the scene is an instance of: box, cylinder, cone, sphere.
//! Counter-clockwise front faces seen from outside, per-face (box) or smooth normals.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// Segments around the cylinder and cone axes.
const ROUND_SEGMENTS: u16 = 24;
/// Sphere: rings from pole to pole, segments around.
const SPHERE_RINGS: u16 = 10;
const SPHERE_SEGMENTS: u16 = 16;

/// One mesh vertex, in the mesh's unit space.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position.
    pub position: [f32; 3],
    /// Unit outward normal.
    pub normal: [f32; 3],
}

/// Which unit mesh an instance uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// Centred cube of edge 1 (−0.5 … 0.5 on every axis).
    Box,
    /// Radius 1 around z, from z = 0 to z = 1, with caps.
    Cylinder,
    /// Base of radius 1 at z = 0, apex at z = 1.
    Cone,
    /// Radius 1 around the origin.
    Sphere,
}

impl MeshKind {
    /// Every kind, in the order the renderer stores and draws them.
    pub const ALL: [MeshKind; 4] = [
        MeshKind::Box,
        MeshKind::Cylinder,
        MeshKind::Cone,
        MeshKind::Sphere,
    ];

    /// Position in [`MeshKind::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Vertices and triangle indices of one unit mesh.
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u16>,
}

impl MeshData {
    fn push(&mut self, position: Vec3, normal: Vec3) -> u16 {
        let index = self.vertices.len() as u16;
        self.vertices.push(MeshVertex {
            position: position.to_array(),
            normal: normal.to_array(),
        });
        index
    }

    fn triangle(&mut self, a: u16, b: u16, c: u16) {
        self.indices.extend_from_slice(&[a, b, c]);
    }
}

/// The unit mesh of a kind.
pub fn unit_mesh(kind: MeshKind) -> MeshData {
    match kind {
        MeshKind::Box => unit_box(),
        MeshKind::Cylinder => unit_cylinder(),
        MeshKind::Cone => unit_cone(),
        MeshKind::Sphere => unit_sphere(),
    }
}

fn unit_box() -> MeshData {
    let mut mesh = MeshData::default();
    // (normal, u, v) with u × v = normal, so (−u−v, u−v, u+v, −u+v) runs counter-clockwise.
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ];
    for (normal, u, v) in faces {
        let centre = normal * 0.5;
        let (u, v) = (u * 0.5, v * 0.5);
        let first = mesh.push(centre - u - v, normal);
        mesh.push(centre + u - v, normal);
        mesh.push(centre + u + v, normal);
        mesh.push(centre - u + v, normal);
        mesh.triangle(first, first + 1, first + 2);
        mesh.triangle(first, first + 2, first + 3);
    }
    mesh
}

fn ring(i: u16) -> (f32, f32) {
    let angle = TAU * f32::from(i) / f32::from(ROUND_SEGMENTS);
    (angle.cos(), angle.sin())
}

/// A flat disc of radius 1 at height `z`, facing +z (`up`) or −z.
fn disc(mesh: &mut MeshData, z: f32, up: bool) {
    let normal = if up { Vec3::Z } else { Vec3::NEG_Z };
    let centre = mesh.push(Vec3::new(0.0, 0.0, z), normal);
    let first = centre + 1;
    for i in 0..ROUND_SEGMENTS {
        let (c, s) = ring(i);
        mesh.push(Vec3::new(c, s, z), normal);
    }
    for i in 0..ROUND_SEGMENTS {
        let (a, b) = (first + i, first + (i + 1) % ROUND_SEGMENTS);
        if up {
            mesh.triangle(centre, a, b)
        } else {
            mesh.triangle(centre, b, a)
        }
    }
}

fn unit_cylinder() -> MeshData {
    let mut mesh = MeshData::default();
    for i in 0..=ROUND_SEGMENTS {
        let (c, s) = ring(i);
        let normal = Vec3::new(c, s, 0.0);
        mesh.push(Vec3::new(c, s, 0.0), normal);
        mesh.push(Vec3::new(c, s, 1.0), normal);
    }
    for i in 0..ROUND_SEGMENTS {
        let (bottom, top) = (2 * i, 2 * i + 1);
        let (next_bottom, next_top) = (bottom + 2, top + 2);
        mesh.triangle(bottom, next_bottom, next_top);
        mesh.triangle(bottom, next_top, top);
    }
    disc(&mut mesh, 0.0, false);
    disc(&mut mesh, 1.0, true);
    mesh
}

fn unit_cone() -> MeshData {
    let mut mesh = MeshData::default();
    for i in 0..ROUND_SEGMENTS {
        let (c0, s0) = ring(i);
        let (c1, s1) = ring(i + 1);
        let mid = TAU * (f32::from(i) + 0.5) / f32::from(ROUND_SEGMENTS);
        let normal_at = |c: f32, s: f32| Vec3::new(c, s, 1.0).normalize();
        let a = mesh.push(Vec3::new(c0, s0, 0.0), normal_at(c0, s0));
        let b = mesh.push(Vec3::new(c1, s1, 0.0), normal_at(c1, s1));
        let apex = mesh.push(Vec3::Z, normal_at(mid.cos(), mid.sin()));
        mesh.triangle(a, b, apex);
    }
    disc(&mut mesh, 0.0, false);
    mesh
}

fn unit_sphere() -> MeshData {
    let mut mesh = MeshData::default();
    let columns = SPHERE_SEGMENTS + 1;
    for ring_index in 0..=SPHERE_RINGS {
        let polar = PI * f32::from(ring_index) / f32::from(SPHERE_RINGS);
        for segment in 0..=SPHERE_SEGMENTS {
            let azimuth = TAU * f32::from(segment) / f32::from(SPHERE_SEGMENTS);
            let p = Vec3::new(
                polar.sin() * azimuth.cos(),
                polar.sin() * azimuth.sin(),
                polar.cos(),
            );
            mesh.push(p, p);
        }
    }
    for ring_index in 0..SPHERE_RINGS {
        for segment in 0..SPHERE_SEGMENTS {
            let upper = ring_index * columns + segment;
            let lower = upper + columns;
            mesh.triangle(lower, lower + 1, upper + 1);
            mesh.triangle(lower, upper + 1, upper);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    /// Every triangle faces outwards: its winding normal points away from the mesh centre.
    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn triangles_wind_counter_clockwise_seen_from_outside() {
        for kind in MeshKind::ALL {
            let mesh = unit_mesh(kind);
            let centre = match kind {
                MeshKind::Box | MeshKind::Sphere => Vec3::ZERO,
                MeshKind::Cylinder => Vec3::new(0.0, 0.0, 0.5),
                MeshKind::Cone => Vec3::new(0.0, 0.0, 0.25),
            };
            for tri in mesh.indices.chunks_exact(3) {
                let [a, b, c] =
                    [0, 1, 2].map(|k| Vec3::from(mesh.vertices[usize::from(tri[k])].position));
                let winding = (b - a).cross(c - a);
                if winding.length() < 1e-7 {
                    continue; // degenerate sliver at a sphere pole
                }
                let outward = (a + b + c) / 3.0 - centre;
                assert!(
                    winding.dot(outward) > 0.0,
                    "{kind:?}: triangle {tri:?} faces inwards"
                );
            }
        }
    }
}
