//! The compact map: source positions at the nodes of a grid of step S = 2^k output pixels,
//! interpolated bilinearly per output pixel in integer arithmetic.
//!
//! # Layout
//! For an output of W × H pixels and step S, node (j, i) holds the fixed-point source position
//! of output pixel (j·S, i·S), for j ∈ [0, C) and i ∈ [0, R) with C = ⌈(W−1)/S⌉ + 1 and
//! R = ⌈(H−1)/S⌉ + 1 ([`node_grid`]): the last column and row of nodes lie at or beyond the
//! last pixel, so every pixel is inside a cell. Nodes are stored row-major, `C·R` of them,
//! 8 bytes each; a node without a source position is [`SourceNode::NONE`].
//!
//! # Interpolation
//! Pixel (x, y) lies in cell (j, i) = (x >> k, y >> k) at offsets (a, b) = (x, y) mod S.
//! First down the cell's two columns, then across, each stage rounded back to 1/256 px:
//! `q(t) = (q₀·S + (q₁ − q₀)·t + S/2) >> k`. The two roundings add at most 1/256 px to the
//! error of bilinear interpolation itself, which is what [`compact_map_error`] reports. A pixel
//! whose cell has a corner without a source position has none.

use super::fixed;
use super::mapping::SourceMapping;
use crate::error::{Error, Result};
use crate::math::Real;

/// Smallest and largest map step exponents: S = 2¹ … 2⁶ (2 to 64 px).
pub const STEP_LOG2_RANGE: (u32, u32) = (1, 6);

/// The fixed-point source position of one node.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SourceNode {
    /// u · 256.
    pub u: i32,
    /// v · 256.
    pub v: i32,
}

impl SourceNode {
    /// A node without a source position (both coordinates `i32::MIN`, outside
    /// [`fixed::MAX_ABS_PX`]).
    pub const NONE: Self = Self {
        u: i32::MIN,
        v: i32::MIN,
    };

    /// `true` unless this is [`SourceNode::NONE`].
    #[inline]
    #[must_use]
    pub fn is_some(self) -> bool {
        self.u != i32::MIN
    }
}

/// `(C, R)`: the node columns and rows of a map of `width × height` with step 2^`step_log2`
/// (module docs), or `None` for a zero size or a step outside [`STEP_LOG2_RANGE`].
#[must_use]
pub fn node_grid(width: u32, height: u32, step_log2: u32) -> Option<(u32, u32)> {
    let (lo, hi) = STEP_LOG2_RANGE;
    if width == 0 || height == 0 || !(lo..=hi).contains(&step_log2) {
        return None;
    }
    let step = 1u32 << step_log2;
    let n = |len: u32| (len - 1).div_ceil(step) + 1;
    Some((n(width), n(height)))
}

/// A compact map borrowed from its node table.
#[derive(Clone, Copy, Debug)]
pub struct CompactMap<'a> {
    nodes: &'a [SourceNode],
    width: u32,
    height: u32,
    step_log2: u32,
    cols: u32,
}

impl<'a> CompactMap<'a> {
    /// The map of a `width × height` output with step 2^`step_log2` over `nodes`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a zero size or a step outside [`STEP_LOG2_RANGE`],
    /// [`Error::LengthMismatch`] unless `nodes` has exactly C·R entries.
    pub fn try_new(
        nodes: &'a [SourceNode],
        width: u32,
        height: u32,
        step_log2: u32,
    ) -> Result<Self> {
        let (cols, rows) = node_grid(width, height, step_log2).ok_or(Error::InvalidParameter)?;
        if nodes.len() != cols as usize * rows as usize {
            return Err(Error::LengthMismatch);
        }
        Ok(Self {
            nodes,
            width,
            height,
            step_log2,
            cols,
        })
    }

    /// Output width (px).
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Output height (px).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// log₂ of the step.
    #[must_use]
    pub fn step_log2(&self) -> u32 {
        self.step_log2
    }

    /// The node table.
    #[must_use]
    pub fn nodes(&self) -> &'a [SourceNode] {
        self.nodes
    }

    fn node(&self, j: u32, i: u32) -> SourceNode {
        self.nodes
            .get(i as usize * self.cols as usize + j as usize)
            .copied()
            .unwrap_or(SourceNode::NONE)
    }

    /// The interpolated fixed-point source position of every output pixel of the rows `rows`
    /// (clamped to the output), row by row, left to right: `f(x, y, Some((u, v)))`, or `None`
    /// for a pixel without one.
    pub fn for_each_source(
        &self,
        rows: core::ops::Range<u32>,
        mut f: impl FnMut(u32, u32, Option<(i32, i32)>),
    ) {
        let k = self.step_log2;
        let step = 1u32 << k;
        let half = 1i32 << (k - 1);
        let lerp = |q0: i32, q1: i32, t: i32| (q0 * (1 << k) + (q1 - q0) * t + half) >> k;
        // A cell column's edge at row offset b: the node pair interpolated down, or None.
        // On a node row (b = 0) only that row's node counts: the last row has no row below.
        let column = |j: u32, i: u32, b: i32| {
            let n0 = self.node(j, i);
            if b == 0 {
                return n0.is_some().then_some((n0.u, n0.v));
            }
            let n1 = self.node(j, i + 1);
            (n0.is_some() && n1.is_some()).then(|| (lerp(n0.u, n1.u, b), lerp(n0.v, n1.v, b)))
        };
        for y in rows.start..rows.end.min(self.height) {
            let (i, b) = (y >> k, (y & (step - 1)) as i32);
            let mut left = column(0, i, b);
            let mut x = 0;
            for j in 0..self.cols.saturating_sub(1) {
                let right = column(j + 1, i, b);
                let end = ((j + 1) << k).min(self.width);
                match (left, right) {
                    (Some((u0, v0)), Some((u1, v1))) => {
                        while x < end {
                            let a = (x & (step - 1)) as i32;
                            f(x, y, Some((lerp(u0, u1, a), lerp(v0, v1, a))));
                            x += 1;
                        }
                    }
                    _ => {
                        while x < end {
                            f(x, y, None);
                            x += 1;
                        }
                    }
                }
                left = right;
            }
            // A one-pixel-wide output has a single node column.
            while x < self.width {
                f(x, y, left);
                x += 1;
            }
        }
    }
}

/// Why a map could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MapError {
    /// A zero size or a step outside [`STEP_LOG2_RANGE`].
    InvalidGrid,
    /// The node buffer does not have C·R entries (the count it needs is given).
    WrongNodeCount {
        /// C·R.
        needed: u32,
    },
}

/// Fills `nodes` with the source positions of `mapping` at the grid nodes of a
/// `width × height` output with step 2^`step_log2`; returns how many nodes have none.
///
/// # Errors
/// [`MapError`] for an invalid grid or a node buffer of the wrong size (nothing is written).
pub fn build_compact_map<S: Real, M: SourceMapping<S>>(
    mapping: &M,
    nodes: &mut [SourceNode],
    width: u32,
    height: u32,
    step_log2: u32,
) -> core::result::Result<u32, MapError> {
    let (cols, rows) = node_grid(width, height, step_log2).ok_or(MapError::InvalidGrid)?;
    let needed = cols * rows;
    if nodes.len() != needed as usize {
        return Err(MapError::WrongNodeCount { needed });
    }
    let mut missing = 0;
    for i in 0..rows {
        for j in 0..cols {
            let (x, y) = (f64::from(j << step_log2), f64::from(i << step_log2));
            let node = mapping
                .source_pixel(S::from_f64(x), S::from_f64(y))
                .ok()
                .and_then(|p| fixed::from_real(p.x).zip(fixed::from_real(p.y)))
                .map_or(SourceNode::NONE, |(u, v)| SourceNode { u, v });
            missing += u32::from(!node.is_some());
            if let Some(slot) = nodes.get_mut((i * cols + j) as usize) {
                *slot = node;
            }
        }
    }
    Ok(missing)
}

/// The error of `map` against the exact `mapping` (f64) over every output pixel where both
/// have a source position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MapErrorStats {
    /// Largest distance (px) between the map's and the exact source position.
    pub max_px: f64,
    /// Root mean square of that distance (px).
    pub rms_px: f64,
    /// Pixels compared.
    pub compared: u32,
    /// Pixels where exactly one of the two has a source position.
    pub disagreeing: u32,
}

/// Measures `map` against `mapping` ([`MapErrorStats`]); needs f64 as a [`Real`] (feature
/// `libm`).
#[cfg(feature = "libm")]
pub fn compact_map_error<M: SourceMapping<f64>>(
    map: &CompactMap<'_>,
    mapping: &M,
) -> MapErrorStats {
    let mut stats = MapErrorStats::default();
    let mut sum_sq = 0.0;
    map.for_each_source(0..map.height(), |x, y, q| {
        let exact = mapping.source_pixel(f64::from(x), f64::from(y)).ok();
        match (q, exact) {
            (Some((u, v)), Some(p)) => {
                let d = libm::hypot(fixed::to_px(u) - p.x, fixed::to_px(v) - p.y);
                stats.max_px = stats.max_px.max(d);
                sum_sq += d * d;
                stats.compared += 1;
            }
            (None, None) => {}
            _ => stats.disagreeing += 1,
        }
    });
    if stats.compared > 0 {
        stats.rms_px = libm::sqrt(sum_sq / f64::from(stats.compared));
    }
    stats
}
