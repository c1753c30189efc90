//! The camera model shared by `render` (scenes drawn through a lens), `detect` (corners undistorted
//! before pose) and the simulator: a pinhole with Brown–Conrady distortion, exactly OpenCV's
//! five-coefficient model, so that a calibration from OpenCV, ROS or `hopdrone calibrate` can be
//! used as it is.
//!
//! # Model
//! A camera-frame point `(X, Y, Z)` (x right, y down, z forward) has normalised coordinates
//! `x = X/Z, y = Y/Z`, `r² = x² + y²`; the lens moves them to
//!
//! ```text
//! x' = x·(1 + k1·r² + k2·r⁴ + k3·r⁶) + 2·p1·x·y + p2·(r² + 2x²)
//! y' = y·(1 + k1·r² + k2·r⁴ + k3·r⁶) + p1·(r² + 2y²) + 2·p2·x·y
//! ```
//!
//! and the pixel is `(fx·x' + cx, fy·y' + cy)`. An *ideal* pixel is the same without the lens
//! (`(fx·x + cx, fy·y + cy)`): [`Camera::distort`] maps ideal pixels to where the lens puts them and
//! [`Camera::undistort`] back.
//!
//! # Pixel convention
//! As everywhere in the crate, pixel `(x, y)` covers `[x, x+1) × [y, y+1)` and its centre is
//! `(x + 0.5, y + 0.5)`, so a principal point at the image centre is `(width/2, height/2)`.
//! OpenCV puts pixel centres at integers: a `cx`, `cy` from OpenCV or ROS is 0.5 px less than
//! the same point here (add 0.5 when copying one in; the difference is 0.03° on the Tello).
//!
//! # TOML
//! ```toml
//! width = 960     # optional: the image size the calibration is for
//! height = 720
//! fx = 921.17
//! fy = 919.02
//! cx = 460.40
//! cy = 351.74
//! k1 = -0.0335    # k1, k2, p1, p2, k3 optional, 0 when absent
//! k2 = 0.105
//! ```
//!
//! Without `width` and `height` the camera is taken to fit any image as it is (they read as 0).
//! With them, [`Camera::for_image`] scales it to a frame of another size with the same aspect
//! ratio (a stream binned 2×2 keeps its field of view) and refuses one of another aspect ratio,
//! which is a different crop of the sensor and needs its own calibration.

use std::path::Path;

use glam::{DMat3, DVec2, DVec3};

/// A pinhole camera with OpenCV's Brown–Conrady distortion. Sizes and intrinsics in pixels
/// (see the module docs for the conventions); `width`/`height` 0 means "not known".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Image width the intrinsics were calibrated at; a frame of another aspect ratio is refused.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub width: u32,
    /// Image height the intrinsics were calibrated at.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub height: u32,
    /// Focal length along x, pixels.
    pub fx: f64,
    /// Focal length along y, pixels.
    pub fy: f64,
    /// Principal point, x, pixels.
    pub cx: f64,
    /// Principal point, y, pixels.
    pub cy: f64,
    /// Radial distortion, r² term.
    #[serde(default)]
    pub k1: f64,
    /// Radial distortion, r⁴ term.
    #[serde(default)]
    pub k2: f64,
    /// Tangential (decentring) distortion.
    #[serde(default)]
    pub p1: f64,
    /// Tangential (decentring) distortion, second term.
    #[serde(default)]
    pub p2: f64,
    /// Radial distortion, r⁶ term.
    #[serde(default)]
    pub k3: f64,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

/// Why a camera could not be read or used.
#[derive(Debug, thiserror::Error)]
pub enum CameraError {
    #[error(
        "cannot read camera file {path}: {source} (check the path, or use the built-in 'tello')"
    )]
    /// The camera file could not be read.
    Read {
        /// The file asked for.
        path: String,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The camera file is not a camera.
    #[error("camera file {path} is not valid: {message} (it needs fx, fy, cx, cy; k1, k2, p1, p2, k3, width, height are optional)")]
    Parse {
        /// The file asked for.
        path: String,
        /// What is wrong in it.
        message: String,
    },
    /// The intrinsics cannot be used (a zero focal length, say); says which.
    #[error("camera is not usable: {0}")]
    Invalid(String),
    /// The image is another crop of the sensor than the one calibrated.
    #[error("the camera is calibrated for {cam_w}x{cam_h} but the image is {img_w}x{img_h}, another aspect ratio (another crop of the sensor): calibrate at this size with 'hopdrone calibrate', or remove width and height from the camera file to use it as it is")]
    SizeMismatch {
        /// Calibrated width.
        cam_w: u32,
        /// Calibrated height.
        cam_h: u32,
        /// The image's width.
        img_w: u32,
        /// The image's height.
        img_h: u32,
    },
}

impl Camera {
    /// The built-in cameras' names, for help texts and errors.
    pub const BUILTIN: [&'static str; 2] = ["tello", "tello-ideal"];

    /// A distortion-free pinhole.
    pub fn pinhole(width: u32, height: u32, fx: f64, fy: f64, cx: f64, cy: f64) -> Self {
        Camera {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
            k1: 0.0,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        }
    }

    /// The idealised Tello camera that renders and the simulator use: 960×720, fx = fy = 921 px
    /// (the published calibration of [`Camera::tello_calibrated`], rounded), the principal point at
    /// the image centre and no distortion, so that rendered ground truth is exact and simple.
    pub fn tello() -> Self {
        Camera::pinhole(960, 720, 921.0, 921.0, 480.0, 360.0)
    }

    /// A camera of another resolution with the Tello's field of view (focal length scaled).
    pub fn tello_scaled(width: u32, height: u32) -> Self {
        let s = width as f64 / 960.0;
        Camera::pinhole(
            width,
            height,
            921.0 * s,
            921.0 * s,
            width as f64 / 2.0,
            height as f64 / 2.0,
        )
    }

    /// Typical values for a real Tello's 960×720 stream, the built-in `tello` camera.
    ///
    /// Source: the calibration posted on the TelloPilots forum ("Camera intrinsic parameter",
    /// tellopilots.com/threads/camera-intrinsic-parameter.2620) and reused by many public Tello
    /// projects on GitHub: fx = 921.170702, fy = 919.018377, cx = 459.904354, cy = 351.238301,
    /// k1 = −0.033458, k2 = 0.105152, p1 = 0.001256, p2 = −0.006647, k3 = 0, from ROS's
    /// `camera_calibration` (OpenCV's pixel convention, so cx and cy gain 0.5 here). Another
    /// unit's calibration (the `tello_driver` ROS package's `cfg/960x720.yaml`) has fx = 916,
    /// fy = 917, cx = 489, cy = 398: units differ by about 1 % in focal length and 40 px in
    /// principal point, so `hopdrone calibrate` on your own drone gives better values.
    pub fn tello_calibrated() -> Self {
        Camera {
            width: 960,
            height: 720,
            fx: 921.170702,
            fy: 919.018377,
            cx: 459.904354 + 0.5,
            cy: 351.238301 + 0.5,
            k1: -0.033458,
            k2: 0.105152,
            p1: 0.001256,
            p2: -0.006647,
            k3: 0.0,
        }
    }

    /// A built-in camera by name: `tello` ([`Camera::tello_calibrated`]) or `tello-ideal`
    /// ([`Camera::tello`], the renders' camera).
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "tello" => Some(Camera::tello_calibrated()),
            "tello-ideal" => Some(Camera::tello()),
            _ => None,
        }
    }

    /// A built-in name or the path of a TOML file (the `--camera` argument).
    pub fn from_arg(arg: &str) -> Result<Self, CameraError> {
        match Camera::builtin(arg) {
            Some(c) => Ok(c),
            None => Camera::load(Path::new(arg)),
        }
    }

    /// Reads a camera from a TOML file (see the module docs for the keys).
    pub fn load(path: &Path) -> Result<Self, CameraError> {
        let text = std::fs::read_to_string(path).map_err(|source| CameraError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Camera::from_toml(&text).map_err(|e| match e {
            CameraError::Parse { message, .. } | CameraError::Invalid(message) => {
                CameraError::Parse {
                    path: path.display().to_string(),
                    message,
                }
            }
            e => e,
        })
    }

    /// Parses and checks a camera from TOML text.
    pub fn from_toml(text: &str) -> Result<Self, CameraError> {
        let cam: Camera = toml::from_str(text).map_err(|e| CameraError::Parse {
            path: "(text)".into(),
            message: e.message().to_string(),
        })?;
        cam.validate()?;
        Ok(cam)
    }

    /// The camera as TOML, every key written (the format [`Camera::from_toml`] reads).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("plain numbers serialise")
    }

    /// Writes the camera as TOML after a comment line (`# …`) per line of `comment`.
    pub fn save(&self, path: &Path, comment: &str) -> std::io::Result<()> {
        let mut text: String = comment.lines().map(|l| format!("# {l}\n")).collect();
        text.push_str(&self.to_toml());
        std::fs::write(path, text)
    }

    /// Checks that the numbers describe a camera: positive finite focal lengths, finite everything.
    pub fn validate(&self) -> Result<(), CameraError> {
        if !(self.fx > 0.0 && self.fy > 0.0 && self.fx.is_finite() && self.fy.is_finite()) {
            return Err(CameraError::Invalid(format!(
                "focal lengths must be positive pixels (fx = {}, fy = {})",
                self.fx, self.fy
            )));
        }
        let rest = [
            self.cx, self.cy, self.k1, self.k2, self.p1, self.p2, self.k3,
        ];
        if rest.iter().any(|v| !v.is_finite()) {
            return Err(CameraError::Invalid(
                "cx, cy and the distortion coefficients must be finite numbers".into(),
            ));
        }
        if (self.width == 0) != (self.height == 0) {
            return Err(CameraError::Invalid(
                "give both width and height, or neither".into(),
            ));
        }
        Ok(())
    }

    /// The image size this camera is for, if known.
    pub fn size(&self) -> Option<(u32, u32)> {
        (self.width > 0 && self.height > 0).then_some((self.width, self.height))
    }

    /// The same camera for an image `width × height` pixels with the same field of view
    /// (intrinsics scaled; distortion, in normalised coordinates, unchanged).
    pub fn scaled(&self, width: u32, height: u32) -> Self {
        let (sx, sy) = match self.size() {
            Some((w, h)) => (width as f64 / w as f64, height as f64 / h as f64),
            None => (1.0, 1.0),
        };
        Camera {
            width,
            height,
            fx: self.fx * sx,
            fy: self.fy * sy,
            cx: self.cx * sx,
            cy: self.cy * sy,
            ..*self
        }
    }

    /// This camera for a frame of `width × height`: as it is when the size matches or is not
    /// known, scaled when the aspect ratio matches, an error otherwise.
    pub fn for_image(&self, width: u32, height: u32) -> Result<Self, CameraError> {
        match self.size() {
            None => Ok(*self),
            Some((w, h)) if (w, h) == (width, height) => Ok(*self),
            Some((w, h)) if w as u64 * height as u64 == h as u64 * width as u64 => {
                Ok(self.scaled(width, height))
            }
            Some((w, h)) => Err(CameraError::SizeMismatch {
                cam_w: w,
                cam_h: h,
                img_w: width,
                img_h: height,
            }),
        }
    }

    /// Whether the lens bends anything (all five coefficients zero: a pure pinhole).
    pub fn is_distorted(&self) -> bool {
        self.k1 != 0.0 || self.k2 != 0.0 || self.p1 != 0.0 || self.p2 != 0.0 || self.k3 != 0.0
    }

    /// The intrinsic matrix K.
    pub fn k(&self) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(self.fx, 0.0, 0.0),
            DVec3::new(0.0, self.fy, 0.0),
            DVec3::new(self.cx, self.cy, 1.0),
        )
    }

    /// Image position of a camera-frame point, through the lens (meaningless when `p.z <= 0`).
    pub fn project(&self, p: DVec3) -> DVec2 {
        if !self.is_distorted() {
            return self.project_pinhole(p);
        }
        self.to_pixel(self.distort_normalized(DVec2::new(p.x / p.z, p.y / p.z)))
    }

    /// Image position of a camera-frame point without the lens (the ideal pinhole).
    pub fn project_pinhole(&self, p: DVec3) -> DVec2 {
        DVec2::new(self.fx * p.x / p.z + self.cx, self.fy * p.y / p.z + self.cy)
    }

    /// Distance at which a marker of `size_m` spans `side_px` pixels head-on.
    pub fn distance_for_side(&self, size_m: f64, side_px: f64) -> f64 {
        self.fx * size_m / side_px
    }

    /// Normalised coordinates (`X/Z`, `Y/Z`) → pixel, no lens.
    pub fn to_pixel(&self, n: DVec2) -> DVec2 {
        DVec2::new(self.fx * n.x + self.cx, self.fy * n.y + self.cy)
    }

    /// Pixel → normalised coordinates, no lens.
    pub fn to_normalized(&self, p: DVec2) -> DVec2 {
        DVec2::new((p.x - self.cx) / self.fx, (p.y - self.cy) / self.fy)
    }

    /// Where the lens puts an ideal pixel.
    pub fn distort(&self, ideal: DVec2) -> DVec2 {
        if !self.is_distorted() {
            return ideal;
        }
        self.to_pixel(self.distort_normalized(self.to_normalized(ideal)))
    }

    /// The ideal pixel of an observed one (inverse of [`Camera::distort`]; see
    /// [`Camera::undistort_normalized`] for its accuracy).
    pub fn undistort(&self, observed: DVec2) -> DVec2 {
        if !self.is_distorted() {
            return observed;
        }
        self.to_pixel(self.undistort_normalized(self.to_normalized(observed)))
    }

    /// The normalised ray (`X/Z`, `Y/Z`) through an observed pixel: what pose and calibration
    /// work with.
    pub fn ray(&self, observed: DVec2) -> DVec2 {
        self.undistort_normalized(self.to_normalized(observed))
    }

    /// The lens on normalised coordinates (the model in the module docs).
    pub fn distort_normalized(&self, n: DVec2) -> DVec2 {
        if !self.is_distorted() {
            return n;
        }
        let (x, y) = (n.x, n.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        DVec2::new(
            x * radial + 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x),
            y * radial + self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y,
        )
    }

    /// [`Camera::distort_normalized`] and its 2×2 Jacobian (columns ∂/∂x, ∂/∂y).
    pub fn distort_normalized_jacobian(&self, n: DVec2) -> (DVec2, [DVec2; 2]) {
        let (x, y) = (n.x, n.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        let dradial = self.k1 + r2 * (2.0 * self.k2 + 3.0 * self.k3 * r2); // d radial / d r²
        let d = DVec2::new(
            x * radial + 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x),
            y * radial + self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y,
        );
        let dx = DVec2::new(
            radial + 2.0 * x * x * dradial + 2.0 * self.p1 * y + 6.0 * self.p2 * x,
            2.0 * x * y * dradial + 2.0 * self.p1 * x + 2.0 * self.p2 * y,
        );
        let dy = DVec2::new(
            2.0 * x * y * dradial + 2.0 * self.p1 * x + 2.0 * self.p2 * y,
            radial + 2.0 * y * y * dradial + 6.0 * self.p1 * y + 2.0 * self.p2 * x,
        );
        (d, [dx, dy])
    }

    /// Inverse of the lens on normalised coordinates, by Newton's method on the exact Jacobian
    /// (OpenCV's fixed-point iteration needs many steps and stalls on strong distortion; Newton
    /// converges in 3–5). Within the image of a real lens (where the model is invertible) the
    /// result re-distorts to within 1e-6 px; far outside, where the polynomial folds back, it
    /// returns the best point found.
    pub fn undistort_normalized(&self, d: DVec2) -> DVec2 {
        if !self.is_distorted() || !d.is_finite() {
            return d;
        }
        // Tolerance in normalised units: 1e-9 of a focal length is well below 1e-6 px.
        const TOL: f64 = 1e-12;
        let mut n = d;
        let mut best = (f64::INFINITY, d);
        for _ in 0..30 {
            let (f, [jx, jy]) = self.distort_normalized_jacobian(n);
            let e = f - d;
            let err = e.length_squared();
            if err < best.0 {
                best = (err, n);
            }
            if err < TOL * TOL {
                return n;
            }
            let det = jx.x * jy.y - jy.x * jx.y;
            if !det.is_finite() || det.abs() < 1e-12 {
                break;
            }
            // Solve J·step = e.
            let step = DVec2::new(
                (jy.y * e.x - jy.x * e.y) / det,
                (-jx.y * e.x + jx.x * e.y) / det,
            );
            // Damp steps that would jump far (the polynomial is wild beyond the image).
            let len = step.length();
            let limit = 0.5 * (1.0 + n.length());
            n -= if len > limit {
                step * (limit / len)
            } else {
                step
            };
            if !n.is_finite() {
                break;
            }
        }
        best.1
    }

    /// The camera-frame point at depth `z` seen at an observed pixel.
    pub fn unproject(&self, observed: DVec2, z: f64) -> DVec3 {
        let n = self.ray(observed);
        DVec3::new(n.x * z, n.y * z, z)
    }
}

impl Default for Camera {
    fn default() -> Self {
        Camera::tello()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn barrel() -> Camera {
        // A wide-angle lens: strong barrel distortion and some decentring.
        Camera {
            k1: -0.28,
            k2: 0.09,
            p1: 0.0012,
            p2: -0.0009,
            k3: -0.01,
            ..Camera::pinhole(960, 720, 700.0, 702.0, 478.0, 365.0)
        }
    }

    #[test]
    fn undistort_inverts_distort_within_the_image() {
        let mut checked = 0;
        for cam in [Camera::tello_calibrated(), barrel()] {
            // Every observed pixel position on a 4-px grid over the whole image and its border.
            let mut worst: f64 = 0.0;
            for yi in 0..=180 {
                for xi in 0..=240 {
                    let p = DVec2::new(xi as f64 * 4.0, yi as f64 * 4.0);
                    let ideal = cam.undistort(p);
                    worst = worst.max(cam.distort(ideal).distance(p));
                    checked += 1;
                }
            }
            assert!(worst < 1e-6, "{cam:?}: worst {worst} px");
            // And the other way: ideal positions whose image is inside the frame.
            let mut worst: f64 = 0.0;
            for yi in 0..=36 {
                for xi in 0..=48 {
                    let ideal = DVec2::new(xi as f64 * 20.0, yi as f64 * 20.0);
                    let p = cam.distort(ideal);
                    if p.x < 0.0 || p.y < 0.0 || p.x > 960.0 || p.y > 720.0 {
                        continue;
                    }
                    worst = worst.max(cam.undistort(p).distance(ideal));
                    checked += 1;
                }
            }
            assert!(worst < 1e-6, "{cam:?}: worst {worst} px");
        }
        assert!(checked > 2 * 43_000, "{checked}");
        // The barrel lens really bends: the image corner moves by tens of pixels.
        let corner = barrel().undistort(DVec2::new(0.0, 0.0));
        assert!(corner.distance(DVec2::ZERO) > 50.0, "{corner}");
    }

    #[test]
    fn project_is_the_opencv_model() {
        // OpenCV's projectPoints for this camera and point (values worked by hand from the formula).
        let cam = Camera {
            k1: 0.1,
            k2: -0.05,
            p1: 0.01,
            p2: 0.02,
            k3: 0.003,
            ..Camera::pinhole(0, 0, 800.0, 810.0, 320.0, 240.0)
        };
        let (x, y) = (0.2f64, -0.1f64);
        let r2 = x * x + y * y;
        let radial = 1.0 + 0.1 * r2 - 0.05 * r2 * r2 + 0.003 * r2 * r2 * r2;
        let xd = x * radial + 2.0 * 0.01 * x * y + 0.02 * (r2 + 2.0 * x * x);
        let yd = y * radial + 0.01 * (r2 + 2.0 * y * y) + 2.0 * 0.02 * x * y;
        let p = cam.project(DVec3::new(0.4, -0.2, 2.0));
        assert!((p.x - (800.0 * xd + 320.0)).abs() < 1e-9);
        assert!((p.y - (810.0 * yd + 240.0)).abs() < 1e-9);
        // Jacobian against central differences.
        let n = DVec2::new(0.31, -0.22);
        let (_, [jx, jy]) = cam.distort_normalized_jacobian(n);
        let h = 1e-6;
        let nx = (cam.distort_normalized(n + DVec2::X * h)
            - cam.distort_normalized(n - DVec2::X * h))
            / (2.0 * h);
        let ny = (cam.distort_normalized(n + DVec2::Y * h)
            - cam.distort_normalized(n - DVec2::Y * h))
            / (2.0 * h);
        assert!(
            jx.distance(nx) < 1e-7 && jy.distance(ny) < 1e-7,
            "{jx} {nx} {jy} {ny}"
        );
    }

    #[test]
    fn pinhole_paths_are_exact_identities() {
        let cam = Camera::tello();
        let p = DVec2::new(123.456, 654.321);
        assert_eq!(cam.distort(p), p);
        assert_eq!(cam.undistort(p), p);
        let q = DVec3::new(0.3, -0.2, 1.7);
        assert_eq!(cam.project(q), cam.project_pinhole(q));
        assert_eq!(
            cam.project(q),
            DVec2::new(921.0 * 0.3 / 1.7 + 480.0, 921.0 * -0.2 / 1.7 + 360.0)
        );
    }

    #[test]
    fn toml_round_trip_and_defaults() {
        let cam = Camera::tello_calibrated();
        let back = Camera::from_toml(&cam.to_toml()).unwrap();
        assert_eq!(back, cam);
        // Only the four intrinsics: no distortion, size unknown.
        let c = Camera::from_toml("fx = 500\nfy = 501.5\ncx = 320\ncy = 240\n").unwrap();
        assert_eq!(c, Camera::pinhole(0, 0, 500.0, 501.5, 320.0, 240.0));
        assert!(!c.is_distorted() && c.size().is_none());
        assert!(!c.to_toml().contains("width"));
        for bad in [
            "fx = 500\nfy = 500\ncx = 320\n",                     // cy missing
            "fx = -5\nfy = 500\ncx = 320\ncy = 240\n",            // negative focal
            "fx = 500\nfy = 500\ncx = 320\ncy = 240\nK1 = 0.1\n", // typo
            "fx = 500\nfy = 500\ncx = 320\ncy = 240\nwidth = 640\n", // half a size
            "fx = 500\nfy = 500\ncx = 320\ncy = 240\nk1 = \"a\"\n", // not a number
            "fx = 500\nfy = 500\ncx = 320\ncy = nan\n",           // not finite
        ] {
            assert!(Camera::from_toml(bad).is_err(), "{bad}");
        }
        let e = Camera::load(Path::new("/nonexistent/cam.toml")).unwrap_err();
        assert!(e.to_string().contains("tello"), "{e}");
    }

    #[test]
    fn sizes_scale_or_refuse() {
        let cam = Camera::tello_calibrated();
        assert_eq!(cam.for_image(960, 720).unwrap(), cam);
        let half = cam.for_image(480, 360).unwrap();
        assert_eq!((half.fx, half.cx), (cam.fx / 2.0, cam.cx / 2.0));
        assert_eq!(half.k1, cam.k1);
        let e = cam.for_image(1280, 720).unwrap_err();
        assert!(e.to_string().contains("calibrate"), "{e}");
        let any = Camera::pinhole(0, 0, 500.0, 500.0, 320.0, 240.0);
        assert_eq!(any.for_image(1280, 720).unwrap(), any);
        assert_eq!(Camera::builtin("tello"), Some(Camera::tello_calibrated()));
        assert_eq!(Camera::from_arg("tello-ideal").unwrap(), Camera::tello());
    }
}
