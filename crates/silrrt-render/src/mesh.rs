//! Triangle meshes built on the CPU: every layer (obstacles, lines, discs,
//! ellipses) becomes coloured triangles, so one simple shader draws it all.

use super::palette::{Rgba, linear};
use glam::{Mat3, Quat, Vec2, Vec3};

/// One vertex: position, normal (zero for unlit geometry) and linear colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World position.
    pub pos: [f32; 3],
    /// Unit normal for lit geometry; zero for flat colour.
    pub normal: [f32; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// Which pass a triangle goes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Depth-tested (3D solids and tree lines); in 2D everything is painted
    /// in order and this layer is simply drawn first.
    Scene,
    /// Drawn over everything (the path and markers in 3D).
    Overlay,
}

/// Triangles (non-indexed) for the scene and overlay layers.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Depth-tested triangles.
    pub scene: Vec<Vertex>,
    /// Always-on-top triangles.
    pub overlay: Vec<Vertex>,
}

impl Mesh {
    fn out(&mut self, layer: Layer) -> &mut Vec<Vertex> {
        match layer {
            Layer::Scene => &mut self.scene,
            Layer::Overlay => &mut self.overlay,
        }
    }

    /// One flat triangle.
    pub fn triangle(&mut self, layer: Layer, p: [Vec3; 3], color: Rgba) {
        let c = linear(color);
        self.out(layer).extend(p.iter().map(|v| Vertex {
            pos: v.to_array(),
            normal: [0.0; 3],
            color: c,
        }));
    }

    /// A flat convex polygon, as a fan.
    pub fn convex(&mut self, layer: Layer, pts: &[Vec3], color: Rgba) {
        for i in 1..pts.len().saturating_sub(1) {
            self.triangle(layer, [pts[0], pts[i], pts[i + 1]], color);
        }
    }

    /// A 2D segment of width `w` (world units) in the plane z = 0.
    pub fn line2(&mut self, a: Vec2, b: Vec2, w: f32, color: Rgba) {
        let d = b - a;
        let len = d.length();
        if len <= f32::EPSILON {
            return;
        }
        let n = Vec2::new(-d.y, d.x) / len * (w * 0.5);
        let q = [a + n, b + n, b - n, a - n].map(|p| p.extend(0.0));
        self.convex(Layer::Scene, &q, color);
    }

    /// A 2D polyline of width `w`, with round joins (discs at the vertices).
    pub fn polyline2(&mut self, pts: &[Vec2], w: f32, color: Rgba) {
        for s in pts.windows(2) {
            self.line2(s[0], s[1], w, color);
        }
        if w > 0.0 {
            for p in pts.iter().skip(1).take(pts.len().saturating_sub(2)) {
                self.disc2(*p, w * 0.5, color);
            }
        }
    }

    /// A filled disc in the plane z = 0.
    pub fn disc2(&mut self, c: Vec2, r: f32, color: Rgba) {
        self.ellipse2(c, Vec2::splat(r), color);
    }

    /// A filled axis-aligned ellipse with half axes `h`.
    pub fn ellipse2(&mut self, c: Vec2, h: Vec2, color: Rgba) {
        let pts: Vec<Vec3> = circle(CURVE_SEGMENTS)
            .map(|u| (c + u * h).extend(0.0))
            .collect();
        self.convex(Layer::Scene, &pts, color);
    }

    /// The outline of an axis-aligned ellipse, `w` wide.
    pub fn ellipse_ring2(&mut self, c: Vec2, h: Vec2, w: f32, color: Rgba) {
        let mut pts: Vec<Vec2> = circle(CURVE_SEGMENTS).map(|u| c + u * h).collect();
        if let Some(first) = pts.first().copied() {
            pts.push(first);
        }
        self.polyline2(&pts, w, color);
    }

    /// A filled convex polygon given by its corners, in z = 0.
    pub fn convex2(&mut self, corners: &[Vec2], color: Rgba) {
        let corners: Vec<Vec3> = corners.iter().map(|p| p.extend(0.0)).collect();
        self.convex(Layer::Scene, &corners, color);
    }

    /// The closed outline of a polygon, `w` wide.
    pub fn outline2(&mut self, corners: &[Vec2], w: f32, color: Rgba) {
        let mut pts = corners.to_vec();
        if let Some(first) = corners.first() {
            pts.push(*first);
        }
        self.polyline2(&pts, w, color);
    }

    /// A lit cuboid: centre, half extents, rotation.
    pub fn cuboid(&mut self, c: Vec3, h: Vec3, rot: Quat, color: Rgba) {
        let col = linear(color);
        let m = Mat3::from_quat(rot);
        // Each face: normal axis and the two in-plane axes.
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                let (u_axis, v_axis) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut u = Vec3::ZERO;
                u[u_axis] = h[u_axis];
                let mut v = Vec3::ZERO;
                v[v_axis] = h[v_axis] * sign;
                let centre = n * h[axis];
                let corners = [
                    centre - u - v,
                    centre + u - v,
                    centre + u + v,
                    centre - u + v,
                ];
                let wn = (m * n).to_array();
                let world = corners.map(|p| c + m * p);
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    self.scene.extend(tri.iter().map(|&i| Vertex {
                        pos: world[i].to_array(),
                        normal: wn,
                        color: col,
                    }));
                }
            }
        }
    }

    /// A lit UV sphere.
    pub fn sphere(&mut self, c: Vec3, r: f32, color: Rgba) {
        let col = linear(color);
        let (rings, segs) = (16, 24);
        let at = |i: usize, j: usize| {
            let th = std::f32::consts::PI * i as f32 / rings as f32;
            let ph = std::f32::consts::TAU * j as f32 / segs as f32;
            Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
        };
        for i in 0..rings {
            for j in 0..segs {
                let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    self.scene.extend(tri.iter().map(|&k| Vertex {
                        pos: (c + q[k] * r).to_array(),
                        normal: q[k].to_array(),
                        color: col,
                    }));
                }
            }
        }
    }

    /// A 3D segment as a quad facing the eye, `w` wide.
    pub fn line3(&mut self, layer: Layer, a: Vec3, b: Vec3, w: f32, eye: Vec3, color: Rgba) {
        let d = b - a;
        let to_eye = eye - (a + b) * 0.5;
        let side = d.cross(to_eye);
        if side.length_squared() <= f32::EPSILON * f32::EPSILON {
            return;
        }
        let n = side.normalize() * (w * 0.5);
        self.convex(layer, &[a + n, b + n, b - n, a - n], color);
    }

    /// A 3D polyline of eye-facing quads.
    pub fn polyline3(&mut self, layer: Layer, pts: &[Vec3], w: f32, eye: Vec3, color: Rgba) {
        for s in pts.windows(2) {
            self.line3(layer, s[0], s[1], w, eye, color);
        }
    }

    /// An ellipse in 3D with half axes `u` and `v` (vectors), drawn as a ring.
    pub fn ellipse_ring3(
        &mut self,
        layer: Layer,
        c: Vec3,
        axes: (Vec3, Vec3),
        w: f32,
        eye: Vec3,
        color: Rgba,
    ) {
        let (u, v) = axes;
        let mut pts: Vec<Vec3> = circle(CURVE_SEGMENTS)
            .map(|k| c + u * k.x + v * k.y)
            .collect();
        if let Some(first) = pts.first().copied() {
            pts.push(first);
        }
        self.polyline3(layer, &pts, w, eye, color);
    }

    /// A square dot facing the eye (nodes, samples), `size` across.
    pub fn dot3(&mut self, layer: Layer, c: Vec3, size: f32, eye: Vec3, color: Rgba) {
        let f = (eye - c).normalize_or_zero();
        let up = if f.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
        let r = f.cross(up).normalize_or_zero() * (size * 0.5);
        let u = r.cross(f).normalize_or_zero() * (size * 0.5);
        self.convex(layer, &[c - r - u, c + r - u, c + r + u, c - r + u], color);
    }
}

/// Unit circle points, counter-clockwise.
fn circle(n: usize) -> impl Iterator<Item = Vec2> {
    (0..n).map(move |i| {
        let a = std::f32::consts::TAU * i as f32 / n as f32;
        Vec2::new(a.cos(), a.sin())
    })
}

/// Segments of a full circle or ellipse: smooth at the sizes we draw.
const CURVE_SEGMENTS: usize = 40;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_normals_point_outwards() {
        let mut m = Mesh::default();
        let c = Vec3::new(1.0, 2.0, 3.0);
        m.cuboid(
            c,
            Vec3::new(1.0, 2.0, 0.5),
            Quat::from_rotation_z(0.3),
            [0; 4],
        );
        assert_eq!(m.scene.len(), 36);
        for v in &m.scene {
            let p = Vec3::from_array(v.pos) - c;
            assert!(p.dot(Vec3::from_array(v.normal)) > 0.0);
        }
    }

    #[test]
    fn lines_have_their_width() {
        let mut m = Mesh::default();
        m.line2(Vec2::ZERO, Vec2::new(4.0, 0.0), 0.5, [0; 4]);
        let ys: Vec<f32> = m.scene.iter().map(|v| v.pos[1]).collect();
        assert!(ys.iter().all(|y| (y.abs() - 0.25).abs() < 1e-6));
        // Degenerate segments add nothing.
        let n = m.scene.len();
        m.line2(Vec2::ONE, Vec2::ONE, 0.5, [0; 4]);
        assert_eq!(m.scene.len(), n);
    }
}
