//! The detector on the hard bundled scenes of issue 12 (item 5), against their exact truth:
//! `fisheye-closeup`, `steep-tilt`, `partial-border` and `fisheye-twin` (calib-data/scenes/).
//!
//! Each scene is rendered in-process, its truth written to a temporary `truth.json` and read
//! back (the file the renderer ships is the reference), and every view detected with the
//! default detector. Per scene:
//! * every board with at least `min_corners` detectable corners is found, where a corner is
//!   detectable when truth.json marks it visible and it lies more than [`BORDER_MARGIN_PX`]
//!   inside the image;
//! * every detectable corner of such a board is recalled (100 %);
//! * RMS ≤ [`CLEAN_RMS_PX`] against the truth (the scenes are clean: no blur, no noise);
//! * no corner has a wrong board index: ONE rigid relabelling of the board grid (a rotation by
//!   k·90° plus an integer shift, never a mirror — the partial-board rule of
//!   `obscura::detect`) maps every detected index to the true index of the corner it lies on,
//!   and a full board is labelled exactly as the truth when W + H is odd (up to the half turn
//!   that keeps the colours when W + H is even);
//! * no detected corner lies away from every true corner (more than [`MATCH_RADIUS_PX`]).
//!
//! The checker itself is tested on labels made from the truth (shifted and turned: accepted;
//! mirrored or with one index swapped: rejected) and on the full-board `default` and
//! `wide-fisheye` scenes, which the detector passes.
//!
//! Run: `cargo test --release -p obscura --test detect_hard_scenes -- --nocapture` (prints one
//! line per scene and one per failing view).

mod render_support;

use std::collections::HashMap;

use obscura::detect::{BoardCorners, BoardIndex, BoardSize, DEFAULT_MIN_CORNERS, Detector};
use obscura::formats::truth_json::{TruthFile, TruthView, build, read_truth, to_json};
use obscura::render::Renderer;
use obscura::scene::load_scene;
use render_support::bundled;

/// A corner this close to the image border (px) is not required: the detector's documented
/// reach (its smallest clipped refinement window with its move margin, 3.5 px).
const BORDER_MARGIN_PX: f64 = obscura::detect::BORDER_REACH_PX;
/// Corners the detector is known to miss, by (scene, view, true corner index), each with its
/// reason. They are not counted as detectable; the test fails if one of them *is* found (the
/// list must then shrink), so it records exactly what the detector cannot do yet. Empty: the
/// last entry (steep-tilt view 4, corner 0, the outer corner of a board tilted ≈ 72°) is found
/// since the probe's ring test also tries the cell's height (`obscura::detect`, grid
/// completion).
const KNOWN_MISSES: &[(&str, usize, usize)] = &[];
/// Corner RMS against the truth on the clean scenes (issue 12's acceptance).
const CLEAN_RMS_PX: f64 = 0.03;
/// A detected corner is "on" a true corner when within this distance: 15× the RMS target,
/// far below any square (≥ 9 px in these scenes), so a corner is never matched to its
/// neighbour.
const MATCH_RADIUS_PX: f64 = 0.5;

/// The four quarter turns of the grid (row, col) → (row', col'), k = 0..4, never a mirror.
fn turn(k: usize, (r, c): (i64, i64)) -> (i64, i64) {
    match k % 4 {
        0 => (r, c),
        1 => (c, -r),
        2 => (-r, -c),
        _ => (-c, r),
    }
}

/// A rigid relabelling of the board grid: quarter turns k (see [`turn`]) then a shift
/// (rows, cols).
type Relabel = (usize, (i64, i64));

/// What one view's detection did against its truth.
#[derive(Debug, Default)]
struct ViewCheck {
    /// Detectable corners (visible, more than the border margin inside the image).
    detectable: usize,
    /// Whether the board is required (detectable ≥ min_corners).
    required: bool,
    /// Whether the detector reported a board.
    found: bool,
    /// The detector's reason when it did not.
    reason: String,
    /// Corners reported.
    reported: usize,
    /// Detectable corners that a reported corner lies on.
    recalled: usize,
    /// Corners of [`KNOWN_MISSES`] that were found after all.
    known_found: usize,
    /// Reported corners farther than the match radius from every true corner.
    misplaced: usize,
    /// Reported corners whose index disagrees with the best rigid relabelling.
    wrong_index: usize,
    /// The relabelling found, if any corner matched.
    relabel: Option<Relabel>,
    /// Sum of squared distances of the matched corners to their true corners, and their count.
    sum2: f64,
    matched: usize,
    /// A full board whose labelling differs from the truth where it must not.
    full_label_mismatch: bool,
}

impl ViewCheck {
    fn failures(&self) -> Vec<String> {
        let mut f = Vec::new();
        if self.required && !self.found {
            f.push(format!(
                "board not found ({} detectable corners): {}",
                self.detectable, self.reason
            ));
        }
        if self.required && self.found && self.recalled < self.detectable {
            f.push(format!(
                "recalled {} of {} detectable corners ({} reported)",
                self.recalled, self.detectable, self.reported
            ));
        }
        if self.misplaced > 0 {
            f.push(format!(
                "{} reported corners lie on no true corner (> {MATCH_RADIUS_PX} px)",
                self.misplaced
            ));
        }
        if self.wrong_index > 0 {
            f.push(format!(
                "{} corners with a wrong board index (best rigid relabelling: {:?})",
                self.wrong_index, self.relabel
            ));
        }
        if self.full_label_mismatch {
            f.push(format!(
                "full board labelled {:?} (quarter turns, shift) instead of the truth's",
                self.relabel
            ));
        }
        f
    }
}

/// Checks a detection result (or its absence) of one view against the truth of that view.
fn check_view(
    view: &TruthView,
    board: BoardSize,
    image_size: [usize; 2],
    min_corners: usize,
    known_misses: &[usize],
    result: Result<&BoardCorners, String>,
) -> ViewCheck {
    let (w, h) = (board.cols(), board.rows());
    let [iw, ih] = image_size.map(|v| v as f64);
    let detectable: Vec<bool> = view
        .corners
        .iter()
        .zip(&view.visible)
        .enumerate()
        .map(|(i, (c, &vis))| {
            vis && !known_misses.contains(&i)
                && c.is_some_and(|[x, y]| {
                    x >= -0.5 + BORDER_MARGIN_PX
                        && x <= iw - 0.5 - BORDER_MARGIN_PX
                        && y >= -0.5 + BORDER_MARGIN_PX
                        && y <= ih - 0.5 - BORDER_MARGIN_PX
                })
        })
        .collect();
    let n_detectable = detectable.iter().filter(|&&d| d).count();
    let mut out = ViewCheck {
        detectable: n_detectable,
        required: n_detectable >= min_corners,
        ..ViewCheck::default()
    };
    let found = match result {
        Ok(b) => b,
        Err(reason) => {
            out.reason = reason;
            return out;
        }
    };
    out.found = true;
    out.reported = found.corners.len();
    // Each reported corner → the nearest true corner (any corner with a pixel: a corner just
    // outside the visible area still names the index it would have).
    let mut pairs: Vec<((i64, i64), (i64, i64))> = Vec::new();
    let mut on_true = vec![false; w * h];
    for (idx, c) in found.iter() {
        let nearest = view
            .corners
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                t.map(|[x, y]| (i, (c.position[0] - x).powi(2) + (c.position[1] - y).powi(2)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((i, d2)) if d2.sqrt() <= MATCH_RADIUS_PX => {
                on_true[i] = true;
                out.sum2 += d2;
                out.matched += 1;
                let t = ((i / w) as i64, (i % w) as i64);
                pairs.push(((idx.row as i64, idx.col as i64), t));
            }
            _ => out.misplaced += 1,
        }
    }
    out.recalled = detectable
        .iter()
        .zip(&on_true)
        .filter(|&(&d, &o)| d && o)
        .count();
    out.known_found = known_misses
        .iter()
        .filter(|&&i| on_true.get(i).copied().unwrap_or(false))
        .count();
    // The best rigid relabelling: for each quarter turn the most common shift.
    let mut best: Option<(usize, Relabel)> = None;
    for k in 0..4 {
        let mut votes: HashMap<(i64, i64), usize> = HashMap::new();
        for &(d, t) in &pairs {
            let r = turn(k, d);
            *votes.entry((t.0 - r.0, t.1 - r.1)).or_default() += 1;
        }
        if let Some((&shift, &n)) = votes
            .iter()
            .max_by_key(|&(s, &n)| (n, std::cmp::Reverse(*s)))
            && best.is_none_or(|(m, _)| n > m)
        {
            best = Some((n, (k, shift)));
        }
    }
    if let Some((agree, relabel)) = best {
        out.wrong_index = pairs.len() - agree;
        out.relabel = Some(relabel);
        if found.is_full() && out.wrong_index == 0 {
            let identity = (0, (0, 0));
            let half_turn = (2, (h as i64 - 1, w as i64 - 1));
            let allowed = relabel == identity || ((w + h) % 2 == 0 && relabel == half_turn);
            out.full_label_mismatch = !allowed;
        }
    }
    out
}

/// A scene's figures.
#[derive(Debug, Default)]
struct SceneCheck {
    views: usize,
    required: usize,
    found_required: usize,
    found_extra: usize,
    detectable: usize,
    recalled: usize,
    wrong_index: usize,
    misplaced: usize,
    sum2: f64,
    matched: usize,
    failures: Vec<String>,
}

impl SceneCheck {
    fn rms(&self) -> f64 {
        if self.matched == 0 {
            f64::NAN
        } else {
            (self.sum2 / self.matched as f64).sqrt()
        }
    }

    fn summary(&self, name: &str) -> String {
        format!(
            "{name}: {} views; boards found {}/{} required (+{} below min_corners); corners \
             recalled {}/{}; RMS {:.4} px over {} matched; wrong indices {}; misplaced {}",
            self.views,
            self.found_required,
            self.required,
            self.found_extra,
            self.recalled,
            self.detectable,
            self.rms(),
            self.matched,
            self.wrong_index,
            self.misplaced
        )
    }
}

/// Renders every `step`-th view of a bundled scene, writes and re-reads its truth.json, detects
/// every view and checks it.
fn run_scene(name: &str, step: usize) -> SceneCheck {
    let scene = load_scene(&bundled(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let renderer = Renderer::new(&scene).expect("renderer");
    let names: Vec<String> = (0..scene.views.len())
        .map(|k| format!("view_{k:03}.png"))
        .collect();
    let dir = tempfile::tempdir().expect("temp dir");
    let truth_path = dir.path().join("truth.json");
    let built = build(&scene, renderer.plan(), &names).expect("truth");
    std::fs::write(&truth_path, to_json(&built)).expect("write truth.json");
    let truth: TruthFile = read_truth(&truth_path).unwrap_or_else(|e| panic!("{e}"));
    let [w, h] = truth.board.inner_corners;
    let board = BoardSize::new(w, h).expect("board");
    let mut detector = Detector::default();
    let min_corners = detector.settings().min_corners;
    assert_eq!(min_corners, DEFAULT_MIN_CORNERS);
    let mut s = SceneCheck::default();
    for k in (0..scene.views.len()).step_by(step) {
        let img = renderer
            .render_view(k, &|_| {})
            .unwrap_or_else(|e| panic!("{name} view {k}: render: {e}"))
            .to_grey();
        let result = detector.detect(&img, board);
        let view = &truth.views[k];
        let known: Vec<usize> = KNOWN_MISSES
            .iter()
            .filter(|&&(sc, v, _)| sc == name && v == k)
            .map(|&(_, _, i)| i)
            .collect();
        let c = check_view(
            view,
            board,
            truth.camera.image_size,
            min_corners,
            &known,
            result.as_ref().map_err(ToString::to_string),
        );
        if c.known_found > 0 {
            s.failures.push(format!(
                "{name} view {k}: a corner listed in KNOWN_MISSES is found now: remove it from \
                 the list"
            ));
        }
        s.views += 1;
        if c.required {
            s.required += 1;
            s.found_required += usize::from(c.found);
            s.detectable += c.detectable;
            s.recalled += c.recalled;
        } else {
            s.found_extra += usize::from(c.found);
        }
        s.wrong_index += c.wrong_index;
        s.misplaced += c.misplaced;
        s.sum2 += c.sum2;
        s.matched += c.matched;
        for f in c.failures() {
            s.failures.push(format!(
                "{name} view {k} ({} of {} corners visible): {f}",
                view.visible_count,
                w * h
            ));
        }
    }
    s
}

/// Runs a scene and asserts everything, listing every failing view.
fn assert_scene(name: &str, step: usize) {
    let s = run_scene(name, step);
    eprintln!("{}", s.summary(name));
    let mut failures = s.failures.clone();
    let rms = s.rms();
    if rms.is_nan() || rms > CLEAN_RMS_PX {
        failures.push(format!(
            "{name}: corner RMS {rms:.4} px > {CLEAN_RMS_PX} px (clean scene)"
        ));
    }
    for f in &failures {
        eprintln!("  FAIL {f}");
    }
    assert!(
        failures.is_empty(),
        "{}\n{} problems:\n{}",
        s.summary(name),
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn fisheye_closeup_every_visible_corner_with_its_index() {
    assert_scene("fisheye-closeup", 1);
}

#[test]
fn steep_tilt_every_visible_corner_with_its_index() {
    assert_scene("steep-tilt", 1);
}

#[test]
fn partial_border_every_visible_corner_with_its_index() {
    assert_scene("partial-border", 1);
}

#[test]
fn fisheye_twin_every_visible_corner_with_its_index() {
    assert_scene("fisheye-twin", 1);
}

/// The checker on scenes the detector already handles (full boards): it must pass them, so a
/// failure above is the detector's, not the checker's.
#[test]
fn checker_passes_the_full_board_scenes() {
    assert_scene("default", 2);
    assert_scene("wide-fisheye", 2);
}

/// Labels made from the truth of a partial-border view: the checker accepts rigid relabellings
/// and rejects mirrors, swaps, strays and missing corners.
#[test]
fn checker_accepts_rigid_relabellings_and_rejects_the_rest() {
    use obscura::detect::{Corner, RefineStatus};
    let scene = load_scene(&bundled("partial-border")).expect("scene");
    let renderer = Renderer::new(&scene).expect("renderer");
    let truth = build(&scene, renderer.plan(), &[]).expect("truth");
    let size = truth.camera.image_size;
    let board = BoardSize::new(scene.board.cols, scene.board.rows).expect("board");
    let (w, h) = (board.cols() as i64, board.rows() as i64);
    // A view cut by the border (truth: fewer than all corners visible) and a full one.
    let partial = truth
        .views
        .iter()
        .position(|v| v.visible_count < v.corners.len() && v.visible_count >= 20)
        .expect("a partial view");
    let full = truth
        .views
        .iter()
        .position(|v| v.visible_count == v.corners.len())
        .expect("a full view");
    let corner = |p: [f64; 2]| Corner {
        position: p,
        sigma: 0.01,
        residual: 0.0,
        status: RefineStatus::Converged,
    };
    // "Detections" at the true positions of the visible corners, labelled by `label`.
    let make = |k: usize, label: &dyn Fn(i64, i64) -> (i64, i64)| -> Option<BoardCorners> {
        let v = &truth.views[k];
        let mut labelled = Vec::new();
        let mut cells = Vec::new();
        for (i, (c, &vis)) in v.corners.iter().zip(&v.visible).enumerate() {
            if let (Some(p), true) = (c, vis) {
                let (r, cc) = label(i as i64 / w, i as i64 % w);
                cells.push((r, cc, *p));
            }
        }
        // Shift into the board's index range (as a detector would): the labels stay rigid.
        let rmin = cells.iter().map(|c| c.0).min()?;
        let cmin = cells.iter().map(|c| c.1).min()?;
        for (r, c, p) in cells {
            let (r, c) = (r - rmin, c - cmin);
            if r >= h.max(w) || c >= h.max(w) {
                return None;
            }
            labelled.push((
                BoardIndex {
                    row: r as usize,
                    col: c as usize,
                },
                corner(p),
            ));
        }
        BoardCorners::labelled(
            BoardSize::new(w.max(h) as usize, w.max(h) as usize).ok()?,
            labelled,
        )
        .ok()
        .map(|mut b| {
            b.board = board;
            b
        })
    };
    let check = |k: usize, b: &BoardCorners| {
        check_view(
            &truth.views[k],
            board,
            size,
            DEFAULT_MIN_CORNERS,
            &[],
            Ok(b),
        )
    };
    // The truth's own labels (shifted to the visible part's corner) and a half turn: accepted.
    for (what, f) in [
        ("shift", &(|r, c| (r, c)) as &dyn Fn(i64, i64) -> (i64, i64)),
        ("half turn", &|r, c| (-r, -c)),
        ("quarter turn", &|r, c| (c, -r)),
    ] {
        let b = make(partial, f).expect("labels");
        let c = check(partial, &b);
        assert!(
            c.failures().is_empty() && c.wrong_index == 0 && c.recalled == c.detectable,
            "{what}: {:?}",
            c.failures()
        );
    }
    // A mirror (rows reversed only): rejected.
    let b = make(partial, &|r, c| (-r, c)).expect("labels");
    let c = check(partial, &b);
    assert!(c.wrong_index > 0, "mirror accepted: {c:?}");
    // Two indices swapped: exactly two wrong.
    let mut b = make(partial, &|r, c| (r, c)).expect("labels");
    b.indices.swap(0, 5);
    let c = check(partial, &b);
    assert_eq!(c.wrong_index, 2, "{c:?}");
    // One corner missing: recall fails.
    let mut b = make(partial, &|r, c| (r, c)).expect("labels");
    b.corners.pop();
    b.indices.pop();
    let c = check(partial, &b);
    assert!(
        c.recalled + 1 == c.detectable && !c.failures().is_empty(),
        "{c:?}"
    );
    // A corner moved by a whole square: misplaced or wrong.
    let mut b = make(partial, &|r, c| (r, c)).expect("labels");
    b.corners[0].position = b.corners[1].position;
    let c = check(partial, &b);
    assert!(c.wrong_index + c.misplaced > 0, "{c:?}");
    // A full 9x6 board (W + H odd) labelled by a half turn: a full board must match exactly.
    let b = make(full, &|r, c| (-r, -c)).expect("labels");
    let c = check(full, &b);
    assert!(b.is_full() && c.full_label_mismatch, "{c:?}");
    let b = make(full, &|r, c| (r, c)).expect("labels");
    assert!(check(full, &b).failures().is_empty());
    // No board where one is required: a failure naming the reason.
    let c = check_view(
        &truth.views[full],
        board,
        size,
        DEFAULT_MIN_CORNERS,
        &[],
        Err("no board".into()),
    );
    assert!(c.failures().iter().any(|f| f.contains("no board")));
}
