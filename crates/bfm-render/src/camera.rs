//! Orthographic cameras: a fixed or principal-axis view direction, fitted to meshes.

use bfm_mesh::{Point3, TriMesh, Vector3};

use crate::error::RenderError;

/// Which way a [`Camera`] looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewDirection {
    /// Looks along `forward` (from the eye into the scene) with `up` pointing up on screen;
    /// `up` need not be orthogonal to `forward`, only not parallel to it.
    Along {
        /// Viewing direction.
        forward: Vector3<f64>,
        /// Screen-up direction.
        up: Vector3<f64>,
    },
    /// Looks along the smallest principal axis of the vertex cloud, the largest one running
    /// left to right and the middle one up, so that a flat-ish figure is seen face-on and
    /// fills a landscape tile. Axis signs are chosen so that the screen-up axis has its
    /// largest world component positive and the viewing axis its largest one negative.
    Principal,
}

impl Default for ViewDirection {
    /// Looking along -z with y up (x to the right).
    fn default() -> Self {
        ViewDirection::Along {
            forward: -Vector3::z(),
            up: Vector3::y(),
        }
    }
}

/// An orthographic camera: an orthonormal frame and the half extents of the visible box.
///
/// [`Camera::project`] maps a point to `x, y ∈ [-1, 1]` across the visible rectangle (x to
/// the right, y up) and its depth along the viewing direction (larger is farther).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    center: Point3<f64>,
    right: Vector3<f64>,
    up: Vector3<f64>,
    forward: Vector3<f64>,
    half_width: f64,
    half_height: f64,
}

impl Camera {
    /// A camera centred on `center`, oriented by `view`, showing `2 half_width × 2
    /// half_height` world units. [`ViewDirection::Principal`] has no meaning without
    /// points and is rejected here; use [`Camera::fit`].
    pub fn new(
        center: Point3<f64>,
        view: &ViewDirection,
        half_width: f64,
        half_height: f64,
    ) -> Result<Self, RenderError> {
        let ViewDirection::Along { forward, up } = view else {
            return Err(invalid(
                "view",
                "a principal view needs meshes: use Camera::fit",
            ));
        };
        let (forward, up) = orthonormal_frame(forward, up)?;
        for (what, half) in [("half width", half_width), ("half height", half_height)] {
            if !(half.is_finite() && half > 0.0) {
                return Err(invalid(
                    what,
                    format!("{half} is not a positive finite number"),
                ));
            }
        }
        if !(center.x.is_finite() && center.y.is_finite() && center.z.is_finite()) {
            return Err(invalid(
                "camera center",
                format!("{center:?} is not finite"),
            ));
        }
        Ok(Self {
            center,
            right: forward.cross(&up),
            up,
            forward,
            half_width,
            half_height,
        })
    }

    /// The camera that shows all of `meshes` from `view` in a viewport of width/height
    /// ratio `aspect`, leaving `margin` (a fraction of the viewport, in `[0, 0.5)`) empty
    /// on each side of the tighter dimension. The image is centred on the meshes' projected
    /// bounding rectangle.
    pub fn fit(
        meshes: &[&TriMesh],
        view: &ViewDirection,
        aspect: f64,
        margin: f64,
    ) -> Result<Self, RenderError> {
        if meshes.is_empty() {
            return Err(invalid("meshes", "no mesh to fit the camera to"));
        }
        if !(aspect.is_finite() && aspect > 0.0) {
            return Err(invalid("aspect ratio", format!("{aspect} is not positive")));
        }
        if !(0.0..0.5).contains(&margin) {
            return Err(invalid("margin", format!("{margin} is not in [0, 0.5)")));
        }
        let points = || meshes.iter().flat_map(|m| m.vertices().iter());
        let (forward, up) = match view {
            ViewDirection::Along { forward, up } => orthonormal_frame(forward, up)?,
            ViewDirection::Principal => principal_frame(points()),
        };
        let right = forward.cross(&up);
        let axes = [right, up, forward];
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in points() {
            for (k, axis) in axes.iter().enumerate() {
                let t = p.coords.dot(axis);
                lo[k] = lo[k].min(t);
                hi[k] = hi[k].max(t);
            }
        }
        let mid: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        let center = Point3::from(right * mid[0] + up * mid[1] + forward * mid[2]);
        let half_extent_x = 0.5 * (hi[0] - lo[0]);
        let half_extent_y = 0.5 * (hi[1] - lo[1]);
        let mut half_height = half_extent_y.max(half_extent_x / aspect) / (1.0 - 2.0 * margin);
        if half_height <= 0.0 {
            // Every vertex projects to one point: show a unit box around it.
            half_height = 1.0;
        }
        Ok(Self {
            center,
            right,
            up,
            forward,
            half_width: half_height * aspect,
            half_height,
        })
    }

    /// `(x, y, depth)`: `x` and `y` in `[-1, 1]` across the visible rectangle (x right, y
    /// up), `depth` the distance along the viewing direction from the centre plane.
    pub fn project(&self, p: &Point3<f64>) -> [f64; 3] {
        let d = p - self.center;
        [
            d.dot(&self.right) / self.half_width,
            d.dot(&self.up) / self.half_height,
            d.dot(&self.forward),
        ]
    }

    /// Centre of the visible box.
    pub fn center(&self) -> Point3<f64> {
        self.center
    }

    /// Unit screen-right direction.
    pub fn right(&self) -> Vector3<f64> {
        self.right
    }

    /// Unit screen-up direction.
    pub fn up(&self) -> Vector3<f64> {
        self.up
    }

    /// Unit viewing direction (from the eye into the scene).
    pub fn forward(&self) -> Vector3<f64> {
        self.forward
    }

    /// Half of the visible width, in world units.
    pub fn half_width(&self) -> f64 {
        self.half_width
    }

    /// Half of the visible height, in world units.
    pub fn half_height(&self) -> f64 {
        self.half_height
    }
}

fn invalid(what: &'static str, problem: impl Into<String>) -> RenderError {
    RenderError::InvalidParameter {
        what,
        problem: problem.into(),
    }
}

/// Unit `forward` and the unit component of `up` orthogonal to it.
fn orthonormal_frame(
    forward: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>), RenderError> {
    let finite = |v: &Vector3<f64>| v.iter().all(|c| c.is_finite());
    let f = (finite(forward))
        .then(|| forward.try_normalize(1e-300))
        .flatten()
        .ok_or_else(|| invalid("view direction", format!("{forward:?} has no direction")))?;
    let u = (finite(up))
        .then(|| (up - f * up.dot(&f)).try_normalize(1e-9 * up.norm()))
        .flatten()
        .ok_or_else(|| {
            invalid(
                "up direction",
                format!("{up:?} is zero or parallel to the view direction"),
            )
        })?;
    Ok((f, u))
}

/// Viewing direction along the smallest principal axis, up along the middle one.
fn principal_frame<'a>(
    points: impl Iterator<Item = &'a Point3<f64>> + Clone,
) -> (Vector3<f64>, Vector3<f64>) {
    let (sum, n) = points
        .clone()
        .fold((Vector3::zeros(), 0usize), |(s, n), p| {
            (s + p.coords, n + 1)
        });
    let mean = sum / n.max(1) as f64;
    let zero = Vector3::<f64>::zeros();
    let covariance = points.fold(zero * zero.transpose(), |c, p| {
        let d = p.coords - mean;
        c + d * d.transpose()
    });
    let eigen = covariance.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let axis = |k: usize| -> Vector3<f64> { eigen.eigenvectors.column(order[k]).into_owned() };
    let dominant = |v: &Vector3<f64>| v[v.iamax()];
    let mut forward = axis(0);
    if dominant(&forward) > 0.0 {
        forward = -forward;
    }
    let mut up = axis(1);
    if dominant(&up) < 0.0 {
        up = -up;
    }
    (forward, up)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vector3<f64>, b: Vector3<f64>) -> bool {
        (a - b).norm() < 1e-9
    }

    /// The corners of a box: long along z, medium along x, thin along y.
    fn slab() -> TriMesh {
        let mut vertices = Vec::new();
        for x in [-2.0, 2.0] {
            for y in [-0.1, 0.1] {
                for z in [-5.0, 5.0] {
                    vertices.push(Point3::new(x, y, z));
                }
            }
        }
        TriMesh::new(vertices, vec![[0, 1, 2], [5, 6, 7], [3, 4, 5]]).unwrap()
    }

    #[test]
    fn default_view_looks_down_z_with_y_up() {
        let cam = Camera::fit(&[&slab()], &ViewDirection::default(), 1.0, 0.0).unwrap();
        assert!(close(cam.forward(), -Vector3::z()));
        assert!(close(cam.up(), Vector3::y()));
        assert!(close(cam.right(), Vector3::x()));
        // Square viewport: x spans [-2, 2], y [-0.1, 0.1] → half extents 2 × 2.
        assert!((cam.half_height() - 2.0).abs() < 1e-12);
        assert!((cam.half_width() - 2.0).abs() < 1e-12);
        let [x, y, _] = cam.project(&Point3::new(2.0, 0.1, 0.0));
        assert!((x - 1.0).abs() < 1e-12 && (y - 0.05).abs() < 1e-12);
    }

    #[test]
    fn principal_view_sees_the_slab_face_on() {
        let cam = Camera::fit(&[&slab()], &ViewDirection::Principal, 2.0, 0.1).unwrap();
        // Thin axis y is the viewing axis (sign: largest component negative).
        assert!(close(cam.forward(), -Vector3::y()));
        // Long axis z runs left to right, medium axis x up.
        assert!(close(cam.right(), Vector3::z()));
        assert!(close(cam.up(), Vector3::x()));
        // Width 10 over aspect 2 → half height 2.5 beats half extent 2; margin 0.1.
        assert!((cam.half_height() - 2.5 / 0.8).abs() < 1e-9);
        assert!((cam.half_width() - 5.0 / 0.8).abs() < 1e-9);
    }

    #[test]
    fn margin_and_centering() {
        let mut mesh = slab();
        mesh = mesh
            .with_vertices(
                mesh.vertices()
                    .iter()
                    .map(|p| p + Vector3::new(10.0, -3.0, 1.0))
                    .collect(),
            )
            .unwrap();
        let cam = Camera::fit(&[&mesh], &ViewDirection::default(), 1.0, 0.25).unwrap();
        assert!((cam.center() - Point3::new(10.0, -3.0, 1.0)).norm() < 1e-12);
        let [x, _, _] = cam.project(&Point3::new(12.0, -3.0, 1.0));
        assert!((x - 0.5).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_parameters() {
        let m = slab();
        let view = ViewDirection::default();
        assert!(Camera::fit(&[], &view, 1.0, 0.0).is_err());
        assert!(Camera::fit(&[&m], &view, 0.0, 0.0).is_err());
        assert!(Camera::fit(&[&m], &view, 1.0, 0.5).is_err());
        assert!(Camera::fit(&[&m], &view, 1.0, f64::NAN).is_err());
        let parallel = ViewDirection::Along {
            forward: Vector3::z(),
            up: Vector3::z() * 2.0,
        };
        let err = Camera::fit(&[&m], &parallel, 1.0, 0.0).unwrap_err();
        assert!(err.to_string().contains("parallel"), "{err}");
        let zero = ViewDirection::Along {
            forward: Vector3::zeros(),
            up: Vector3::y(),
        };
        assert!(Camera::fit(&[&m], &zero, 1.0, 0.0).is_err());
        assert!(Camera::new(Point3::origin(), &ViewDirection::Principal, 1.0, 1.0).is_err());
        assert!(Camera::new(Point3::origin(), &view, 1.0, -1.0).is_err());
    }
}
