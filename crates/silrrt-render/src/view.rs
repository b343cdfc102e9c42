//! Cameras: a 2D view that fits the workspace bounds into the frame, and an
//! orbit camera for 3D.

use glam::camera::rh::proj::directx;
use glam::camera::rh::view::look_at_mat4;
use glam::{Mat4, Vec2, Vec3};
use silrrt_core::geometry::obstacle::Bounds;

/// Fraction of the workspace's larger side left as margin around it.
const MARGIN: f32 = 0.04;

/// An orthographic view of the 2D workspace, letterboxed to the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View2 {
    /// World coordinates of the frame's lower-left corner.
    pub min: Vec2,
    /// World coordinates of the frame's upper-right corner.
    pub max: Vec2,
    /// Frame size in pixels.
    pub size_px: [u32; 2],
}

impl View2 {
    /// The view that shows all of `bounds` with a margin, in a frame of `size_px`.
    pub fn fit(bounds: &Bounds, size_px: [u32; 2]) -> Self {
        let lo = Vec2::new(bounds.min[0] as f32, bounds.min[1] as f32);
        let hi = Vec2::new(bounds.max[0] as f32, bounds.max[1] as f32);
        let centre = (lo + hi) * 0.5;
        let ext = (hi - lo) * (1.0 + 2.0 * MARGIN);
        let aspect = size_px[0].max(1) as f32 / size_px[1].max(1) as f32;
        // Grow whichever side is short for the frame's aspect ratio.
        let half = if ext.x / ext.y > aspect {
            Vec2::new(ext.x, ext.x / aspect) * 0.5
        } else {
            Vec2::new(ext.y * aspect, ext.y) * 0.5
        };
        View2 {
            min: centre - half,
            max: centre + half,
            size_px,
        }
    }

    /// The same view zoomed by `pz.zoom` (2 shows half the width) about
    /// its centre moved by `pz.pan` world units.
    pub fn pan_zoom(&self, pz: PanZoom) -> Self {
        let zoom = if pz.zoom.is_finite() && pz.zoom > 0.0 {
            pz.zoom
        } else {
            1.0
        };
        let centre = (self.min + self.max) * 0.5 + Vec2::from(pz.pan);
        let half = (self.max - self.min) * 0.5 / zoom;
        View2 {
            min: centre - half,
            max: centre + half,
            size_px: self.size_px,
        }
    }

    /// The world point shown at pixel position `px` (x right, y down,
    /// fractional pixels allowed).
    pub fn world_of(&self, px: [f32; 2]) -> Vec2 {
        let u = Vec2::new(
            px[0] / self.size_px[0].max(1) as f32,
            1.0 - px[1] / self.size_px[1].max(1) as f32,
        );
        self.min + u * (self.max - self.min)
    }

    /// The fractional pixel position of world point `p` (inverse of [`world_of`](Self::world_of)).
    pub fn px_of(&self, p: Vec2) -> [f32; 2] {
        let u = (p - self.min) / (self.max - self.min);
        [
            u.x * self.size_px[0] as f32,
            (1.0 - u.y) * self.size_px[1] as f32,
        ]
    }

    /// World units per pixel.
    pub fn world_per_px(&self) -> f32 {
        (self.max.x - self.min.x) / self.size_px[0].max(1) as f32
    }

    /// Clip space from world space.
    pub fn clip_from_world(&self) -> Mat4 {
        directx::orthographic(self.min.x, self.max.x, self.min.y, self.max.y, -1.0, 1.0)
    }

    /// The pixel (column, row from the top) that shows world point `p`.
    pub fn pixel_of(&self, p: Vec2) -> (u32, u32) {
        let u = (p - self.min) / (self.max - self.min);
        let x = (u.x * self.size_px[0] as f32).floor();
        let y = ((1.0 - u.y) * self.size_px[1] as f32).floor();
        (
            x.clamp(0.0, self.size_px[0].saturating_sub(1) as f32) as u32,
            y.clamp(0.0, self.size_px[1].saturating_sub(1) as f32) as u32,
        )
    }
}

/// Pan and zoom of the 2D view, on top of the fit to the bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PanZoom {
    /// Zoom factor (1: the whole workspace).
    pub zoom: f32,
    /// Offset of the view's centre, world units.
    pub pan: [f32; 2],
}

impl Default for PanZoom {
    fn default() -> Self {
        PanZoom {
            zoom: 1.0,
            pan: [0.0, 0.0],
        }
    }
}

/// A camera orbiting the workspace's centre, Z up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Angle about Z, radians.
    pub yaw: f32,
    /// Elevation above the XY plane, radians.
    pub pitch: f32,
    /// Distance as a multiple of the workspace's diagonal.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        OrbitCamera {
            yaw: -0.9,
            pitch: 0.55,
            distance: 1.35,
            fov_y: 40f32.to_radians(),
        }
    }
}

/// An orbit camera placed for particular bounds and frame size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View3 {
    /// Eye position.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// Clip from world.
    pub clip_from_world: Mat4,
    /// World units per pixel at the target's distance.
    pub world_per_px: f32,
    /// Frame size in pixels.
    pub size_px: [u32; 2],
}

impl View3 {
    /// Places `cam` around `bounds`.
    pub fn new(cam: &OrbitCamera, bounds: &Bounds, size_px: [u32; 2]) -> Self {
        let lo = Vec3::new(
            bounds.min[0] as f32,
            bounds.min[1] as f32,
            bounds.min[2] as f32,
        );
        let hi = Vec3::new(
            bounds.max[0] as f32,
            bounds.max[1] as f32,
            bounds.max[2] as f32,
        );
        let target = (lo + hi) * 0.5;
        let dist = (hi - lo).length() * cam.distance.max(0.1);
        let (sp, cp) = cam.pitch.sin_cos();
        let (sy, cy) = cam.yaw.sin_cos();
        let eye = target + Vec3::new(cp * cy, cp * sy, sp) * dist;
        let aspect = size_px[0].max(1) as f32 / size_px[1].max(1) as f32;
        let near = dist * 0.02;
        let far = dist * 4.0;
        let clip_from_world =
            directx::perspective(cam.fov_y, aspect, near, far) * look_at_mat4(eye, target, Vec3::Z);
        let world_per_px = 2.0 * dist * (cam.fov_y * 0.5).tan() / size_px[1].max(1) as f32;
        View3 {
            eye,
            target,
            clip_from_world,
            world_per_px,
            size_px,
        }
    }

    /// The fractional pixel position (x right, y down) of world point `p`,
    /// if it is in front of the camera (it may lie outside the frame).
    pub fn px_of(&self, p: Vec3) -> Option<[f32; 2]> {
        let c = self.clip_from_world * p.extend(1.0);
        if c.w <= 0.0 {
            return None;
        }
        let ndc = c.truncate() / c.w;
        Some([
            (ndc.x + 1.0) * 0.5 * self.size_px[0] as f32,
            (1.0 - ndc.y) * 0.5 * self.size_px[1] as f32,
        ])
    }

    /// The point where the ray through pixel position `px` meets the
    /// horizontal plane at height `z`, if it does in front of the camera.
    pub fn on_plane_z(&self, px: [f32; 2], z: f32) -> Option<Vec3> {
        let ndc_x = px[0] / self.size_px[0].max(1) as f32 * 2.0 - 1.0;
        let ndc_y = 1.0 - px[1] / self.size_px[1].max(1) as f32 * 2.0;
        let world_from_clip = self.clip_from_world.inverse();
        let near = world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        let dir = far - near;
        if dir.z.abs() < 1e-9 {
            return None;
        }
        let t = (z - near.z) / dir.z;
        (t > 0.0).then(|| near + dir * t)
    }

    /// The pixel that shows world point `p`, if it is in front of the camera.
    pub fn pixel_of(&self, p: Vec3) -> Option<(u32, u32)> {
        let c = self.clip_from_world * p.extend(1.0);
        if c.w <= 0.0 {
            return None;
        }
        let ndc = c.truncate() / c.w;
        if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 {
            return None;
        }
        let x = ((ndc.x + 1.0) * 0.5 * self.size_px[0] as f32) as u32;
        let y = ((1.0 - ndc.y) * 0.5 * self.size_px[1] as f32) as u32;
        Some((
            x.min(self.size_px[0].saturating_sub(1)),
            y.min(self.size_px[1].saturating_sub(1)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_3d_pixel_unprojects_onto_its_plane() {
        let b = Bounds::cube(3, 0.0, 32.0);
        let v = View3::new(&OrbitCamera::default(), &b, [640, 480]);
        for p in [Vec3::new(16.0, 16.0, 16.0), Vec3::new(5.0, 27.0, 3.0)] {
            let px = v.px_of(p).unwrap();
            let back = v.on_plane_z(px, p.z).unwrap();
            assert!((back - p).length() < 1e-2, "{p} -> {px:?} -> {back}");
        }
    }

    #[test]
    fn pan_zoom_and_pixel_mapping_round_trip() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let v = View2::fit(&b, [400, 300]).pan_zoom(PanZoom {
            zoom: 2.0,
            pan: [3.0, -1.0],
        });
        let centre = (v.min + v.max) * 0.5;
        assert!((centre - Vec2::new(19.0, 15.0)).length() < 1e-4);
        let p = Vec2::new(17.5, 12.25);
        let back = v.world_of(v.px_of(p));
        assert!((back - p).length() < 1e-4);
        let unzoomed = View2::fit(&b, [400, 300]);
        assert!((v.world_per_px() * 2.0 - unzoomed.world_per_px()).abs() < 1e-6);
    }

    #[test]
    fn fit_keeps_the_bounds_in_view_and_square_pixels() {
        let b = Bounds::new(&[0.0, 0.0], &[40.0, 20.0]);
        let v = View2::fit(&b, [300, 300]);
        assert!(v.min.x < 0.0 && v.max.x > 40.0 && v.min.y < 0.0 && v.max.y > 20.0);
        let px_x = (v.max.x - v.min.x) / 300.0;
        let px_y = (v.max.y - v.min.y) / 300.0;
        assert!((px_x - px_y).abs() < 1e-5);
        assert_eq!(v.pixel_of(Vec2::new(20.0, 10.0)), (150, 150));
    }

    #[test]
    fn orbit_camera_sees_the_centre_in_the_middle() {
        let b = Bounds::new(&[0.0, 0.0, 0.0], &[20.0, 20.0, 20.0]);
        let v = View3::new(&OrbitCamera::default(), &b, [200, 100]);
        let (x, y) = v.pixel_of(Vec3::splat(10.0)).unwrap();
        assert!((x as i32 - 100).abs() <= 1 && (y as i32 - 50).abs() <= 1);
    }
}
