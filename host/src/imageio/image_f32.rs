//! [`ImageF32`]: a grey, row-major `f32` image.

/// A grey image: `width × height` samples, row-major (`data[y * width + x]`), one `f32` each.
///
/// The invariant `data.len() == width * height` holds for every value of the type. Either
/// dimension may be zero (an empty image).
///
/// ```
/// use obscura::imageio::ImageF32;
/// let mut img = ImageF32::filled(3, 2, 0.5);
/// if let Some(v) = img.get_mut(2, 1) {
///     *v = 1.0;
/// }
/// assert_eq!(img.get(2, 1), Some(1.0));
/// assert_eq!(img.get(3, 0), None);
/// assert_eq!(img.row(1).map(|r| r.len()), Some(3));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ImageF32 {
    width: usize,
    height: usize,
    data: Vec<f32>,
}

/// The sample buffer does not have `width × height` entries (or that product overflows).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("image buffer of {len} samples does not match {width}x{height}")]
pub struct ImageShapeError {
    /// Requested width.
    pub width: usize,
    /// Requested height.
    pub height: usize,
    /// Length of the buffer given.
    pub len: usize,
}

impl ImageF32 {
    /// Wraps a row-major buffer of `width × height` samples.
    ///
    /// # Errors
    /// [`ImageShapeError`] if `data.len() != width * height` or the product overflows.
    ///
    /// ```
    /// use obscura::imageio::ImageF32;
    /// let img = ImageF32::new(2, 2, vec![0.0, 0.25, 0.5, 1.0]).unwrap();
    /// assert_eq!(img.get(1, 1), Some(1.0));
    /// assert!(ImageF32::new(2, 2, vec![0.0; 3]).is_err());
    /// ```
    pub fn new(width: usize, height: usize, data: Vec<f32>) -> Result<Self, ImageShapeError> {
        match width.checked_mul(height) {
            Some(n) if n == data.len() => Ok(Self {
                width,
                height,
                data,
            }),
            _ => Err(ImageShapeError {
                width,
                height,
                len: data.len(),
            }),
        }
    }

    /// An image with every sample equal to `value`.
    ///
    /// If `width * height` overflows `usize` (a request no allocator could serve) the result is
    /// an empty `width × 0` image.
    ///
    /// ```
    /// use obscura::imageio::ImageF32;
    /// let img = ImageF32::filled(4, 3, 0.25);
    /// assert_eq!((img.width(), img.height(), img.data().len()), (4, 3, 12));
    /// ```
    #[must_use]
    pub fn filled(width: usize, height: usize, value: f32) -> Self {
        let (height, n) = match width.checked_mul(height) {
            Some(n) => (height, n),
            None => (0, 0),
        };
        Self {
            width,
            height,
            data: vec![value; n],
        }
    }

    /// An image whose sample `(x, y)` is `f(x, y)` (an empty `width × 0` image if
    /// `width * height` overflows).
    ///
    /// ```
    /// use obscura::imageio::ImageF32;
    /// let img = ImageF32::from_fn(3, 2, |x, y| (x + 10 * y) as f32);
    /// assert_eq!(img.get(2, 1), Some(12.0));
    /// ```
    #[must_use]
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(usize, usize) -> f32) -> Self {
        let height = if width.checked_mul(height).is_some() {
            height
        } else {
            0
        };
        let mut data = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                data.push(f(x, y));
            }
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// Width in pixels.
    #[must_use]
    #[inline]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    #[inline]
    pub fn height(&self) -> usize {
        self.height
    }

    /// `true` when the image has no samples.
    #[must_use]
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// All samples, row-major.
    #[must_use]
    #[inline]
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// All samples, row-major, mutable.
    #[must_use]
    #[inline]
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// Consumes the image, returning its row-major buffer.
    #[must_use]
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// The sample at column `x`, row `y`, or `None` outside the image.
    #[must_use]
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> Option<f32> {
        if x < self.width && y < self.height {
            self.data.get(y * self.width + x).copied()
        } else {
            None
        }
    }

    /// The sample at column `x`, row `y`, mutable, or `None` outside the image.
    #[must_use]
    #[inline]
    pub fn get_mut(&mut self, x: usize, y: usize) -> Option<&mut f32> {
        if x < self.width && y < self.height {
            self.data.get_mut(y * self.width + x)
        } else {
            None
        }
    }

    /// Row `y`, or `None` outside the image.
    #[must_use]
    #[inline]
    pub fn row(&self, y: usize) -> Option<&[f32]> {
        if y < self.height {
            self.data.get(y * self.width..(y + 1) * self.width)
        } else {
            None
        }
    }

    /// Row `y`, mutable, or `None` outside the image.
    #[must_use]
    #[inline]
    pub fn row_mut(&mut self, y: usize) -> Option<&mut [f32]> {
        if y < self.height {
            self.data.get_mut(y * self.width..(y + 1) * self.width)
        } else {
            None
        }
    }
}

impl Default for ImageF32 {
    fn default() -> Self {
        Self::filled(0, 0, 0.0)
    }
}
