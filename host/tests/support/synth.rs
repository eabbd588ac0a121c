//! Synthetic checkerboard renders with exact ground truth, for the detector's tests and
//! benchmark.
//!
//! A board of `cols × rows` inner corners — squares of unit size in board coordinates
//! `(u, v)`, inner corner (row i, col j) at `(u, v) = (j, i)`, square `[a, a+1] × [b, b+1]` dark
//! iff `a + b` is even, so the cell inside corner 0 is dark (the detector's rule 3) — plus a
//! light margin, is mapped to the *undistorted* image by a homography `H` and then through a
//! lens (none, a radial polynomial, or an equidistant fisheye). Each pixel is the exact area
//! average over its square `[x − ½, x + ½] × [y − ½, y + ½]` (pixel centres on integers, as
//! OpenCV), computed by 16×16 stratified (jittered) supersampling wherever an edge or a corner can touch the pixel
//! (pixels whose four corners see one colour and that are > 1.5 px from every square corner
//! are uniform and take that colour directly). Then, in order: Gaussian blur, gain and offset,
//! an additive highlight blob, Gaussian noise, clipping to the code range (saturation), and
//! rounding to 8 or 16 bits.
//!
//! The truth is the exact image of each inner corner through `H` and the lens (solved by
//! Newton's method for the radial model), so it is independent of the renderer's sampling.
#![allow(dead_code, unreachable_pub)]

use obscura::imageio::ImageF32;
use obscura::random::{SplitMix64, box_muller};
use obscura::stats::ErrorStats;

/// The lens between the undistorted (pinhole) image and the rendered one, about `centre`.
#[derive(Clone, Copy, Debug)]
pub enum Lens {
    /// No distortion.
    Pinhole,
    /// `p_u = c + (p_d − c)(1 + k1 ρ² + k2 ρ⁴)`, `ρ = |p_d − c| / norm`: k1 > 0 is barrel.
    Radial { k1: f64, k2: f64, norm: f64 },
    /// Equidistant fisheye: `r_d = f θ` with `θ = atan(r_u / f)` (Kannala–Brandt with k = 0).
    Equidistant { f: f64 },
}

/// A bright additive blob (specular highlight), amplitude in 8-bit DN.
#[derive(Clone, Copy, Debug)]
pub struct Highlight {
    pub centre: [f64; 2],
    pub radius: f64,
    pub amplitude: f64,
}

/// Everything that defines a render.
#[derive(Clone, Debug)]
pub struct Scene {
    pub width: usize,
    pub height: usize,
    pub cols: usize,
    pub rows: usize,
    /// Board (u, v, 1) → undistorted image (homogeneous), row-major.
    pub h: [[f64; 3]; 3],
    pub lens: Lens,
    pub centre: [f64; 2],
    /// Radiances in 8-bit DN.
    pub dark: f64,
    pub light: f64,
    pub background: f64,
    /// Light margin around the squares (board units).
    pub margin: f64,
    pub supersample: usize,
    pub blur_sigma: f64,
    /// Noise standard deviation (8-bit DN).
    pub noise: f64,
    pub gain: f64,
    pub offset: f64,
    pub highlight: Option<Highlight>,
    /// 8 or 16.
    pub bits: u8,
    pub seed: u64,
}

/// A render and its truth.
pub struct Render {
    /// Full scale 1.0 (255 DN for 8 bits).
    pub image: ImageF32,
    /// Row-major inner corners (row i, col j) → index i·cols + j.
    pub truth: Vec<[f64; 2]>,
}

/// 3×3 product.
pub fn mul3(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// Inverse of a 3×3 matrix by the adjugate.
pub fn inv3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[j][i] = c(i, j) / det;
        }
    }
    out
}

/// A homography from a camera looking at the board: focal length `f` (px), principal point
/// `pp`, the board centred at distance `z` (in board units) rotated by `tilt_x`, `tilt_y`
/// (rad, about the board's centre) and `roll` (rad, in the image plane), shifted by
/// `shift` (board units, in the camera frame).
pub fn camera_homography(
    cols: usize,
    rows: usize,
    f: f64,
    pp: [f64; 2],
    z: f64,
    tilt_x: f64,
    tilt_y: f64,
    roll: f64,
    shift: [f64; 2],
) -> [[f64; 3]; 3] {
    let (sx, cx) = tilt_x.sin_cos();
    let (sy, cy) = tilt_y.sin_cos();
    let (sr, cr) = roll.sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]];
    let ry = [[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]];
    let rz = [[cr, -sr, 0.0], [sr, cr, 0.0], [0.0, 0.0, 1.0]];
    let r = mul3(&rz, &mul3(&rx, &ry));
    let (u0, v0) = ((cols as f64 - 1.0) / 2.0, (rows as f64 - 1.0) / 2.0);
    // Board (u, v, 1) → camera: r1·(u − u0) + r2·(v − v0) + t.
    let t = [shift[0], shift[1], z];
    let m = [
        [r[0][0], r[0][1], t[0] - r[0][0] * u0 - r[0][1] * v0],
        [r[1][0], r[1][1], t[1] - r[1][0] * u0 - r[1][1] * v0],
        [r[2][0], r[2][1], t[2] - r[2][0] * u0 - r[2][1] * v0],
    ];
    let k = [[f, 0.0, pp[0]], [0.0, f, pp[1]], [0.0, 0.0, 1.0]];
    mul3(&k, &m)
}

impl Scene {
    /// A sharp, noiseless 8-bit pinhole render of a `cols × rows` board through `h`.
    pub fn new(width: usize, height: usize, cols: usize, rows: usize, h: [[f64; 3]; 3]) -> Self {
        Self {
            width,
            height,
            cols,
            rows,
            h,
            lens: Lens::Pinhole,
            centre: [(width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0],
            dark: 30.0,
            light: 220.0,
            background: 110.0,
            margin: 0.6,
            supersample: 16,
            blur_sigma: 0.0,
            noise: 0.0,
            gain: 1.0,
            offset: 0.0,
            highlight: None,
            bits: 8,
            seed: 1,
        }
    }

    /// Rendered (distorted) → undistorted position, `None` beyond the lens' field.
    pub fn undistort(&self, p: [f64; 2]) -> Option<[f64; 2]> {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let s = match self.lens {
            Lens::Pinhole => 1.0,
            Lens::Radial { k1, k2, norm } => {
                let r2 = (dx * dx + dy * dy) / (norm * norm);
                1.0 + k1 * r2 + k2 * r2 * r2
            }
            Lens::Equidistant { f } => {
                let rd = dx.hypot(dy);
                let theta = rd / f;
                if theta >= 1.5 {
                    return None;
                }
                if rd < 1e-12 {
                    1.0
                } else {
                    f * theta.tan() / rd
                }
            }
        };
        Some([self.centre[0] + dx * s, self.centre[1] + dy * s])
    }

    /// Undistorted → rendered position.
    pub fn distort(&self, p: [f64; 2]) -> [f64; 2] {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let ru = dx.hypot(dy);
        if ru < 1e-12 {
            return p;
        }
        let rd = match self.lens {
            Lens::Pinhole => ru,
            Lens::Radial { k1, k2, norm } => {
                // Solve ru = rd (1 + k1 (rd/n)² + k2 (rd/n)⁴) by Newton from rd = ru.
                let mut rd = ru;
                for _ in 0..60 {
                    let q = rd / norm;
                    let q2 = q * q;
                    let g = rd * (1.0 + k1 * q2 + k2 * q2 * q2) - ru;
                    let dg = 1.0 + 3.0 * k1 * q2 + 5.0 * k2 * q2 * q2;
                    let step = g / dg;
                    rd -= step;
                    if step.abs() < 1e-13 * ru.max(1.0) {
                        break;
                    }
                }
                rd
            }
            Lens::Equidistant { f } => f * (ru / f).atan(),
        };
        [self.centre[0] + dx * rd / ru, self.centre[1] + dy * rd / ru]
    }

    /// Board (u, v) → rendered image.
    pub fn project(&self, u: f64, v: f64) -> [f64; 2] {
        let h = &self.h;
        let x = h[0][0] * u + h[0][1] * v + h[0][2];
        let y = h[1][0] * u + h[1][1] * v + h[1][2];
        let w = h[2][0] * u + h[2][1] * v + h[2][2];
        self.distort([x / w, y / w])
    }

    /// Exact inner-corner positions, row-major.
    pub fn truth(&self) -> Vec<[f64; 2]> {
        let mut t = Vec::with_capacity(self.cols * self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t.push(self.project(j as f64, i as f64));
            }
        }
        t
    }

    /// Radiance (8-bit DN) at a rendered-image point.
    fn radiance(&self, hinv: &[[f64; 3]; 3], p: [f64; 2]) -> f64 {
        let Some(q) = self.undistort(p) else {
            return self.background;
        };
        let x = hinv[0][0] * q[0] + hinv[0][1] * q[1] + hinv[0][2];
        let y = hinv[1][0] * q[0] + hinv[1][1] * q[1] + hinv[1][2];
        let w = hinv[2][0] * q[0] + hinv[2][1] * q[1] + hinv[2][2];
        // w = 1 / depth of the board point on this ray: ≤ 0 behind the camera.
        if !(w > 1e-300) {
            return self.background;
        }
        let (u, v) = (x / w, y / w);
        let (c, r) = (self.cols as f64, self.rows as f64);
        let m = self.margin;
        if u < -1.0 - m
            || v < -1.0 - m
            || u > c + m
            || v > r + m
            || !u.is_finite()
            || !v.is_finite()
        {
            return self.background;
        }
        if u < -1.0 || v < -1.0 || u > c || v > r {
            return self.light;
        }
        if (u.floor() as i64 + v.floor() as i64).rem_euclid(2) == 0 {
            self.dark
        } else {
            self.light
        }
    }

    /// Renders the scene.
    pub fn render(&self) -> Render {
        let (w, h) = (self.width, self.height);
        let hinv = inv3(&self.h);
        // Radiance at pixel corners (x − ½, y − ½).
        let mut corner = vec![0.0f64; (w + 1) * (h + 1)];
        for y in 0..=h {
            for x in 0..=w {
                corner[y * (w + 1) + x] = self.radiance(&hinv, [x as f64 - 0.5, y as f64 - 0.5]);
            }
        }
        // Pixels near a square corner always get supersampled.
        let mut near = vec![false; w * h];
        let (m, c, r) = (self.margin, self.cols as i64, self.rows as i64);
        let mut mark = |p: [f64; 2]| {
            if !p[0].is_finite() || !p[1].is_finite() {
                return;
            }
            let (x0, x1) = ((p[0] - 1.5).floor() as i64, (p[0] + 1.5).ceil() as i64);
            let (y0, y1) = ((p[1] - 1.5).floor() as i64, (p[1] + 1.5).ceil() as i64);
            for y in y0.max(0)..=y1.min(h as i64 - 1) {
                for x in x0.max(0)..=x1.min(w as i64 - 1) {
                    near[y as usize * w + x as usize] = true;
                }
            }
        };
        for v in -1..=r {
            for u in -1..=c {
                mark(self.project(u as f64, v as f64));
            }
        }
        for (u, v) in [
            (-1.0 - m, -1.0 - m),
            (c as f64 + m, -1.0 - m),
            (-1.0 - m, r as f64 + m),
            (c as f64 + m, r as f64 + m),
        ] {
            mark(self.project(u, v));
        }
        let n = self.supersample.max(1);
        let mut img = vec![0.0f64; w * h];
        for y in 0..h {
            for x in 0..w {
                let k = y * (w + 1) + x;
                let cs = [
                    corner[k],
                    corner[k + 1],
                    corner[k + w + 1],
                    corner[k + w + 2],
                ];
                let uniform = cs.iter().all(|&v| v == cs[0]) && !near[y * w + x];
                img[y * w + x] = if uniform {
                    cs[0]
                } else {
                    // Stratified jittered samples: one per cell of an n × n grid, at a
                    // pseudo-random place in its cell, so that edges aligned with the pixel
                    // grid are not quantised to 1/n px (a regular grid would bias them by up
                    // to 1/(2n) px, the same way in every row).
                    let mut rng = SplitMix64::new(((y * w + x) as u64) ^ 0x5DEE_CE66_D1CE_4E5B);
                    let mut acc = 0.0;
                    for sy in 0..n {
                        for sx in 0..n {
                            let px = x as f64 - 0.5 + (sx as f64 + rng.next_f64_open()) / n as f64;
                            let py = y as f64 - 0.5 + (sy as f64 + rng.next_f64_open()) / n as f64;
                            acc += self.radiance(&hinv, [px, py]);
                        }
                    }
                    acc / (n * n) as f64
                };
            }
        }
        if self.blur_sigma > 0.0 {
            img = gaussian_blur(&img, w, h, self.blur_sigma);
        }
        let full = if self.bits == 16 { 65535.0 } else { 255.0 };
        let dn_scale = full / 255.0;
        let mut rng = SplitMix64::new(self.seed);
        let data: Vec<f32> = img
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                let (x, y) = ((k % w) as f64, (k / w) as f64);
                let mut dn = self.gain * v + self.offset;
                if let Some(hl) = self.highlight {
                    let d2 = (x - hl.centre[0]).powi(2) + (y - hl.centre[1]).powi(2);
                    dn += hl.amplitude * (-d2 / (2.0 * hl.radius * hl.radius)).exp();
                }
                if self.noise > 0.0 {
                    dn += self.noise * gauss(&mut rng);
                }
                let code = (dn * dn_scale).round().clamp(0.0, full);
                (code / full) as f32
            })
            .collect();
        Render {
            image: ImageF32::new(w, h, data).expect("shape"),
            truth: self.truth(),
        }
    }
}

/// Separable Gaussian blur (radius 4σ, replicated borders).
pub fn gaussian_blur(src: &[f64], w: usize, h: usize, sigma: f64) -> Vec<f64> {
    let r = (4.0 * sigma).ceil() as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|d| (-(d * d) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let s: f64 = k.iter().sum();
    let k: Vec<f64> = k.iter().map(|v| v / s).collect();
    let mut tmp = vec![0.0; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for (t, kv) in k.iter().enumerate() {
                let xx = (x as i64 + t as i64 - r).clamp(0, w as i64 - 1) as usize;
                acc += kv * src[y * w + xx];
            }
            tmp[y * w + x] = acc;
        }
    }
    let mut out = vec![0.0; w * h];
    for y in 0..h {
        for (t, kv) in k.iter().enumerate() {
            let yy = (y as i64 + t as i64 - r).clamp(0, h as i64 - 1) as usize;
            for x in 0..w {
                out[y * w + x] += kv * tmp[yy * w + x];
            }
        }
    }
    out
}

/// A standard normal deviate for the fixtures: [`box_muller`] of two
/// [`SplitMix64::next_f64_open`] uniforms (the fixtures' stream since they were written).
pub fn gauss(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.next_f64_open();
    box_muller(u1, rng.next_f64_open()).0
}

/// The project's "clean default scene" stand-in: 1280×960, a 9×6 board (≈ 75 px squares) at
/// a moderate tilt, moderate barrel distortion (corners of the frame move ≈ 25 px), sharp,
/// noiseless, 8-bit. `variant` shifts the pose so successive variants put the corners at
/// different sub-pixel phases.
pub fn default_scene(variant: u64) -> Scene {
    let (w, h) = (1280, 960);
    let dv = variant as f64;
    let hm = camera_homography(
        9,
        6,
        1100.0,
        [639.5, 479.5],
        13.0 + 0.37 * (dv % 3.0),
        0.25 + 0.05 * (dv % 2.0),
        -0.3 + 0.07 * (dv % 4.0),
        0.1 + 0.13 * dv,
        [0.113 * dv % 0.7, -0.071 * dv % 0.5],
    );
    let mut s = Scene::new(w, h, 9, 6, hm);
    s.lens = Lens::Radial {
        k1: 0.06,
        k2: 0.0,
        norm: 800.0,
    };
    s.seed = 1000 + variant;
    s
}

/// Matches each truth point to the nearest detected point; returns (dx, dy) per truth point
/// when the matching is one-to-one.
pub fn match_errors(truth: &[[f64; 2]], found: &[[f64; 2]]) -> Option<Vec<[f64; 2]>> {
    let mut used = vec![false; found.len()];
    let mut out = Vec::with_capacity(truth.len());
    for t in truth {
        let (k, _) = found
            .iter()
            .enumerate()
            .map(|(k, f)| (k, (f[0] - t[0]).hypot(f[1] - t[1])))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        if used[k] {
            return None;
        }
        used[k] = true;
        out.push([found[k][0] - t[0], found[k][1] - t[1]]);
    }
    Some(out)
}

/// (RMS, mean, max) of error lengths and the mean error vector.
pub fn error_stats(errs: &[[f64; 2]]) -> (f64, f64, f64, [f64; 2]) {
    let n = errs.len().max(1) as f64;
    let stats = ErrorStats::of_vectors(errs);
    let mean = errs.iter().map(|e| e[0].hypot(e[1])).sum::<f64>() / n;
    let bias = [
        errs.iter().map(|e| e[0]).sum::<f64>() / n,
        errs.iter().map(|e| e[1]).sum::<f64>() / n,
    ];
    (stats.rms, mean, stats.max, bias)
}
