//! [`SceneError`]: what is wrong with a scene file, naming the file, the field and the problem.

use std::fmt;
use std::path::{Path, PathBuf};

/// The class of a scene problem (for callers and tests that react to the kind).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SceneErrorKind {
    /// The file could not be read.
    Io,
    /// The text is not valid TOML.
    Syntax,
    /// A key the format does not have (a typo, or a field of another section).
    UnknownField,
    /// A required key is absent.
    MissingField,
    /// A value of the wrong type (a string where a number belongs, an array of the wrong
    /// length, an unknown name).
    WrongType,
    /// A value of the right type outside its valid range (a negative focal length, a focus
    /// distance shorter than the focal length, an unknown lens model).
    InvalidValue,
    /// The scene asks for more than the resource guard allows (image size, view count,
    /// corner count): refused before anything is allocated.
    TooLarge,
    /// A view in which the board cannot be seen (behind the camera, facing away, outside the
    /// image).
    NotVisible,
    /// The view generator cannot place the board as asked (it does not fit in the image at the
    /// requested distances).
    Unplaceable,
}

impl SceneErrorKind {
    /// A stable lower-case name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Io => "io",
            Self::Syntax => "syntax",
            Self::UnknownField => "unknown_field",
            Self::MissingField => "missing_field",
            Self::WrongType => "wrong_type",
            Self::InvalidValue => "invalid_value",
            Self::TooLarge => "too_large",
            Self::NotVisible => "not_visible",
            Self::Unplaceable => "unplaceable",
        }
    }
}

/// A scene file problem: `file[:line:column]: field: message`.
///
/// ```
/// use obscura::scene::{SceneError, SceneErrorKind};
/// let e = SceneError::invalid("s.toml".as_ref(), "camera.fx", "must be positive, got -800");
/// assert_eq!(e.to_string(), "s.toml: camera.fx: must be positive, got -800");
/// assert_eq!(e.kind, SceneErrorKind::InvalidValue);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Line and column (1-based) where the parser stopped, for syntax and type errors.
    pub position: Option<(usize, usize)>,
    /// The field path, e.g. `camera.lens.focus_distance` or `views.pose[3].rvec` (empty for
    /// problems of the whole file).
    pub field: String,
    /// The class of problem.
    pub kind: SceneErrorKind,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        if !self.field.is_empty() {
            write!(f, ": {}", self.field)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl SceneError {
    /// An error of `kind` at `field`.
    #[must_use]
    pub fn new(
        file: &Path,
        field: impl Into<String>,
        kind: SceneErrorKind,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_path_buf(),
            position: None,
            field: field.into(),
            kind,
            message: message.into(),
        }
    }

    /// A value out of its range ([`SceneErrorKind::InvalidValue`]).
    #[must_use]
    pub fn invalid(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(file, field, SceneErrorKind::InvalidValue, message)
    }
}
