//! Borrowed views of caller-owned frame buffers: `width × height` pixels, rows `stride`
//! pixels apart (row y starts at `y · stride`), pixel (x, y) at `y · stride + x`.

use crate::error::{Error, Result};

/// Checks a buffer of `len` pixels for a `width × height` view with `stride`.
fn check(len: usize, width: u32, height: u32, stride: u32) -> Result<()> {
    if width == 0 || height == 0 || stride < width {
        return Err(Error::InvalidParameter);
    }
    let needed = (height as usize - 1)
        .checked_mul(stride as usize)
        .and_then(|n| n.checked_add(width as usize))
        .ok_or(Error::LengthMismatch)?;
    if len < needed {
        return Err(Error::LengthMismatch);
    }
    Ok(())
}

/// A read-only frame.
#[derive(Clone, Copy, Debug)]
pub struct Image<'a, P> {
    data: &'a [P],
    width: u32,
    height: u32,
    stride: u32,
}

impl<'a, P: Copy> Image<'a, P> {
    /// A view of `data` as a `width × height` frame with rows `stride` pixels apart.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a zero size or `stride < width`,
    /// [`Error::LengthMismatch`] if `data` is too short.
    pub fn try_new(data: &'a [P], width: u32, height: u32, stride: u32) -> Result<Self> {
        check(data.len(), width, height, stride)?;
        Ok(Self {
            data,
            width,
            height,
            stride,
        })
    }

    /// Width (px).
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height (px).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The 2×2 block `[(x, y), (x+1, y), (x, y+1), (x+1, y+1)]` when all four are inside the
    /// frame (the common case of an interpolation, read with one bounds check).
    #[inline]
    #[must_use]
    pub fn block(&self, x: i32, y: i32) -> Option<[P; 4]> {
        let (x, y) = (u32::try_from(x).ok()?, u32::try_from(y).ok()?);
        if x + 1 >= self.width || y + 1 >= self.height {
            return None;
        }
        let start = y as usize * self.stride as usize + x as usize;
        let s = self.stride as usize;
        match self.data.get(start..start + s + 2)? {
            [p00, p10, .., p01, p11] => Some([*p00, *p10, *p01, *p11]),
            _ => None,
        }
    }

    /// The pixel at (x, y), or `None` outside the frame.
    #[inline]
    #[must_use]
    pub fn get(&self, x: i32, y: i32) -> Option<P> {
        let (x, y) = (u32::try_from(x).ok()?, u32::try_from(y).ok()?);
        if x >= self.width || y >= self.height {
            return None;
        }
        self.data
            .get(y as usize * self.stride as usize + x as usize)
            .copied()
    }
}

/// A writable frame.
#[derive(Debug)]
pub struct ImageMut<'a, P> {
    data: &'a mut [P],
    width: u32,
    height: u32,
    stride: u32,
}

impl<'a, P: Copy> ImageMut<'a, P> {
    /// A writable view of `data` (as [`Image::try_new`]).
    ///
    /// # Errors
    /// As [`Image::try_new`].
    pub fn try_new(data: &'a mut [P], width: u32, height: u32, stride: u32) -> Result<Self> {
        check(data.len(), width, height, stride)?;
        Ok(Self {
            data,
            width,
            height,
            stride,
        })
    }

    /// Width (px).
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height (px).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Sets the pixel at (x, y); outside the frame it does nothing (callers iterate over
    /// the frame, so this never happens).
    #[inline]
    pub fn set(&mut self, x: u32, y: u32, value: P) {
        if x < self.width
            && y < self.height
            && let Some(p) = self
                .data
                .get_mut(y as usize * self.stride as usize + x as usize)
        {
            *p = value;
        }
    }
}
