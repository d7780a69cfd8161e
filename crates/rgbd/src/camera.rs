//! The camera: pinhole intrinsics like the RealSense L515 (colour aligned to depth) and a pose in
//! the plate frame.
//!
//! Camera axes follow OpenCV and RealSense: x right, y down, z forward (the optical axis). Pixel
//! centres sit at integer coordinates, so the principal point of a W x H image is about
//! ((W − 1) / 2, (H − 1) / 2). Depth is the z coordinate in the camera frame.

use glam::{DMat3, DVec3};
use lego::Plate;
use lego::catalogue::STUD_PITCH;

/// The L515's depth unit: metres per count of a 16-bit depth image.
pub const DEPTH_UNIT_M: f64 = 0.00025;

/// The L515 depth camera's horizontal field of view, degrees.
pub const L515_HFOV_DEG: f64 = 70.0;
/// The L515 depth camera's vertical field of view, degrees.
pub const L515_VFOV_DEG: f64 = 55.0;

/// Pinhole intrinsics, pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point x.
    pub cx: f64,
    /// Principal point y.
    pub cy: f64,
}

impl Intrinsics {
    /// Intrinsics with the given fields of view (degrees) and a centred principal point.
    pub fn from_fov(width: u32, height: u32, hfov_deg: f64, vfov_deg: f64) -> Intrinsics {
        let (w, h) = (f64::from(width), f64::from(height));
        Intrinsics {
            width,
            height,
            fx: w / 2.0 / (hfov_deg.to_radians() / 2.0).tan(),
            fy: h / 2.0 / (vfov_deg.to_radians() / 2.0).tan(),
            cx: (w - 1.0) / 2.0,
            cy: (h - 1.0) / 2.0,
        }
    }

    /// The L515's field of view (70° x 55°) at the given resolution.
    pub fn l515(width: u32, height: u32) -> Intrinsics {
        Intrinsics::from_fov(width, height, L515_HFOV_DEG, L515_VFOV_DEG)
    }

    /// The same view at another resolution (focal lengths and principal point scale).
    pub fn scaled(&self, width: u32, height: u32) -> Intrinsics {
        let sx = f64::from(width) / f64::from(self.width);
        let sy = f64::from(height) / f64::from(self.height);
        Intrinsics {
            width,
            height,
            fx: self.fx * sx,
            fy: self.fy * sy,
            cx: (self.cx + 0.5) * sx - 0.5,
            cy: (self.cy + 0.5) * sy - 0.5,
        }
    }

    /// The window of `width` x `height` pixels whose top-left pixel is `(x0, y0)`.
    pub fn cropped(&self, x0: u32, y0: u32, width: u32, height: u32) -> Intrinsics {
        Intrinsics {
            width,
            height,
            cx: self.cx - f64::from(x0),
            cy: self.cy - f64::from(y0),
            ..*self
        }
    }

    /// The 3x3 camera matrix in column-major order, as Open3D's `intrinsic_matrix`.
    pub fn matrix_column_major(&self) -> [f64; 9] {
        [self.fx, 0.0, 0.0, 0.0, self.fy, 0.0, self.cx, self.cy, 1.0]
    }
}

/// A rigid transform from the camera frame to the plate frame: `p_plate = rotation · p_cam +
/// translation`. The columns of `rotation` are the camera's axes in the plate frame and
/// `translation` is the optical centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation camera → plate.
    pub rotation: DMat3,
    /// Optical centre in the plate frame, metres.
    pub translation: DVec3,
}

impl Pose {
    /// The camera at `eye` looking at `target`, with `up` (any direction not along the view)
    /// pointing up in the image.
    pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> Pose {
        let z = (target - eye).normalize();
        let y = -(up - z * up.dot(z)).normalize();
        let x = y.cross(z);
        Pose {
            rotation: DMat3::from_cols(x, y, z),
            translation: eye,
        }
    }

    /// A point of the camera frame in the plate frame.
    pub fn to_plate(&self, p_cam: DVec3) -> DVec3 {
        self.rotation * p_cam + self.translation
    }

    /// A point of the plate frame in the camera frame.
    pub fn to_camera(&self, p_plate: DVec3) -> DVec3 {
        self.rotation.transpose() * (p_plate - self.translation)
    }

    /// This pose moved by `offset` (plate frame) and turned by the rotation vector `turn`
    /// (axis × angle, radians, in the camera frame).
    pub fn perturbed(&self, offset: DVec3, turn: DVec3) -> Pose {
        let angle = turn.length();
        let delta = if angle > 0.0 {
            DMat3::from_axis_angle(turn / angle, angle)
        } else {
            DMat3::IDENTITY
        };
        Pose {
            rotation: self.rotation * delta,
            translation: self.translation + offset,
        }
    }

    /// The rotation angle between two poses' orientations, radians.
    pub fn angle_to(&self, other: &Pose) -> f64 {
        let r = self.rotation.transpose() * other.rotation;
        let trace = r.x_axis.x + r.y_axis.y + r.z_axis.z;
        ((trace - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
    }
}

/// A calibrated camera: intrinsics and pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Pinhole intrinsics.
    pub intrinsics: Intrinsics,
    /// Camera → plate transform.
    pub pose: Pose,
}

impl Camera {
    /// The recording camera's default set-up: an L515 at 640x480 on the far side of the plate
    /// from the person, 0.47 m above the plate's centre and 0.17 m beyond it (about 0.5 m away,
    /// tilted 20° from straight down), the person's side at the top of the image.
    pub fn default_for(plate: Plate) -> Camera {
        Camera::overhead(plate, 640, 480)
    }

    /// The default set-up at another resolution (same field of view).
    pub fn overhead(plate: Plate, width: u32, height: u32) -> Camera {
        let centre = plate_centre(plate);
        Camera {
            intrinsics: Intrinsics::l515(width, height),
            pose: Pose::look_at(centre + DVec3::new(0.0, 0.17, 0.47), centre, DVec3::NEG_Y),
        }
    }

    /// An oblique view for people: from the front-left at 40° elevation, framing a box given by
    /// its minimum and maximum corners (plate frame, metres).
    pub fn oblique(min: DVec3, max: DVec3, width: u32, height: u32) -> Camera {
        let intrinsics = Intrinsics::from_fov(
            width,
            height,
            40.0,
            40.0 * f64::from(height) / f64::from(width),
        );
        let centre = (min + max) / 2.0;
        let radius = ((max - min).length() / 2.0).max(0.02);
        let half_fov = (20.0_f64)
            .to_radians()
            .min((intrinsics.height as f64 / 2.0 / intrinsics.fy).atan());
        let distance = radius / half_fov.sin() * 1.05;
        let (elevation, azimuth) = (40.0_f64.to_radians(), (-125.0_f64).to_radians());
        let dir = DVec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        );
        Camera {
            intrinsics,
            pose: Pose::look_at(centre + dir * distance, centre, DVec3::Z),
        }
    }

    /// A view for people with a 40° horizontal field of view, looking from `elevation_deg` above
    /// the plate and from the direction `azimuth_deg` (0 looks from +x towards −x, 90 from +y)
    /// at the centre of `points` (plate frame, metres), as close as keeps every point inside the
    /// image with a margin of 3% of its width.
    pub fn fitting(
        points: &[DVec3],
        width: u32,
        height: u32,
        elevation_deg: f64,
        azimuth_deg: f64,
    ) -> Camera {
        let intrinsics = Intrinsics::from_fov(
            width,
            height,
            40.0,
            40.0 * f64::from(height) / f64::from(width),
        );
        let (min, max) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let centre = if points.is_empty() {
            DVec3::ZERO
        } else {
            (min + max) / 2.0
        };
        let (elevation, azimuth) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
        let dir = DVec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        );
        let margin = 0.03 * f64::from(width);
        let (w, h) = (f64::from(width), f64::from(height));
        let radius = points
            .iter()
            .map(|p| (*p - centre).length())
            .fold(0.02, f64::max);
        // Fit the distance, then move the principal point so that the points' image is centred,
        // and fit again (a shifted principal point is an off-centre crop of a wider view).
        let mut intrinsics = intrinsics;
        let mut camera = Camera {
            intrinsics,
            pose: Pose::look_at(centre + dir * radius, centre, DVec3::Z),
        };
        for _ in 0..3 {
            let at = |distance: f64| Camera {
                intrinsics,
                pose: Pose::look_at(centre + dir * distance, centre, DVec3::Z),
            };
            let fits = |camera: &Camera| {
                points.iter().all(|p| {
                    camera.project(*p).is_some_and(|(u, v, _)| {
                        (margin..=w - 1.0 - margin).contains(&u)
                            && (margin..=h - 1.0 - margin).contains(&v)
                    })
                })
            };
            // Farther always fits better: bisect between a distance that fits and one that
            // does not.
            let (mut near, mut far) = (0.0, radius);
            while !fits(&at(far)) && far < 1e6 {
                (near, far) = (far, far * 2.0);
            }
            for _ in 0..40 {
                let mid = (near + far) / 2.0;
                if fits(&at(mid)) {
                    far = mid;
                } else {
                    near = mid;
                }
            }
            camera = at(far);
            let projected = points.iter().filter_map(|p| camera.project(*p));
            let (lo, hi) = projected.fold(
                (
                    (f64::INFINITY, f64::INFINITY),
                    (f64::NEG_INFINITY, f64::NEG_INFINITY),
                ),
                |(lo, hi), (u, v, _)| ((lo.0.min(u), lo.1.min(v)), (hi.0.max(u), hi.1.max(v))),
            );
            if !(lo.0.is_finite() && hi.0.is_finite()) {
                break;
            }
            intrinsics.cx += (w - 1.0) / 2.0 - (lo.0 + hi.0) / 2.0;
            intrinsics.cy += (h - 1.0) / 2.0 - (lo.1 + hi.1) / 2.0;
        }
        camera
    }

    /// The direction (plate frame) of the ray through pixel `(u, v)`, scaled so that its
    /// optical-axis component is 1: a point at parameter `t` along it has depth `t`.
    pub fn ray_direction(&self, u: f64, v: f64) -> DVec3 {
        let k = &self.intrinsics;
        self.pose.rotation * DVec3::new((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0)
    }

    /// Pixel coordinates and depth of a plate-frame point; `None` behind the camera.
    pub fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let c = self.pose.to_camera(p);
        let k = &self.intrinsics;
        (c.z > 0.0).then(|| (k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy, c.z))
    }

    /// The plate-frame point seen at pixel `(u, v)` with depth `depth` metres.
    pub fn unproject(&self, u: f64, v: f64, depth: f64) -> DVec3 {
        self.pose.translation + self.ray_direction(u, v) * depth
    }

    /// Where the ray through pixel `(u, v)` meets the horizontal plane `z = height_m` (plate
    /// frame, metres); `None` when the ray runs away from it.
    pub fn on_plane(&self, u: f64, v: f64, height_m: f64) -> Option<DVec3> {
        let origin = self.pose.translation;
        let direction = self.ray_direction(u, v);
        if direction.z.abs() < 1e-9 {
            return None;
        }
        let t = (height_m - origin.z) / direction.z;
        (t > 0.0).then(|| origin + direction * t)
    }
}

/// The centre of a plate's top face in the plate frame.
pub fn plate_centre(plate: Plate) -> DVec3 {
    DVec3::new(
        f64::from(plate.width) * STUD_PITCH / 2.0,
        f64::from(plate.depth) * STUD_PITCH / 2.0,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_projected_plate_point_comes_back_where_it_was() {
        let camera = Camera::default_for(Plate::STANDARD);
        let point = DVec3::new(0.1, 0.25, 0.0096);
        let (u, v, _) = camera.project(point).unwrap();
        let back = camera.on_plane(u, v, 0.0096).unwrap();
        assert!((back - point).length() < 1e-9, "{back:?}");
    }

    #[test]
    fn projection_and_unprojection_are_inverse() {
        let cam = Camera::default_for(Plate::STANDARD);
        let p = DVec3::new(0.1, 0.3, 0.02);
        let (u, v, z) = cam.project(p).unwrap();
        assert!((cam.unproject(u, v, z) - p).length() < 1e-12);
        let centre = plate_centre(Plate::STANDARD);
        let (u, v, z) = cam.project(centre).unwrap();
        assert!((u - cam.intrinsics.cx).abs() < 1e-9 && (v - cam.intrinsics.cy).abs() < 1e-9);
        assert!((z - 0.17f64.hypot(0.47)).abs() < 1e-12);
    }

    #[test]
    fn the_default_view_puts_the_far_plate_edge_at_the_top() {
        let cam = Camera::default_for(Plate::STANDARD);
        let (_, v_far, _) = cam.project(DVec3::new(0.192, 0.0, 0.0)).unwrap();
        let (_, v_near, _) = cam.project(DVec3::new(0.192, 0.384, 0.0)).unwrap();
        assert!(v_far < v_near);
        let (u_left, _, _) = cam.project(DVec3::new(0.0, 0.192, 0.0)).unwrap();
        assert!(
            u_left > cam.intrinsics.cx,
            "image is mirrored: +x runs to the left from this side"
        );
        assert!(v_far > 0.0 && v_near < 480.0);
    }

    #[test]
    fn a_fitting_view_holds_every_point_tightly() {
        let points = [
            DVec3::new(-0.3, 0.0, 0.0),
            DVec3::new(0.8, 0.4, 0.0),
            DVec3::new(-0.3, 0.2, 0.8),
            DVec3::new(0.5, 0.1, 0.05),
        ];
        let cam = Camera::fitting(&points, 320, 180, 35.0, -60.0);
        let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
        for p in points {
            let (u, v, _) = cam.project(p).unwrap();
            assert!(
                (9.0..=311.0).contains(&u) && (5.0..=175.0).contains(&v),
                "{u} {v}"
            );
            (lo, hi) = ((lo.0.min(u), lo.1.min(v)), (hi.0.max(u), hi.1.max(v)));
        }
        // Tight along one axis and centred on both.
        assert!(hi.0 - lo.0 > 290.0 || hi.1 - lo.1 > 155.0, "{lo:?} {hi:?}");
        assert!(((lo.0 + hi.0) / 2.0 - 159.5).abs() < 5.0, "{lo:?} {hi:?}");
        assert!(((lo.1 + hi.1) / 2.0 - 89.5).abs() < 5.0, "{lo:?} {hi:?}");
    }

    #[test]
    fn l515_intrinsics_have_the_stated_field_of_view() {
        let k = Intrinsics::l515(640, 480);
        let hfov = 2.0 * (320.0 / k.fx).atan();
        assert!((hfov.to_degrees() - 70.0).abs() < 1e-9);
        let small = k.scaled(96, 72);
        assert!((2.0 * (48.0 / small.fx).atan() - hfov).abs() < 1e-12);
        assert!((small.cx - 47.5).abs() < 1e-12);
    }
}
