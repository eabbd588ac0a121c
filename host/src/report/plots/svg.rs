//! A small SVG figure model: the report's plots are built as a list of items (text, lines,
//! markers, rectangles) and written as SVG text. Keeping the model, rather than writing SVG
//! directly, lets the plots place labels where they overlap nothing and lets the tests check
//! what a reader sees: every text's bounding box, the plot area and the data markers.
//!
//! Text boxes are estimated without a font: a glyph is at most [`GLYPH_WIDTH_EM`] em wide on
//! average in the sans-serif fonts an SVG viewer picks (DejaVu Sans, Liberation Sans, Arial
//! average 0.50–0.58 em for mixed text), so the estimate errs on the large side and two boxes
//! that do not overlap here do not overlap on screen.

use std::fmt::Write as _;

/// Average advance of a glyph (em): an upper bound of common sans-serif fonts' mean width.
pub const GLYPH_WIDTH_EM: f64 = 0.62;
/// Height above the baseline of a text box (em): ascender of the sans-serif fonts.
const ASCENT_EM: f64 = 0.80;
/// Depth below the baseline of a text box (em): descender.
const DESCENT_EM: f64 = 0.22;
/// Font family of every text.
const FONT_FAMILY: &str = "DejaVu Sans, Liberation Sans, Arial, sans-serif";

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    /// Black.
    pub const BLACK: Self = Self(0, 0, 0);
    /// White.
    pub const WHITE: Self = Self(255, 255, 255);
    /// Mid grey (grid lines, leader lines).
    pub const GREY: Self = Self(150, 150, 150);
    /// Light grey (grid lines).
    pub const LIGHT_GREY: Self = Self(225, 225, 225);

    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// An axis-aligned box in figure pixels (y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BBox {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl BBox {
    /// The box of corners `(x0, y0)`, `(x1, y1)` in any order.
    #[must_use]
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Self {
            x0: x0.min(x1),
            y0: y0.min(y1),
            x1: x0.max(x1),
            y1: y0.max(y1),
        }
    }

    /// Whether the interiors of the two boxes intersect.
    #[must_use]
    pub fn overlaps(&self, other: &Self) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// Whether `other` lies inside this box (edges included).
    #[must_use]
    pub fn contains(&self, other: &Self) -> bool {
        other.x0 >= self.x0 && other.x1 <= self.x1 && other.y0 >= self.y0 && other.y1 <= self.y1
    }

    /// This box grown by `d` on every side.
    #[must_use]
    pub fn grown(&self, d: f64) -> Self {
        Self::new(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)
    }
}

/// Horizontal alignment of a text at its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the text's left end.
    Start,
    /// The anchor is the text's centre.
    Middle,
    /// The anchor is the text's right end.
    End,
}

/// What a text is for (the tests check the axes have their titles and tick labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The figure's title.
    Title,
    /// The x axis title (name and unit).
    XTitle,
    /// The y axis title (name and unit).
    YTitle,
    /// A tick label of the x axis.
    XTick,
    /// A tick label of the y axis.
    YTick,
    /// A label naming a data point's setting (or its value, for a point drawn on an edge).
    PointLabel,
    /// A legend or key entry.
    Legend,
    /// A tick label of a colour bar.
    ColourBarTick,
    /// Any other note.
    Note,
}

/// A text with its anchor (baseline point), size (px) and role.
#[derive(Clone, Debug, PartialEq)]
pub struct Text {
    /// Anchor point on the baseline.
    pub at: [f64; 2],
    /// Font size (px).
    pub size: f64,
    /// Alignment at the anchor.
    pub anchor: Anchor,
    /// Rotated by −90° (reading upwards) about the anchor.
    pub vertical: bool,
    /// The text.
    pub text: String,
    /// What it is for.
    pub role: Role,
}

impl Text {
    /// A horizontal text.
    #[must_use]
    pub fn new(
        at: [f64; 2],
        size: f64,
        anchor: Anchor,
        text: impl Into<String>,
        role: Role,
    ) -> Self {
        Self {
            at,
            size,
            anchor,
            vertical: false,
            text: text.into(),
            role,
        }
    }

    /// Estimated width of the text (px): characters × [`GLYPH_WIDTH_EM`] × size.
    #[must_use]
    pub fn width(&self) -> f64 {
        text_width(&self.text, self.size)
    }

    /// Estimated bounding box (figure px).
    #[must_use]
    pub fn bbox(&self) -> BBox {
        let w = self.width();
        let start = match self.anchor {
            Anchor::Start => 0.0,
            Anchor::Middle => -w / 2.0,
            Anchor::End => -w,
        };
        let (up, down) = (ASCENT_EM * self.size, DESCENT_EM * self.size);
        let [x, y] = self.at;
        if self.vertical {
            // Rotated −90°: the text runs upwards from the anchor, its top towards −x.
            BBox::new(x - up, y - start - w, x + down, y - start)
        } else {
            BBox::new(x + start, y - up, x + start + w, y + down)
        }
    }
}

/// Estimated width (px) of `text` at `size` px.
#[must_use]
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * GLYPH_WIDTH_EM * size
}

/// The box a text of `size` px would take with its anchor at `at`.
#[must_use]
pub fn text_box(at: [f64; 2], size: f64, anchor: Anchor, text: &str) -> BBox {
    Text::new(at, size, anchor, text, Role::Note).bbox()
}

/// Marker shapes, one per setting where a knob has few settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// A triangle pointing up.
    TriangleUp,
    /// A diamond.
    Diamond,
    /// A triangle pointing down.
    TriangleDown,
    /// A pentagon.
    Pentagon,
    /// A plus sign (thick).
    Plus,
    /// A cross (thick).
    Cross,
}

impl Shape {
    /// Every shape, in the order settings get them.
    pub const ALL: [Self; 8] = [
        Self::Circle,
        Self::Square,
        Self::TriangleUp,
        Self::Diamond,
        Self::TriangleDown,
        Self::Pentagon,
        Self::Plus,
        Self::Cross,
    ];

    /// The outline of the shape of half-size `r` around `c`.
    #[must_use]
    pub fn outline(self, c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
        let polar = |n: usize, start_deg: f64, radius: f64| -> Vec<[f64; 2]> {
            (0..n)
                .map(|k| {
                    let a = (start_deg + 360.0 * k as f64 / n as f64).to_radians();
                    [c[0] + radius * a.cos(), c[1] - radius * a.sin()]
                })
                .collect()
        };
        let t = r * 0.4; // half-thickness of the plus and cross arms
        match self {
            Self::Circle => polar(24, 0.0, r),
            Self::Square => polar(4, 45.0, r * 1.25),
            Self::TriangleUp => polar(3, 90.0, r * 1.35),
            Self::Diamond => polar(4, 90.0, r * 1.3),
            Self::TriangleDown => polar(3, 270.0, r * 1.35),
            Self::Pentagon => polar(5, 90.0, r * 1.2),
            Self::Plus => plus_outline(c, r * 1.2, t),
            Self::Cross => plus_outline(c, r * 1.2, t)
                .into_iter()
                .map(|[x, y]| {
                    let (dx, dy) = (x - c[0], y - c[1]);
                    let s = std::f64::consts::FRAC_1_SQRT_2;
                    [c[0] + s * (dx - dy), c[1] + s * (dx + dy)]
                })
                .collect(),
        }
    }
}

/// A plus sign of arm length `r` and half-thickness `t` around `c`, as a 12-point outline.
fn plus_outline(c: [f64; 2], r: f64, t: f64) -> Vec<[f64; 2]> {
    let [x, y] = c;
    vec![
        [x - t, y - r],
        [x + t, y - r],
        [x + t, y - t],
        [x + r, y - t],
        [x + r, y + t],
        [x + t, y + t],
        [x + t, y + r],
        [x - t, y + r],
        [x - t, y + t],
        [x - r, y + t],
        [x - r, y - t],
        [x - t, y - t],
    ]
}

/// One drawn element.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A text.
    Text(Text),
    /// An open polyline.
    Line {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Stroke colour.
        colour: Colour,
        /// Stroke width (px).
        width: f64,
        /// Dashed.
        dashed: bool,
    },
    /// A filled polygon, optionally outlined.
    Polygon {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Fill colour.
        fill: Colour,
        /// Outline colour, if any.
        stroke: Option<Colour>,
    },
    /// A rectangle, filled and/or outlined.
    Rect {
        /// The rectangle.
        bbox: BBox,
        /// Fill colour, if any.
        fill: Option<Colour>,
        /// Outline colour, if any.
        stroke: Option<Colour>,
    },
    /// A circle outline (the sweet-spot ring).
    Ring {
        /// Centre.
        centre: [f64; 2],
        /// Radius (px).
        radius: f64,
        /// Stroke colour.
        colour: Colour,
        /// Stroke width (px).
        width: f64,
    },
    /// A data marker: a shape of half-size `radius` around `centre`.
    Marker {
        /// Centre.
        centre: [f64; 2],
        /// Half-size (px).
        radius: f64,
        /// Shape.
        shape: Shape,
        /// Fill colour.
        fill: Colour,
    },
}

/// A figure: its size (px) and items in drawing order, plus the regions the tests check.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    /// Width (px).
    pub width: f64,
    /// Height (px).
    pub height: f64,
    /// The items, drawn in order.
    pub items: Vec<Item>,
    /// The plot area (where data is drawn).
    pub plot_area: Option<BBox>,
    /// The legend box, if any (it must cover no data marker).
    pub legend: Option<BBox>,
}

impl Figure {
    /// An empty figure of `width` × `height` px.
    #[must_use]
    pub fn new(width: f64, height: f64) -> Self {
        Self {
            width,
            height,
            ..Self::default()
        }
    }

    /// Appends a text.
    pub fn text(&mut self, t: Text) {
        self.items.push(Item::Text(t));
    }

    /// Appends a polyline.
    pub fn line(&mut self, points: Vec<[f64; 2]>, colour: Colour, width: f64) {
        self.items.push(Item::Line {
            points,
            colour,
            width,
            dashed: false,
        });
    }

    /// The texts of the figure.
    pub fn texts(&self) -> impl Iterator<Item = &Text> {
        self.items.iter().filter_map(|i| match i {
            Item::Text(t) => Some(t),
            _ => None,
        })
    }

    /// The bounding boxes of the data markers.
    #[must_use]
    pub fn marker_boxes(&self) -> Vec<BBox> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Marker { centre, radius, .. } => Some(
                    BBox::new(
                        centre[0] - radius,
                        centre[1] - radius,
                        centre[0] + radius,
                        centre[1] + radius,
                    )
                    .grown(radius * 0.35),
                ),
                _ => None,
            })
            .collect()
    }

    /// Pairs of texts whose estimated boxes overlap (indices into [`Figure::texts`]).
    #[must_use]
    pub fn overlapping_texts(&self) -> Vec<(String, String)> {
        let texts: Vec<&Text> = self.texts().collect();
        let boxes: Vec<BBox> = texts.iter().map(|t| t.bbox()).collect();
        let mut pairs = Vec::new();
        for i in 0..texts.len() {
            for j in i + 1..texts.len() {
                if boxes[i].overlaps(&boxes[j]) {
                    pairs.push((texts[i].text.clone(), texts[j].text.clone()));
                }
            }
        }
        pairs
    }

    /// The figure as an SVG document (its size rounded up to whole pixels).
    #[must_use]
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
            w = num(self.width.ceil()),
            h = num(self.height.ceil())
        );
        let _ = writeln!(
            s,
            r#"<rect x="0" y="0" width="{}" height="{}" fill="{}"/>"#,
            num(self.width.ceil()),
            num(self.height.ceil()),
            Colour::WHITE.hex()
        );
        for item in &self.items {
            write_item(&mut s, item);
        }
        s.push_str("</svg>\n");
        s
    }
}

/// A coordinate with 2 decimals (enough for a screen, short files).
fn num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if r == r.trunc() {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}

fn points_attr(points: &[[f64; 2]]) -> String {
    points
        .iter()
        .map(|[x, y]| format!("{},{}", num(*x), num(*y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `text` with the XML special characters escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn write_item(s: &mut String, item: &Item) {
    match item {
        Item::Text(t) => {
            let anchor = match t.anchor {
                Anchor::Start => "start",
                Anchor::Middle => "middle",
                Anchor::End => "end",
            };
            let rotate = if t.vertical {
                format!(
                    r#" transform="rotate(-90 {} {})""#,
                    num(t.at[0]),
                    num(t.at[1])
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}" font-family="{FONT_FAMILY}" font-size="{}" text-anchor="{anchor}"{rotate}>{}</text>"#,
                num(t.at[0]),
                num(t.at[1]),
                num(t.size),
                escape(&t.text)
            );
        }
        Item::Line {
            points,
            colour,
            width,
            dashed,
        } => {
            let dash = if *dashed {
                r#" stroke-dasharray="4 3""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{}"{dash}/>"#,
                points_attr(points),
                colour.hex(),
                num(*width)
            );
        }
        Item::Polygon {
            points,
            fill,
            stroke,
        } => {
            let stroke = stroke.map_or_else(String::new, |c| {
                format!(r#" stroke="{}" stroke-width="0.8""#, c.hex())
            });
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{}"{stroke}/>"#,
                points_attr(points),
                fill.hex()
            );
        }
        Item::Rect { bbox, fill, stroke } => {
            let fill = fill.map_or_else(|| "none".to_string(), Colour::hex);
            let stroke = stroke.map_or_else(String::new, |c| {
                format!(r#" stroke="{}" stroke-width="1""#, c.hex())
            });
            let _ = writeln!(
                s,
                r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"{stroke}/>"#,
                num(bbox.x0),
                num(bbox.y0),
                num(bbox.x1 - bbox.x0),
                num(bbox.y1 - bbox.y0)
            );
        }
        Item::Ring {
            centre,
            radius,
            colour,
            width,
        } => {
            let _ = writeln!(
                s,
                r#"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="{}" stroke-width="{}"/>"#,
                num(centre[0]),
                num(centre[1]),
                num(*radius),
                colour.hex(),
                num(*width)
            );
        }
        Item::Marker {
            centre,
            radius,
            shape,
            fill,
        } => {
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{}" fill-opacity="0.85" stroke="{}" stroke-width="0.8"/>"#,
                points_attr(&shape.outline(*centre, *radius)),
                fill.hex(),
                Colour::BLACK.hex()
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_boxes_follow_the_anchor_and_rotation() {
        let t = Text::new([100.0, 50.0], 10.0, Anchor::End, "abcd", Role::Note);
        let b = t.bbox();
        assert!((b.x1 - 100.0).abs() < 1e-12 && (b.x0 - (100.0 - 4.0 * 6.2)).abs() < 1e-9);
        assert!(b.y0 < 50.0 && b.y1 > 50.0);
        let mut v = Text::new([20.0, 200.0], 10.0, Anchor::Middle, "abcd", Role::YTitle);
        v.vertical = true;
        let b = v.bbox();
        assert!((b.y1 - b.y0 - 24.8).abs() < 1e-9 && (b.y0 + b.y1) / 2.0 - 200.0 < 1e-9);
        assert!(b.x1 - b.x0 < 11.0);
    }

    #[test]
    fn svg_escapes_text_and_lists_every_item() {
        let mut f = Figure::new(100.0, 80.0);
        f.text(Text::new(
            [1.0, 2.0],
            9.0,
            Anchor::Start,
            "a < b & c",
            Role::Note,
        ));
        f.line(vec![[0.0, 0.0], [10.0, 10.0]], Colour::BLACK, 1.0);
        let svg = f.to_svg();
        assert!(svg.contains("a &lt; b &amp; c"));
        assert!(svg.contains("<polyline points=\"0,0 10,10\""));
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }

    #[test]
    fn overlap_is_strict() {
        let a = BBox::new(0.0, 0.0, 10.0, 10.0);
        assert!(!a.overlaps(&BBox::new(10.0, 0.0, 20.0, 10.0)));
        assert!(a.overlaps(&BBox::new(9.0, 9.0, 20.0, 20.0)));
        assert!(a.contains(&BBox::new(1.0, 1.0, 9.0, 9.0)));
    }
}
