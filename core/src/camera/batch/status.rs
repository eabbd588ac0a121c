//! The per-point outcome of a batch call ([`PointStatus`]) and the batch's tally
//! ([`BatchSummary`]).

use crate::error::Error;

/// What happened to one point of a batch. One byte per point; the output slot of a point whose
/// status is not [`PointStatus::Valid`] holds NaN.
///
/// The status of a point is exactly the error the per-point API returns for it
/// ([`Camera::project`](crate::Camera::project), [`Camera::undistort_pixel`](crate::Camera::undistort_pixel),
/// …): the hot loop only *flags* a point it cannot decide cheaply, and every flagged point is
/// then recomputed by the per-point API, which sets its status and value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum PointStatus {
    /// The output holds the result.
    #[default]
    Valid = 0,
    /// Input or result not finite ([`Error::NotFinite`]).
    NotFinite = 1,
    /// Z ≤ 0 (projection), or a fisheye pixel whose ray is at 90° or more (undistortion to a
    /// normalised point) ([`Error::BehindCamera`]).
    BehindCamera = 2,
    /// Outside the lens model's valid region, or a pixel without a preimage inside it
    /// ([`Error::OutsideValidRegion`]).
    OutsideValidRegion = 3,
    /// The undistortion did not converge within its iteration cap ([`Error::NotConverged`]).
    NotConverged = 4,
    /// A ray of length zero ([`Error::ZeroVector`]).
    ZeroVector = 5,
    /// Any other error of the per-point API (none is known to occur; kept so the mapping from
    /// [`Error`] is total).
    Other = 255,
}

impl PointStatus {
    /// The status of a per-point result.
    #[inline]
    #[must_use]
    pub const fn of<T>(result: &Result<T, Error>) -> Self {
        match result {
            Ok(_) => Self::Valid,
            Err(e) => Self::from_error(*e),
        }
    }

    /// The status for a per-point error.
    #[inline]
    #[must_use]
    pub const fn from_error(e: Error) -> Self {
        match e {
            Error::NotFinite => Self::NotFinite,
            Error::BehindCamera => Self::BehindCamera,
            Error::OutsideValidRegion => Self::OutsideValidRegion,
            Error::NotConverged => Self::NotConverged,
            Error::ZeroVector => Self::ZeroVector,
            _ => Self::Other,
        }
    }

    /// The error of a failed point (`None` for [`PointStatus::Valid`]); [`PointStatus::Other`]
    /// maps to [`Error::InvalidParameter`].
    #[inline]
    #[must_use]
    pub const fn error(self) -> Option<Error> {
        match self {
            Self::Valid => None,
            Self::NotFinite => Some(Error::NotFinite),
            Self::BehindCamera => Some(Error::BehindCamera),
            Self::OutsideValidRegion => Some(Error::OutsideValidRegion),
            Self::NotConverged => Some(Error::NotConverged),
            Self::ZeroVector => Some(Error::ZeroVector),
            Self::Other => Some(Error::InvalidParameter),
        }
    }

    /// Whether the point has a result.
    #[inline]
    #[must_use]
    pub const fn is_valid(self) -> bool {
        matches!(self, Self::Valid)
    }
}

/// The tally of a batch: how many points have a result, how many failed, and the first that
/// failed (for a first-error policy: `summary.first_invalid` is the index to report).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BatchSummary {
    /// Points whose status is [`PointStatus::Valid`].
    pub valid: usize,
    /// Points with any other status.
    pub invalid: usize,
    /// Index of the first invalid point.
    pub first_invalid: Option<usize>,
    /// Points the vectorised loop could not decide and handed to the per-point API (the
    /// invalid ones, points at the edge of the valid region, and for undistortion pixels
    /// whose fast iteration did not meet the tolerance). A measure of the fast path's reach.
    pub per_point: usize,
}

impl BatchSummary {
    /// The summary of a finished status slice; `per_point` is the caller's count.
    pub(crate) fn tally(status: &[PointStatus], per_point: usize) -> Self {
        let mut s = Self {
            per_point,
            ..Self::default()
        };
        for (i, st) in status.iter().enumerate() {
            if st.is_valid() {
                s.valid += 1;
            } else {
                s.invalid += 1;
                if s.first_invalid.is_none() {
                    s.first_invalid = Some(i);
                }
            }
        }
        s
    }

    /// `Ok(())` if every point is valid, otherwise the first invalid index with its error.
    ///
    /// # Errors
    /// The first failed point's index and [`PointStatus::error`].
    pub fn first_error(&self, status: &[PointStatus]) -> Result<(), (usize, Error)> {
        match self.first_invalid {
            None => Ok(()),
            Some(i) => Err((
                i,
                status
                    .get(i)
                    .and_then(|s| s.error())
                    .unwrap_or(Error::InvalidParameter),
            )),
        }
    }
}
