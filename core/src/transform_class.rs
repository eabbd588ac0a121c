//! The classes of the transform hierarchies and what each preserves.
//!
//! Both hierarchies (2D and 3D) have the same five classes, ordered from the most specific to
//! the most general. Composing transforms of two classes gives the more general class (the
//! maximum in this order); widening conversions are lossless `From`s; narrowing is a checked
//! `try_narrow` with a tolerance.

/// A class of the transform hierarchy, ordered from the most specific to the most general.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TransformClass {
    /// x ↦ x + t.
    Translation,
    /// x ↦ Rx + t with R a rotation (Euclidean, proper).
    Rigid,
    /// x ↦ sRx + t with s > 0.
    Similarity,
    /// x ↦ Ax + t with A invertible.
    Affine,
    /// x̃ ↦ Hx̃ on homogeneous coordinates, H invertible, defined up to scale.
    Projective,
}

/// The geometric properties a class of transforms is guaranteed to preserve.
///
/// A `false` means "not preserved in general" (a particular affine map may happen to keep
/// lengths); the generic test suites check that each `true` holds for every instance and that
/// each `false` fails for some instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(clippy::struct_excessive_bools)]
pub struct Invariants {
    /// Handedness: the sign of the determinant of the linear part is +1.
    pub orientation: bool,
    /// Distances between points.
    pub lengths: bool,
    /// Angles between lines.
    pub angles: bool,
    /// Parallel lines stay parallel (the line or plane at infinity stays at infinity).
    pub parallelism: bool,
    /// Straight lines stay straight (collinear points stay collinear).
    pub straight_lines: bool,
}

impl TransformClass {
    /// What every transform of this class preserves.
    #[must_use]
    pub const fn invariants(self) -> Invariants {
        let (orientation, lengths, angles, parallelism) = match self {
            Self::Translation | Self::Rigid => (true, true, true, true),
            Self::Similarity => (true, false, true, true),
            Self::Affine => (false, false, false, true),
            Self::Projective => (false, false, false, false),
        };
        Invariants {
            orientation,
            lengths,
            angles,
            parallelism,
            straight_lines: true,
        }
    }

    /// Degrees of freedom of the class in 2D: 2, 3, 4, 6, 8.
    #[must_use]
    pub const fn dof_2d(self) -> usize {
        match self {
            Self::Translation => 2,
            Self::Rigid => 3,
            Self::Similarity => 4,
            Self::Affine => 6,
            Self::Projective => 8,
        }
    }

    /// Degrees of freedom of the class in 3D: 3, 6, 7, 12, 15.
    #[must_use]
    pub const fn dof_3d(self) -> usize {
        match self {
            Self::Translation => 3,
            Self::Rigid => 6,
            Self::Similarity => 7,
            Self::Affine => 12,
            Self::Projective => 15,
        }
    }

    /// The more general of two classes: the class of their composition.
    #[must_use]
    pub const fn join(self, other: Self) -> Self {
        if (self as u8) >= (other as u8) {
            self
        } else {
            other
        }
    }
}
