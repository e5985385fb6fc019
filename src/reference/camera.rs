//! The camera's rays from its definition, with no view or projection matrix: an eye orbiting
//! the target, up +Y, a vertical field of view, the image's aspect ratio and pixel centres at
//! +0.5. The GPU builds matrices from the same definition; building the rays a second way is
//! what lets a wrong field of view, aspect or eye on the GPU side show as a different image.

use glam::DVec3;

use crate::scene::Camera;

/// The eye: `distance` from the target; yaw = pitch = 0 puts it on the target's +Z side
/// (looking down −Z), yaw turns it about +Y from +Z towards +X, pitch raises it towards +Y.
pub fn eye(camera: &Camera) -> DVec3 {
    let (yaw, pitch) = (camera.yaw.to_radians(), camera.pitch.to_radians());
    let horizontal = camera.distance * pitch.cos();
    DVec3::from(camera.target)
        + DVec3::new(horizontal * yaw.sin(), camera.distance * pitch.sin(), horizontal * yaw.cos())
}

/// Rays through image points of a `width × height` image.
#[derive(Debug, Clone)]
pub struct Rays {
    pub eye: DVec3,
    /// Unit vectors of the camera's frame: towards the target, image right, image up.
    pub forward: DVec3,
    pub right: DVec3,
    pub up: DVec3,
    /// Half the image's extent at unit depth: vertically `tan(fov_y / 2)`, horizontally that
    /// times the aspect ratio `width / height`.
    half_height: f64,
    half_width: f64,
    width: f64,
    height: f64,
    pub near: f64,
    pub far: f64,
}

impl Rays {
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let eye = eye(camera);
        let forward = (DVec3::from(camera.target) - eye).normalize_or_zero();
        // Pitch is limited to ±89°, so forward is never parallel to +Y.
        let right = forward.cross(DVec3::Y).normalize_or_zero();
        let up = right.cross(forward);
        let half_height = (camera.fov_y.to_radians() / 2.0).tan();
        let (width, height) = (f64::from(width), f64::from(height));
        Self {
            eye,
            forward,
            right,
            up,
            half_height,
            half_width: half_height * width / height,
            width,
            height,
            near: camera.near,
            far: camera.far,
        }
    }

    /// The unit direction from the eye through image point (px, py), in pixels from the
    /// top-left corner (pixel (x, y) has its centre at (x + 0.5, y + 0.5)).
    pub fn direction(&self, px: f64, py: f64) -> DVec3 {
        let sx = (2.0 * px / self.width - 1.0) * self.half_width;
        let sy = (1.0 - 2.0 * py / self.height) * self.half_height;
        (self.forward + sx * self.right + sy * self.up).normalize_or_zero()
    }

    /// Distance of `p` in front of the eye along the view axis: the rasteriser keeps what
    /// lies between the near and far planes.
    pub fn depth(&self, p: DVec3) -> f64 {
        (p - self.eye).dot(self.forward)
    }

    pub fn visible(&self, p: DVec3) -> bool {
        (self.near..=self.far).contains(&self.depth(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_camera_rays() {
        let rays = Rays::new(&Camera::default(), 640, 480);
        assert_eq!(rays.eye, DVec3::new(0.0, 0.0, 3.0));
        // The image centre looks straight at the target.
        assert!((rays.direction(320.0, 240.0) - DVec3::NEG_Z).length() < 1e-15);
        // The top edge's centre is fov_y / 2 above the axis; the right edge's centre
        // atan(aspect · tan(fov_y / 2)) to the right.
        let top = rays.direction(320.0, 0.0);
        assert!((top.y.atan2(-top.z) - 22.5_f64.to_radians()).abs() < 1e-14);
        let side = rays.direction(640.0, 240.0);
        let expect = (4.0 / 3.0 * 22.5_f64.to_radians().tan()).atan();
        assert!((side.x.atan2(-side.z) - expect).abs() < 1e-14);
        let c = Camera { yaw: 90.0, ..Camera::default() };
        assert!((eye(&c) - DVec3::new(3.0, 0.0, 0.0)).length() < 1e-14);
    }
}
