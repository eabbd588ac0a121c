//! The resource guard: limits checked right after parsing, before anything large is allocated
//! or computed, so an absurd scene fails at once with a message instead of exhausting memory.

/// Largest image side (pixels): PNG and the ray maps handle more, but no calibration camera
/// needs it, and it keeps `width × height` far from overflow.
pub const MAX_IMAGE_SIDE: usize = 16_384;

/// Largest image (pixels per view): 40 Mpx. The renderer keeps per scene a ray map of 12 bytes
/// per pixel corner (480 MB at the limit, three of them with chromatic aberration) and per view
/// a float plane per channel (160 MB each), so this bounds memory to a few GB.
pub const MAX_IMAGE_PIXELS: usize = 40_000_000;

/// Most views per scene: a calibration uses tens; a thousand is already far beyond any need.
pub const MAX_VIEWS: usize = 1000;

/// Most inner corners over all views (views × W·H): bounds `truth.json` to ≈ 100 MB.
pub const MAX_TOTAL_CORNERS: usize = 2_000_000;

/// Most point plus directional lights (the capacity of the core's `PhongModel`).
pub const MAX_LIGHTS: usize = 8;
