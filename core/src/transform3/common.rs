//! Small kernels shared by the 3D transform classes.

use crate::error::{Error, Result};
use crate::homog::Homog3;
use crate::linalg::{Matrix3, Matrix4, Point3, Vector3, all_finite};
use crate::math::Real;

/// The 4×4 homogeneous matrix [L t; 0 1].
#[inline]
pub(crate) fn affine_matrix<S: Real>(linear: &Matrix3<S>, t: &Vector3<S>) -> Matrix4<S> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(linear);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(t);
    m
}

/// [L t; 0 1]·(x̃, w̃) = (L·x̃ + w̃·t, w̃): exact for directions (w̃ = 0), which the translation
/// does not move.
#[inline]
pub(crate) fn affine_homog<S: Real>(
    linear: &Matrix3<S>,
    t: &Vector3<S>,
    p: &Homog3<S>,
) -> Homog3<S> {
    let c = &p.coords;
    let w = c.w;
    let x = linear * Vector3::new(c.x, c.y, c.z) + t * w;
    Homog3::new(x.x, x.y, x.z, w)
}

/// `Ok(p)` if every coordinate is finite, else [`Error::NotFinite`] (non-finite input or
/// overflow).
#[inline]
pub(crate) fn finite_point<S: Real>(p: Point3<S>) -> Result<Point3<S>> {
    if all_finite(&p.coords) {
        Ok(p)
    } else {
        Err(Error::NotFinite)
    }
}
