//! The one list of lens models: names, parameter counts and properties, all derived from a
//! single table (mrcal's X-macro idea, `mrcal/types.h`), so a name, a parser and a count can
//! never disagree.

use core::fmt;

use crate::error::{Error, Result};

/// Declares [`LensModel`] and every per-model accessor from one table row per model:
/// `Variant = (name, mrcal name, [aliases], [coefficient names], can project behind the camera)`;
/// the number of distortion coefficients is the length of the name list.
macro_rules! lens_models {
    ($(
        $(#[$doc:meta])*
        $variant:ident = (
            $name:literal, $mrcal:expr, [$($alias:literal),*], [$($coef:literal),*], $behind:literal
        );
    )*) => {
        /// A lens (distortion) model, as listed in the one table of this module.
        ///
        /// The names follow mrcal's spelling where mrcal has the model
        /// ([`LensModel::mrcal_name`]), and the coefficient counts and orders are OpenCV's.
        ///
        /// ```
        /// use obscura_core::camera::distortion::LensModel;
        /// let m = LensModel::from_name("opencv8").unwrap();
        /// assert_eq!(m, LensModel::OpenCv8);
        /// assert_eq!(m.n_distortion(), 8);
        /// assert_eq!(m.n_intrinsics(), 12);
        /// assert_eq!(m.mrcal_name(), Some("LENSMODEL_OPENCV8"));
        /// assert_eq!(LensModel::from_name("LENSMODEL_OPENCV8"), Ok(m));
        /// ```
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub enum LensModel {
            $($(#[$doc])* $variant,)*
        }

        impl LensModel {
            /// Every model, in table order.
            pub const ALL: [Self; [$($name),*].len()] = [$(Self::$variant),*];

            /// The model's short name (lower case, e.g. `"opencv5"`), as used in file
            /// formats and on command lines.
            #[inline]
            #[must_use]
            pub const fn name(self) -> &'static str {
                match self { $(Self::$variant => $name,)* }
            }

            /// mrcal's name of the same model (`"LENSMODEL_OPENCV5"`), if mrcal has it.
            #[inline]
            #[must_use]
            pub const fn mrcal_name(self) -> Option<&'static str> {
                match self { $(Self::$variant => $mrcal,)* }
            }

            /// Other names accepted for the model on input (command lines, scene and camera
            /// files), e.g. `kb4`; outputs always write [`LensModel::name`].
            #[inline]
            #[must_use]
            pub const fn aliases(self) -> &'static [&'static str] {
                match self { $(Self::$variant => &[$($alias),*],)* }
            }

            /// The names of the distortion coefficients, in the model's (OpenCV) order, e.g.
            /// `["k1", "k2", "p1", "p2", "k3"]` for `opencv5`.
            #[inline]
            #[must_use]
            pub const fn coefficient_names(self) -> &'static [&'static str] {
                match self { $(Self::$variant => &[$($coef),*],)* }
            }

            /// Number of distortion coefficients.
            #[inline]
            #[must_use]
            pub const fn n_distortion(self) -> usize {
                self.coefficient_names().len()
            }

            /// Whether the model can represent rays at or beyond 90° off-axis (mrcal's
            /// `can_project_behind_camera` metadata). Pinhole-based models cannot.
            #[inline]
            #[must_use]
            pub const fn can_project_behind_camera(self) -> bool {
                match self { $(Self::$variant => $behind,)* }
            }
        }
    };
}

lens_models! {
    /// No distortion: the ideal pinhole.
    Pinhole = ("pinhole", Some("LENSMODEL_PINHOLE"), [], [], false);
    /// OpenCV radial-tangential, `k1 k2 p1 p2`.
    OpenCv4 = ("opencv4", Some("LENSMODEL_OPENCV4"), [], ["k1", "k2", "p1", "p2"], false);
    /// OpenCV radial-tangential, `k1 k2 p1 p2 k3`.
    OpenCv5 = ("opencv5", Some("LENSMODEL_OPENCV5"), [], ["k1", "k2", "p1", "p2", "k3"], false);
    /// OpenCV rational, `k1 k2 p1 p2 k3 k4 k5 k6` (`CALIB_RATIONAL_MODEL`).
    OpenCv8 = (
        "opencv8", Some("LENSMODEL_OPENCV8"), [],
        ["k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"], false
    );
    /// OpenCV rational with thin prism, `k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4`
    /// (`CALIB_THIN_PRISM_MODEL`).
    OpenCv12 = (
        "opencv12", Some("LENSMODEL_OPENCV12"), [],
        ["k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4"], false
    );
    /// Kannala-Brandt fisheye `k1 k2 k3 k4`, OpenCV's `cv::fisheye` model (mrcal has none);
    /// `kb4` is accepted for it.
    KannalaBrandt4 = ("kannala_brandt4", None, ["kb4"], ["k1", "k2", "k3", "k4"], true);
}

/// The largest number of distortion coefficients of any model in the table.
pub const MAX_DISTORTION_COEFFICIENTS: usize = max_distortion_coefficients();

const fn max_distortion_coefficients() -> usize {
    let mut best = 0;
    let mut i = 0;
    while i < LensModel::ALL.len() {
        let n = LensModel::ALL[i].n_distortion();
        if n > best {
            best = n;
        }
        i += 1;
    }
    best
}

/// Number of core intrinsics (fx, fy, cx, cy) that precede the distortion coefficients in
/// mrcal's parameter vectors.
pub const N_CORE_INTRINSICS: usize = 4;

impl LensModel {
    /// Number of intrinsic parameters as mrcal counts them: the four core intrinsics
    /// (fx, fy, cx, cy) followed by the distortion coefficients.
    #[inline]
    #[must_use]
    pub const fn n_intrinsics(self) -> usize {
        N_CORE_INTRINSICS + self.n_distortion()
    }

    /// The model with the name ([`LensModel::name`]), an alias ([`LensModel::aliases`]) or
    /// the mrcal name ([`LensModel::mrcal_name`]) `name`, matched exactly.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if no model has that name.
    ///
    /// ```
    /// use obscura_core::camera::distortion::LensModel;
    /// assert_eq!(LensModel::from_name("kannala_brandt4"), Ok(LensModel::KannalaBrandt4));
    /// assert_eq!(LensModel::from_name("kb4"), Ok(LensModel::KannalaBrandt4));
    /// assert!(LensModel::from_name("opencv6").is_err());
    /// ```
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|m| {
                m.name() == name || m.mrcal_name() == Some(name) || m.aliases().contains(&name)
            })
            .ok_or(Error::InvalidParameter)
    }

    /// Whether the model is an OpenCV radial-tangential model (it has p1, p2).
    #[inline]
    #[must_use]
    pub const fn is_opencv(self) -> bool {
        matches!(
            self,
            Self::OpenCv4 | Self::OpenCv5 | Self::OpenCv8 | Self::OpenCv12
        )
    }

    /// The OpenCV radial-tangential model with `n` coefficients (4, 5, 8 or 12).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other count.
    pub const fn opencv_with(n: usize) -> Result<Self> {
        match n {
            4 => Ok(Self::OpenCv4),
            5 => Ok(Self::OpenCv5),
            8 => Ok(Self::OpenCv8),
            12 => Ok(Self::OpenCv12),
            _ => Err(Error::InvalidParameter),
        }
    }
}

impl fmt::Display for LensModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
